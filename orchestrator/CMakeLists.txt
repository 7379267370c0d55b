add_executable(otaform-orchestrator main.cc orchestrator_node.cc)
target_link_libraries(otaform-orchestrator PRIVATE otaform::runtime otaform::output otaform::analysis fmt::fmt otaform_warnings)
