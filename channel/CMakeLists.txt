add_executable(otaform-channel main.cc channel_node.cc)
target_link_libraries(otaform-channel PRIVATE otaform::runtime otaform::core otaform_warnings)
