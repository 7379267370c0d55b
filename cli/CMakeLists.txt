# The `otaform` executable: subcommands sim, run, ...
add_executable(otaform
  common_options.cc
  main.cc
  run_command.cc
  sim_command.cc
)
target_link_libraries(otaform PRIVATE
  otaform::config otaform::deploy otaform::sim otaform::output
  CLI11::CLI11 spdlog::spdlog otaform_warnings)
