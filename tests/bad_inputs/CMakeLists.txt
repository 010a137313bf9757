# The bad-input catalogue (cases.txt + files/): runs the omnilrf program on every malformed file;
# and degenerate/: valid logs with nothing to match, which must run and say so.
omnilrf_add_test(bad_inputs_test DEPS omnilrf::io LABELS unit)
add_dependencies(bad_inputs_test omnilrf)
# The cases are test parameters read when the tests are listed: a changed cases.txt rebuilds the
# binary, so that test discovery sees the new cases.
set_source_files_properties(bad_inputs_test.cc PROPERTIES OBJECT_DEPENDS
                            ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt)
