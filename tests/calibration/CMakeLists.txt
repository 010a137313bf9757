omnilrf_add_test(calibration_test SOURCES circle_fit_test.cc fitters_test.cc intrinsics_test.cc
    omni_calibration_test.cc unified_model_test.cc rig_test.cc horizon_radius_test.cc
    central_model_test.cc camera_formats_test.cc corner_refinement_test.cc
    DEPS omnilrf::calibration omnilrf::camera omnilrf::io LABELS unit)
omnilrf_add_test(calibration_real_data_test SOURCES calibration_real_data_test.cc
    DEPS omnilrf::calibration omnilrf::camera nlohmann_json::nlohmann_json LABELS real-data)
if(TARGET omnilrf)
  add_dependencies(calibration_real_data_test omnilrf)
endif()
