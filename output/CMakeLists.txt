# otaform::output: the files of an output directory (CSV, summary.json, plots, progress).
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)  # crc32 of MCAP's data section
add_library(otaform_output STATIC
  csv_table.cc
  directory_lock.cc
  file_io.cc
  gnuplot.cc
  mcap_writer.cc
  output_directory.cc
  plots.cc
  progress.cc
  run_mcap.cc
  run_recorder.cc
  summary_writer.cc
)
add_library(otaform::output ALIAS otaform_output)
target_link_libraries(otaform_output
  PUBLIC otaform::core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt ZLIB::ZLIB otaform_warnings)
target_compile_definitions(otaform_output PRIVATE OTAFORM_VERSION="${PROJECT_VERSION}")
