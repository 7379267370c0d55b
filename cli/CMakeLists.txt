# The `otaform` executable: subcommands sim, run, host, inject, compose, analyze, sweep, security.
add_executable(otaform
  analyze_command.cc
  common_options.cc
  compose_command.cc
  host_command.cc
  inject_command.cc
  launch_options.cc
  main.cc
  run_command.cc
  security_command.cc
  sim_command.cc
  sweep_command.cc
)
target_link_libraries(otaform PRIVATE
  otaform::analysis otaform::config otaform::deploy otaform::runtime otaform::sim otaform::output
  CLI11::CLI11 spdlog::spdlog otaform_warnings)
