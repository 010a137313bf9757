omnilrf_add_test(core_test DEPS omnilrf::core)
