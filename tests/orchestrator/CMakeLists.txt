add_executable(otaform_orchestrator_tests handshake_test.cc instant_assembler_test.cc
                                          process_places_test.cc rejoin_answers_test.cc
                                          rejoin_policy_test.cc run_summary_test.cc
                                          stall_watch_test.cc tick_clock_test.cc
                                          traffic_ledger_test.cc)
target_link_libraries(otaform_orchestrator_tests PRIVATE otaform::orchestrator GTest::gtest_main
                                                         otaform_warnings)
gtest_discover_tests(otaform_orchestrator_tests)
