# The wire layer's pure parts (no participant is created; DDS itself is tested in tests/system).
add_executable(otaform_idl_tests participant_options_test.cc)
target_link_libraries(otaform_idl_tests PRIVATE otaform::idl GTest::gtest_main otaform_warnings)
gtest_discover_tests(otaform_idl_tests)
