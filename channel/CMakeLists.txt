# otaform::channel: the channel service's decisions without DDS (slots and leases: slot_policy.h;
# channel commands: commands.h; a round's input and messages: round_messages.h),
# unit-tested in tests/channel; otaform-channel adds the DDS node around them.
add_library(otaform_channel STATIC commands.cc round_messages.cc slot_policy.cc)
add_library(otaform::channel ALIAS otaform_channel)
target_link_libraries(otaform_channel PUBLIC otaform::core otaform::config otaform::idl
                                      nlohmann_json::nlohmann_json PRIVATE fmt::fmt otaform_warnings)

add_executable(otaform-channel main.cc channel_node.cc)
target_link_libraries(otaform-channel PRIVATE otaform::channel otaform::runtime otaform::core
                                              otaform_warnings)
