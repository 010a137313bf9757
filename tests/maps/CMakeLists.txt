omnilrf_add_test(maps_test DEPS omnilrf::maps)
