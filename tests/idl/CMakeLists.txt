# Unit tests of otaform::idl that need no DDS domain: the receive-side checks (validate.h),
# deployment ids and identities (deployment.h), hosted agents (agent_ids.h), the participant options
# and the domain from the environment (no participant is created), the ROS 2 messages and their
# checks (ros2_messages.h), H_k as its nonzero entries (sparse_weights.h), the one list of
# message types and the topics derived from it (message_types.h). The round trips through real
# DDS are tests/system/dds_convert_test.
add_executable(otaform_idl_tests agent_ids_test.cc deployment_test.cc participant_checks_test.cc
                                 participant_options_test.cc validate_test.cc
                                 discovery_options_test.cc ros2_messages_test.cc
                                 sparse_weights_test.cc message_types_test.cc)
target_link_libraries(otaform_idl_tests PRIVATE otaform::idl GTest::gtest_main otaform_warnings)
gtest_discover_tests(otaform_idl_tests)
