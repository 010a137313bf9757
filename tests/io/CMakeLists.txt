omnilrf_add_test(io_test SOURCES io_test.cc carmen_log_test.cc trajectory_formats_test.cc g2o_test.cc
    ros_bag_test.cc DEPS omnilrf::io ZLIB::ZLIB LABELS unit)
omnilrf_add_test(io_real_data_test SOURCES io_real_data_test.cc
    DEPS omnilrf::io omnilrf::metrics LABELS real-data)
