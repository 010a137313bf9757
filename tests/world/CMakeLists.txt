omnilrf_add_test(world_test DEPS omnilrf::world omnilrf::sensors)
