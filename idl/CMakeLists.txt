# otaform_idl: the wire. fastddsgen generates the C++ of otaform.idl into the build tree at build
# time (never committed); the generated code is compiled in privately and its headers are only
# on this target's private include path, so processes see otaform's own API (participant.h).
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${gen_dir})  # fastddsgen -d needs an existing folder
set(gen_sources ${gen_dir}/otaform.cxx ${gen_dir}/otaformPubSubTypes.cxx
                ${gen_dir}/otaformTypeObject.cxx)
set(gen_headers ${gen_dir}/otaform.h ${gen_dir}/otaformPubSubTypes.h
                ${gen_dir}/otaformTypeObject.h)
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${FASTDDSGEN} -typeobject -replace -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/otaform.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/otaform.idl
  COMMENT "fastddsgen: generating the wire types of otaform.idl"
  VERBATIM)
# The ROS 2 messages of --ros2 (docs/ros2.md): ros2/ros2_types.idl is written with ROS 2's DDS
# names (pkg::msg::dds_::Name_), so plain fastddsgen puts the names ROS 2 puts on the wire
# (-typeros2 would decorate them a second time: "dds_::dds_::Time__"); no -typeobject, so no
# XTypes type information goes out and peers of another vendor match on the type name, as
# ROS 2's do. tests/system generates the C of the same file with Cyclone DDS's idlc.
set(ros2_idl ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_types.idl)
set(ros2_sources ${gen_dir}/ros2_types.cxx ${gen_dir}/ros2_typesPubSubTypes.cxx)
set(ros2_headers ${gen_dir}/ros2_types.h ${gen_dir}/ros2_typesPubSubTypes.h)
add_custom_command(
  OUTPUT ${ros2_sources} ${ros2_headers}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${ros2_idl}
  DEPENDS ${ros2_idl}
  COMMENT "fastddsgen: generating the ROS 2 types of ros2/ros2_types.idl"
  VERBATIM)
# Generated code is not ours to warn about.
set_source_files_properties(${gen_sources} ${ros2_sources} PROPERTIES COMPILE_OPTIONS "-w")
# The IDL file for the Cyclone DDS test peer (tests/system/CMakeLists.txt).
set(OTAFORM_ROS2_IDL ${ros2_idl} PARENT_SCOPE)

add_library(otaform_idl STATIC
  convert.cc
  agent_ids.cc
  deployment.cc
  participant.cc
  participant_options.cc
  profiles_file.cc
  qos.cc
  reader.cc
  receiver_filter.cc
  ros2_messages.cc
  ros2_node.cc
  security.cc
  traffic_counter.cc
  validate.cc
  writer.cc)
add_library(otaform::idl ALIAS otaform_idl)
target_sources(otaform_idl PRIVATE ${gen_sources} ${gen_headers} ${ros2_sources} ${ros2_headers})
target_include_directories(otaform_idl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(otaform_idl SYSTEM PRIVATE ${gen_dir})
# tinyxml2 (Fast DDS's own XML parser, a dependency of libfastrtps-dev): the profiles file's
# errors with their lines (profiles_file.h).
find_package(tinyxml2 REQUIRED)
target_link_libraries(otaform_idl
  PUBLIC otaform::core fastrtps fastcdr
  PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json tinyxml2::tinyxml2 otaform_warnings)

# The generated types' headers for code that tests idl/convert.h directly (fuzz/wire_fuzzer.cc);
# the processes never link this.
add_library(otaform_idl_generated INTERFACE)
add_library(otaform::idl_generated ALIAS otaform_idl_generated)
target_include_directories(otaform_idl_generated SYSTEM INTERFACE ${gen_dir})
target_link_libraries(otaform_idl_generated INTERFACE otaform_idl)
