# Unit tests of otaform::runtime (what the three processes share, runtime/process_options.h):
# the teardown guard, in forked children, option checks, and who steps back when deployments or
# names collide on a domain (runtime/deployment_check.h), the --ros2 options (ros2_options.h),
# the secured rejoin windows (secured_join.h), when inject has seen the domain (channel_scout.h).
add_executable(otaform_runtime_tests channel_scout_test.cc clock_options_test.cc deployment_check_test.cc
                                     ros2_options_test.cc secured_join_test.cc stopped_gap_test.cc
                                     teardown_guard_test.cc)
target_link_libraries(otaform_runtime_tests PRIVATE otaform::runtime GTest::gtest_main
                                                    otaform_warnings)
target_compile_definitions(otaform_runtime_tests PRIVATE
  RUNTIME_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/tests/system/scenarios")
gtest_discover_tests(otaform_runtime_tests)
