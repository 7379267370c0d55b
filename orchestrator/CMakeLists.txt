# otaform::orchestrator: the round loop's parts without DDS (the clock, the instant assembler,
# the start-up refusals, the places of lost processes and their rejoins, the runs' DDS traffic),
# unit-tested in tests/orchestrator; otaform-orchestrator adds the DDS node around them.
add_library(otaform_orchestrator STATIC handshake.cc instant_assembler.cc process_places.cc
                                        rejoin_answers.cc rejoin_policy.cc run_summary.cc
                                        tick_clock.cc traffic_ledger.cc)
add_library(otaform::orchestrator ALIAS otaform_orchestrator)
target_link_libraries(otaform_orchestrator
  PUBLIC otaform::core otaform::idl otaform::output nlohmann_json::nlohmann_json
  PRIVATE otaform::config
  PRIVATE fmt::fmt otaform_warnings)

add_executable(otaform-orchestrator main.cc orchestrator_node.cc)
target_link_libraries(otaform-orchestrator PRIVATE otaform::orchestrator otaform::runtime otaform::output otaform::analysis fmt::fmt otaform_warnings)
