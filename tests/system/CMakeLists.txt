# System tests: real processes over real Fast DDS. Each test picks its own DDS domain so that
# ctest -j can run them side by side (dds_* tests use domains 170..179).

# Wire layer (idl/): dds_echo is the helper process the test starts.
add_executable(dds_echo dds_echo.cc)
target_link_libraries(dds_echo PRIVATE otaform::idl CLI11::CLI11 otaform_warnings)
add_executable(dds_wire_test dds_wire_test.cc)
target_link_libraries(dds_wire_test PRIVATE GTest::gtest_main otaform_warnings)
target_compile_definitions(dds_wire_test PRIVATE DDS_ECHO_PATH="$<TARGET_FILE:dds_echo>")
add_dependencies(dds_wire_test dds_echo)
gtest_discover_tests(dds_wire_test NO_PRETTY_VALUES PROPERTIES TIMEOUT 120 LABELS system)

# Wire layer in one process: every message type through real DDS, the receive-side checks.
# One ctest entry (not one per case): its cases share domain 176 and must not run side by side.
add_executable(dds_convert_test dds_convert_test.cc dds_validate_test.cc)
target_link_libraries(dds_convert_test PRIVATE otaform::idl GTest::gtest_main otaform_warnings)
add_test(NAME dds_convert_test COMMAND dds_convert_test)
set_tests_properties(dds_convert_test PROPERTIES TIMEOUT 60 LABELS system)

# Distributed runtime: the real otaform, otaform-orchestrator, otaform-channel and otaform-agent
# processes over Fast DDS (runtime_test.cc). Each case uses its own domain in 140..149.
add_executable(rogue_publisher rogue_publisher.cc)
target_link_libraries(rogue_publisher PRIVATE otaform::idl CLI11::CLI11 otaform_warnings)
add_executable(runtime_test runtime_test.cc)
target_link_libraries(runtime_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
                                           otaform_warnings)
target_compile_definitions(runtime_test PRIVATE
  OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>"
  RUNTIME_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(runtime_test otaform otaform-agent otaform-channel otaform-orchestrator
                 rogue_publisher)
gtest_discover_tests(runtime_test TEST_PREFIX runtime. NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 60 LABELS system)

# Channel models in the distributed runtime (runtime_channel_test.cc): sim/run agreement under
# every channel family, node-to-node under dropout and timelines. Domains 120..129.
add_executable(runtime_channel_test runtime_channel_test.cc)
target_link_libraries(runtime_channel_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
                                                   otaform_warnings)
target_compile_definitions(runtime_channel_test PRIVATE
  OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>"
  RUNTIME_CHANNEL_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/runtime_channel_scenarios")
add_dependencies(runtime_channel_test otaform otaform-agent otaform-channel otaform-orchestrator)
gtest_discover_tests(runtime_channel_test TEST_PREFIX runtime_channel. NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 120 LABELS system)

# Runtime injection (runtime_inject_test.cc): `otaform inject` into a paced `otaform run`, the
# round the metrics name, the replay in the simulator, refusals. Domains 150..159.
add_executable(runtime_inject_test runtime_inject_test.cc)
target_link_libraries(runtime_inject_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
                                                  otaform_warnings)
target_compile_definitions(runtime_inject_test PRIVATE
  OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>"
  RUNTIME_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(runtime_inject_test otaform otaform-agent otaform-channel otaform-orchestrator)
gtest_discover_tests(runtime_inject_test TEST_PREFIX runtime_inject. NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 120 LABELS system)

# Every ready scenario of scenarios/ under `otaform run` against `otaform sim`
# (ready_scenarios_test.cc). One case per file, domains 100..119.
add_executable(ready_scenarios_test ready_scenarios_test.cc)
target_link_libraries(ready_scenarios_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
                                                   otaform_warnings)
target_compile_definitions(ready_scenarios_test PRIVATE
  OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>"
  OTAFORM_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(ready_scenarios_test otaform otaform-agent otaform-channel otaform-orchestrator)
gtest_discover_tests(ready_scenarios_test TEST_PREFIX ready. NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 180 LABELS system)

# Scale (runtime_scale_test.cc): n = 25, 50, 100 agent processes against the simulator. Label
# `long`: not in the CI suite; run with OTAFORM_TEST_ARGS="-L long" tools/test.sh. Domains 90..99.
add_executable(runtime_scale_test runtime_scale_test.cc)
target_link_libraries(runtime_scale_test PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
                                                 otaform_warnings)
target_compile_definitions(runtime_scale_test PRIVATE OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>")
add_dependencies(runtime_scale_test otaform otaform-agent otaform-channel otaform-orchestrator)
gtest_discover_tests(runtime_scale_test TEST_PREFIX scale. NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 1200 LABELS long RUN_SERIAL TRUE)

# DDS Security (runtime_security_test.cc): `otaform security init`, a secured deployment against
# the simulator with an unauthenticated rogue on the domain, access control of channel commands.
# Domains 130..139.
add_executable(runtime_security_test runtime_security_test.cc)
target_link_libraries(runtime_security_test PRIVATE GTest::gtest_main
                                                    nlohmann_json::nlohmann_json otaform_warnings)
target_compile_definitions(runtime_security_test PRIVATE
  OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>"
  RUNTIME_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(runtime_security_test otaform otaform-agent otaform-channel otaform-orchestrator
                 rogue_publisher)
gtest_discover_tests(runtime_security_test TEST_PREFIX runtime_security. NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 120 LABELS system)

# Several hosts (runtime_multihost_test.cc): network namespaces joined by veths stand in for hosts,
# `otaform host` runs each host's roles over transport udp. Needs root (CAP_NET_ADMIN +
# CAP_SYS_ADMIN), else the cases skip. Domains 160..169.
add_executable(runtime_multihost_test runtime_multihost_test.cc)
target_link_libraries(runtime_multihost_test PRIVATE GTest::gtest_main
                                                     nlohmann_json::nlohmann_json otaform_warnings)
target_compile_definitions(runtime_multihost_test PRIVATE
  OTAFORM_BIN_DIR="$<TARGET_FILE_DIR:otaform>"
  RUNTIME_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
add_dependencies(runtime_multihost_test otaform otaform-agent otaform-channel otaform-orchestrator)
gtest_discover_tests(runtime_multihost_test TEST_PREFIX runtime_multihost. NO_PRETTY_VALUES
                     PROPERTIES TIMEOUT 60 LABELS system)

# The teardown guard of the processes (runtime/process_options.h), in forked children.
add_executable(teardown_guard_test teardown_guard_test.cc)
target_link_libraries(teardown_guard_test PRIVATE otaform::runtime GTest::gtest_main
                                                  otaform_warnings)
gtest_discover_tests(teardown_guard_test)
