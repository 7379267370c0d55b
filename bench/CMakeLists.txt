# Benchmarks. Not registered with ctest: run them by hand (see bench/README.md).

# dds_roundtrip: two-process Broadcast -> Aggregate hop latency over Fast DDS.
add_executable(dds_roundtrip dds_roundtrip.cc)
target_link_libraries(dds_roundtrip PRIVATE otaform::idl CLI11::CLI11 otaform_warnings)

# otaform_bench: Google Benchmark micro/macro benchmarks of the in-process simulator.
find_package(benchmark REQUIRED)
add_executable(otaform_bench sim_bench.cc)
target_link_libraries(otaform_bench
  PRIVATE benchmark::benchmark otaform::sim otaform::config otaform_warnings)
target_compile_definitions(otaform_bench
  PRIVATE OTAFORM_BENCH_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/scenarios/paper.json")

# scale_bench: `otaform run` at several swarm sizes, latency and traffic per round side by side.
add_executable(scale_bench scale_bench.cc)
target_link_libraries(scale_bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json otaform_warnings)
target_include_directories(scale_bench PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(scale_bench otaform otaform-agent otaform-channel otaform-orchestrator dds_floor)

# deadline_bench: `otaform run --clock deadline` at several real-time factors: deadline-miss rate,
# held references and tick jitter, and the fastest factor without a miss at each swarm size.
add_executable(deadline_bench deadline_bench.cc)
target_link_libraries(deadline_bench
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json otaform_warnings)
target_include_directories(deadline_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(deadline_bench
  PRIVATE OTAFORM_BENCH_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/scenarios/paper.json")
add_dependencies(deadline_bench otaform otaform-agent otaform-channel otaform-orchestrator)

# dds_floor: otaform's lockstep dataflow (a clock, a channel, n agents, one process each) over bare
# Fast DDS with otaform's messages and QoS and no otaform logic: the floor scale_bench prints
# beside `otaform run`.
add_executable(dds_floor dds_floor.cc)
target_link_libraries(dds_floor
  PRIVATE otaform::idl CLI11::CLI11 nlohmann_json::nlohmann_json otaform_warnings)
# bench/spawn_self.h
target_include_directories(dds_roundtrip PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(dds_floor PRIVATE ${PROJECT_SOURCE_DIR})

# swarm_bench: `otaform sim` at 10^3..10^5 agents (one child process each): round, analysis,
# peak RSS, OTA vs node-to-node transmissions.
add_executable(swarm_bench swarm_bench.cc)
target_link_libraries(swarm_bench
  PRIVATE otaform::sim otaform::config otaform::analysis CLI11::CLI11 otaform_warnings)
target_include_directories(swarm_bench PRIVATE ${PROJECT_SOURCE_DIR})
