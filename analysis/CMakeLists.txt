# otaform::analysis: what the paper's theory certifies for an output directory, the HTML report,
# and parameter sweeps run in process.
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
add_library(otaform_analysis STATIC
  analyze.cc
  figures.cc
  finish_output.cc
  noise_floor.cc
  report.cc
  run_data.cc
  run_theory.cc
  scenario_record.cc
  sweep.cc
  sweep_shard.cc
)
add_library(otaform::analysis ALIAS otaform_analysis)
target_link_libraries(otaform_analysis
  PUBLIC otaform::core otaform::config otaform::output otaform::sim nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt spdlog::spdlog Threads::Threads otaform_warnings)
