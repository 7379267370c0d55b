# Tests of otaform::analysis: output directories read back, the theory object, report, sweeps.
add_executable(otaform_analysis_tests analyze_test.cc finish_output_test.cc report_test.cc
                                      sweep_shard_test.cc sweep_test.cc)
target_link_libraries(otaform_analysis_tests PRIVATE otaform::analysis spdlog::spdlog GTest::gmock GTest::gtest_main
                                                     otaform_warnings)
target_include_directories(otaform_analysis_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(otaform_analysis_tests PRIVATE OTAFORM_REPO_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(otaform_analysis_tests)
