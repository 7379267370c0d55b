# otaform::agent: an agent's intake of a round's messages without DDS (round_intake.h),
# unit-tested in tests/agent; otaform-agent adds the DDS node around it.
add_library(otaform_agent STATIC round_intake.cc)
add_library(otaform::agent ALIAS otaform_agent)
target_link_libraries(otaform_agent PUBLIC otaform::core otaform::idl PRIVATE otaform_warnings)

add_executable(otaform-agent main.cc agent_host.cc agent_node.cc outbox.cc ros2_agent.cc)
target_link_libraries(otaform-agent PRIVATE otaform::agent otaform::runtime otaform::core
                                            otaform_warnings)
