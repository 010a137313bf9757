# The bad-input catalogue (cases.txt + files/): runs the omnilrf program on every malformed file.
omnilrf_add_test(bad_inputs_test LABELS unit)
add_dependencies(bad_inputs_test omnilrf)
