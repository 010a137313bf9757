omnilrf_add_test(metrics_test DEPS omnilrf::metrics omnilrf::io)
