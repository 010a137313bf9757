omnilrf_add_test(pipelines_test SOURCES rig_calibration_test.cc camera_calibration_test.cc DEPS omnilrf::pipelines LABELS unit)
