find_package(Threads REQUIRED)
find_package(websocketpp REQUIRED)
add_executable(otaform_output_tests directory_lock_test.cc file_io_test.cc foxglove_protocol_test.cc
                                    gnuplot_test.cc live_server_test.cc run_failure_test.cc
                                    instant_text_test.cc output_estimate_test.cc run_recorder_test.cc
                                    run_topics_test.cc)
# live_server_test.cc talks to the server with websocketpp's client (standalone asio).
target_link_libraries(otaform_output_tests PRIVATE otaform::output GTest::gtest_main
                                                   websocketpp::websocketpp Threads::Threads
                                                   otaform_warnings)
target_include_directories(otaform_output_tests SYSTEM PRIVATE ${OTAFORM_ASIO_INCLUDE_DIR})
gtest_discover_tests(otaform_output_tests)
