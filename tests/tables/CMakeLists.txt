omnilrf_add_test(tables_test DEPS omnilrf::tables omnilrf::io)
