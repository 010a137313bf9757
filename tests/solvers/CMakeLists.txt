omnilrf_add_test(solvers_test DEPS omnilrf::solvers)
