# Unit tests of otaform::runtime (what the three processes share, runtime/process_options.h):
# the teardown guard, in forked children, and option checks.
add_executable(otaform_runtime_tests clock_options_test.cc teardown_guard_test.cc)
target_link_libraries(otaform_runtime_tests PRIVATE otaform::runtime GTest::gtest_main
                                                    otaform_warnings)
gtest_discover_tests(otaform_runtime_tests)
