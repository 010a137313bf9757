omnilrf_add_test(sensors_test DEPS omnilrf::sensors omnilrf::world)
