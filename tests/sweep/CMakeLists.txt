# Sweeps: spec parsing, task ids, slices and merge errors (unit), and the `omnilrf sweep` / `merge`
# program end to end, split four ways through GNU parallel (cli). Both are quick.
omnilrf_add_test(sweep_test DEPS omnilrf::sweep nlohmann_json::nlohmann_json LABELS sweep)
add_dependencies(sweep_test omnilrf)

# The Slurm recipe for real: a one-node cluster on loopback runs the README's job array (slow;
# skips with 77 when Slurm or munge is not installed).
add_test(NAME sweep_slurm_cluster
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:omnilrf>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/sweep_slurm_cluster)
set_tests_properties(sweep_slurm_cluster PROPERTIES LABELS "slow;slurm" SKIP_RETURN_CODE 77
                     TIMEOUT 900 RUN_SERIAL TRUE)
