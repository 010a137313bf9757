omnilrf_add_test(conformance_test DEPS omnilrf::solvers LABELS conformance)
