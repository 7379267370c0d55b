# Fuzz targets of the hostile-input surfaces (docs/fuzzing.md): scenario files, trace files,
# channel commands, wire samples. One source per target defines LLVMFuzzerTestOneInput.
#   OTAFORM_FUZZ=ON (clang): libFuzzer binaries bin/otaform_fuzz_<target> and one bounded run of
#     each as a ctest (label fuzz) over a copy of its seed corpus and regressions;
#   otherwise: bin/otaform_replay_<target>, the same source run over the same inputs once, as a
#     unit test (label fuzz-replay), so a fixed finding stays fixed.
set(otaform_fuzz_targets scenario trace channel_command wire)

add_library(otaform_fuzz_common INTERFACE)
target_include_directories(otaform_fuzz_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(otaform_fuzz_common INTERFACE otaform_warnings)

# What each target links and its seeds (folders; every regular file inside is an input). The wire
# seeds are serialized samples written at build time (wire_seeds.cc).
set(otaform_fuzz_libs_scenario otaform::config)
set(otaform_fuzz_libs_trace otaform::config)
set(otaform_fuzz_libs_channel_command otaform::config)
set(otaform_fuzz_libs_wire otaform::idl_generated)
set(otaform_fuzz_seeds_scenario ${PROJECT_SOURCE_DIR}/scenarios
    ${PROJECT_SOURCE_DIR}/tests/system/scenarios
    ${PROJECT_SOURCE_DIR}/tests/system/runtime_channel_scenarios
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario)
set(otaform_fuzz_seeds_trace ${CMAKE_CURRENT_SOURCE_DIR}/corpus/trace)
set(otaform_fuzz_seeds_channel_command ${CMAKE_CURRENT_SOURCE_DIR}/corpus/channel_command)
set(wire_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds/wire)
set(otaform_fuzz_seeds_wire ${wire_seed_dir})
# JSON targets mutate with the schema's words (make_dict.cc).
set(otaform_fuzz_dict_scenario ${CMAKE_CURRENT_BINARY_DIR}/scenario.dict)
set(otaform_fuzz_dict_trace ${CMAKE_CURRENT_BINARY_DIR}/trace.dict)
set(otaform_fuzz_dict_channel_command ${CMAKE_CURRENT_BINARY_DIR}/scenario.dict)
set(otaform_fuzz_dict_wire "")

add_executable(otaform_fuzz_wire_seeds wire_seeds.cc)
target_link_libraries(otaform_fuzz_wire_seeds PRIVATE otaform::idl_generated otaform_fuzz_common)
add_custom_command(
  OUTPUT ${wire_seed_dir}/.stamp
  COMMAND ${CMAKE_COMMAND} -E remove_directory ${wire_seed_dir}
  COMMAND otaform_fuzz_wire_seeds ${wire_seed_dir}
  COMMAND ${CMAKE_COMMAND} -E touch ${wire_seed_dir}/.stamp
  DEPENDS otaform_fuzz_wire_seeds
  COMMENT "Writing the wire seed corpus"
  VERBATIM)
add_executable(otaform_fuzz_dict make_dict.cc)
target_link_libraries(otaform_fuzz_dict PRIVATE otaform::config otaform_fuzz_common)
add_custom_command(
  OUTPUT ${otaform_fuzz_dict_scenario} ${otaform_fuzz_dict_trace}
  COMMAND otaform_fuzz_dict scenario ${otaform_fuzz_dict_scenario}
  COMMAND otaform_fuzz_dict trace ${otaform_fuzz_dict_trace}
  DEPENDS otaform_fuzz_dict
  COMMENT "Writing the fuzz dictionaries from the schemas"
  VERBATIM)
add_custom_target(otaform_fuzz_inputs ALL
  DEPENDS ${wire_seed_dir}/.stamp ${otaform_fuzz_dict_scenario} ${otaform_fuzz_dict_trace})

# Per target: <prefix>_<target> from <target>_fuzzer.cc (+ extra sources).
function(otaform_fuzz_executable target prefix)
  set(name ${prefix}_${target})
  add_executable(${name} ${target}_fuzzer.cc ${ARGN})
  target_link_libraries(${name} PRIVATE ${otaform_fuzz_libs_${target}} otaform_fuzz_common)
  target_compile_definitions(${name} PRIVATE
    OTAFORM_FUZZ_COMMAND_SCENARIO="${PROJECT_SOURCE_DIR}/scenarios/paper.json")
  add_dependencies(${name} otaform_fuzz_inputs)
endfunction()

foreach(target ${otaform_fuzz_targets})
  set(inputs ${otaform_fuzz_seeds_${target}} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  if(OTAFORM_FUZZ)
    otaform_fuzz_executable(${target} otaform_fuzz)
    target_link_options(otaform_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    # The time comes from OTAFORM_FUZZ_SECONDS (default 20), the seed from OTAFORM_FUZZ_SEED.
    string(REPLACE ";" "|" input_list "${inputs}")
    add_test(NAME fuzz_${target}
      COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:otaform_fuzz_${target}>
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${target} -DINPUTS=${input_list}
              -DDICT=${otaform_fuzz_dict_${target}} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz)
  else()
    otaform_fuzz_executable(${target} otaform_replay replay_main.cc)
    add_test(NAME fuzz_replay_${target} COMMAND otaform_replay_${target} ${inputs})
    set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS fuzz-replay TIMEOUT 300)
  endif()
endforeach()
