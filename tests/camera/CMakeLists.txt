omnilrf_add_test(camera_test DEPS omnilrf::camera omnilrf::world)
