omnilrf_add_test(figures_test DEPS omnilrf::figures)
