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
# Generated code is not ours to warn about.
set_source_files_properties(${gen_sources} PROPERTIES COMPILE_OPTIONS "-w")

add_library(otaform_idl STATIC
  convert.cc
  agent_ids.cc
  deployment.cc
  participant.cc
  participant_options.cc
  qos.cc
  reader.cc
  receiver_filter.cc
  security.cc
  traffic_counter.cc
  validate.cc
  writer.cc)
add_library(otaform::idl ALIAS otaform_idl)
target_sources(otaform_idl PRIVATE ${gen_sources} ${gen_headers})
target_include_directories(otaform_idl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(otaform_idl SYSTEM PRIVATE ${gen_dir})
target_link_libraries(otaform_idl
  PUBLIC otaform::core fastrtps fastcdr
  PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json otaform_warnings)

# The generated types' headers for code that tests idl/convert.h directly (fuzz/wire_fuzzer.cc);
# the processes never link this.
add_library(otaform_idl_generated INTERFACE)
add_library(otaform::idl_generated ALIAS otaform_idl_generated)
target_include_directories(otaform_idl_generated SYSTEM INTERFACE ${gen_dir})
target_link_libraries(otaform_idl_generated INTERFACE otaform_idl)
