# Tests of otaform::config (scenario and trace files).
include(GoogleTest)
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()

add_executable(otaform_config_tests
  platforms_test.cc
  channel_command_test.cc
  channel_config_test.cc
  core_json_test.cc
  model_schema_test.cc
  json_file_test.cc
  limits_test.cc
  scenario_document_test.cc
  scenario_hash_test.cc
  scenario_loader_test.cc
  schema_validator_test.cc
  trace_loader_test.cc)
target_link_libraries(otaform_config_tests PRIVATE otaform::config GTest::gmock GTest::gtest_main)
if(TARGET otaform_warnings)
  target_link_libraries(otaform_config_tests PRIVATE otaform_warnings)
endif()
# Source-tree files the tests read: scenarios/paper.json and the schema sources.
get_filename_component(otaform_repo_dir ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
target_compile_definitions(otaform_config_tests PRIVATE OTAFORM_REPO_DIR="${otaform_repo_dir}")
gtest_discover_tests(otaform_config_tests)
