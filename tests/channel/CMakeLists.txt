# Unit tests of otaform::channel, the channel service's decisions without DDS: slots and leases
# (slot_policy.h), channel commands (commands.h), a round's input and messages (round_messages.h).
add_executable(otaform_channel_tests commands_test.cc round_messages_test.cc slot_policy_test.cc)
target_include_directories(otaform_channel_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/config)
target_link_libraries(otaform_channel_tests PRIVATE otaform::channel GTest::gtest_main
                                                    otaform_warnings)
gtest_discover_tests(otaform_channel_tests)
