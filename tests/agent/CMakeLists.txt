# Unit tests of otaform::agent, an agent's intake of a round's messages without DDS
# (round_intake.h).
add_executable(otaform_agent_tests round_intake_test.cc)
target_link_libraries(otaform_agent_tests PRIVATE otaform::agent GTest::gtest_main
                                                  otaform_warnings)
gtest_discover_tests(otaform_agent_tests)
