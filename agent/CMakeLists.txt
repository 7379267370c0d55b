add_executable(otaform-agent main.cc agent_host.cc agent_node.cc outbox.cc ros2_agent.cc)
target_link_libraries(otaform-agent PRIVATE otaform::runtime otaform::core otaform_warnings)
