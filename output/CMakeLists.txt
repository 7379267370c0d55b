# otaform::output: the files of an output directory (CSV, summary.json, plots, progress, MCAP) and
# the live view (a Foxglove WebSocket server).
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)  # crc32 of MCAP's data section
# zstd: MCAP's chunk compression (libzstd-dev; tools/setup.sh), found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(Threads REQUIRED)
# The live view's WebSocket server: websocketpp (header-only) over standalone asio, Debian's
# libwebsocketpp-dev and libasio-dev (tools/setup.sh).
find_package(websocketpp REQUIRED)  # 0.8.2 in Debian 12
find_path(OTAFORM_ASIO_INCLUDE_DIR asio.hpp)
if(NOT OTAFORM_ASIO_INCLUDE_DIR)
  message(FATAL_ERROR "asio.hpp not found: the live view needs standalone asio (libasio-dev)")
endif()
add_library(otaform_output STATIC
  csv_table.cc
  directory_lock.cc
  file_io.cc
  foxglove_protocol.cc
  gnuplot.cc
  live_server.cc
  mcap_writer.cc
  output_estimate.cc
  output_directory.cc
  plots.cc
  progress.cc
  run_mcap.cc
  run_recorder.cc
  run_topics.cc
  summary_writer.cc
)
add_library(otaform::output ALIAS otaform_output)
target_link_libraries(otaform_output
  PUBLIC otaform::core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt ZLIB::ZLIB PkgConfig::ZSTD spdlog::spdlog websocketpp::websocketpp Threads::Threads
          otaform_warnings)
target_include_directories(otaform_output SYSTEM PRIVATE ${OTAFORM_ASIO_INCLUDE_DIR})
target_compile_definitions(otaform_output PRIVATE OTAFORM_VERSION="${PROJECT_VERSION}")
