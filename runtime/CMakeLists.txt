# otaform::runtime: what the three processes share (options, inbox, signals, logging).
add_library(otaform_runtime STATIC channel_command_client.cc channel_scout.cc deployment_check.cc interrupt.cc
                                   live_option.cc process_options.cc ros2_options.cc)
add_library(otaform::runtime ALIAS otaform_runtime)
target_link_libraries(otaform_runtime
  PUBLIC otaform::config otaform::idl CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE otaform_warnings)
