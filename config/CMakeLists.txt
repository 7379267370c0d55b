# otaform::config — scenario files: JSON Schema validation, generators, semantic checks.
find_package(valijson REQUIRED)

# The schemas are embedded at build time (regenerated whenever the .json changes).
set(embedded_dir ${CMAKE_CURRENT_BINARY_DIR}/embedded)
set(embedded_headers)
foreach(pair "scenario.schema.json:kScenarioSchemaText:scenario_schema_text.h"
             "trace.schema.json:kTraceSchemaText:trace_schema_text.h")
  string(REPLACE ":" ";" parts "${pair}")
  list(GET parts 0 input)
  list(GET parts 1 symbol)
  list(GET parts 2 output)
  add_custom_command(
    OUTPUT ${embedded_dir}/${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/${input}
            -DOUTPUT=${embedded_dir}/${output} -DSYMBOL=${symbol}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${input} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
    COMMENT "Embedding config/${input}"
    VERBATIM)
  list(APPEND embedded_headers ${embedded_dir}/${output})
endforeach()

add_library(otaform_config
  agent_resolver.cc
  channel_command.cc
  embedded_schemas.cc
  json_file.cc
  json_path.cc
  run_resolver.cc
  scenario_document.cc
  scenario_error.cc
  scenario_hash.cc
  scenario_loader.cc
  schema_validator.cc
  trace_loader.cc
  ${embedded_headers})
add_library(otaform::config ALIAS otaform_config)
# Headers are included as "config/xxx.h" from the repository root.
get_filename_component(otaform_config_repo_dir ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
target_include_directories(otaform_config
  PUBLIC ${otaform_config_repo_dir}
  PRIVATE ${embedded_dir})
target_link_libraries(otaform_config
  PUBLIC otaform::core nlohmann_json::nlohmann_json
  PRIVATE valijson)
if(TARGET otaform_warnings)
  target_link_libraries(otaform_config PRIVATE otaform_warnings)
endif()
