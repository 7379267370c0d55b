# Every C++ source of the tree is as clang-format (the tree's .clang-format) would write it:
#   cmake -DCLANG_FORMAT=/usr/bin/clang-format -P tools/check_format.cmake
# Optionally -DFILES="a.cc;b.h" (-DASSUME=x.cc: read each as that name) checks those instead.
# Fails naming every file that differs; `clang-format -i FILE` mends it.
if(NOT CLANG_FORMAT)
  message(FATAL_ERROR "check_format: -DCLANG_FORMAT=<clang-format> expected")
endif()
get_filename_component(root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
if(NOT FILES)
  set(FILES)
  foreach(dir agent analysis bench channel cli config core deploy fuzz idl orchestrator output
              python runtime sim tests tools)
    file(GLOB_RECURSE found LIST_DIRECTORIES false "${root}/${dir}/*.cc" "${root}/${dir}/*.h")
    list(APPEND FILES ${found})
  endforeach()
  list(FILTER FILES EXCLUDE REGEX "/node_modules/|/tests/layering/fixture/")
endif()
set(differ)
if(ASSUME)
  foreach(file ${FILES})
    execute_process(COMMAND ${CLANG_FORMAT} --style=file:${root}/.clang-format --dry-run -Werror
                            --assume-filename=${ASSUME}
                    INPUT_FILE ${file} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT rc EQUAL 0)
      list(APPEND differ "${file}")
    endif()
  endforeach()
else()
  # One run over every file; its complaints name them ("FILE:LINE:COL: error: ...").
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${FILES}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE said)
  if(NOT rc EQUAL 0)
    string(REGEX MATCHALL "[^\n]*:[0-9]+:[0-9]+: error:" complaints "${said}")
    foreach(complaint ${complaints})
      string(REGEX REPLACE ":[0-9]+:[0-9]+: error:$" "" file "${complaint}")
      file(RELATIVE_PATH shown "${root}" "${file}")
      list(APPEND differ "${shown}")
    endforeach()
    list(REMOVE_DUPLICATES differ)
    if(NOT differ)
      message(FATAL_ERROR "check_format: clang-format failed (${rc}):\n${said}")
    endif()
  endif()
endif()
list(LENGTH FILES checked)
if(differ)
  list(JOIN differ "\n  " listed)
  message(FATAL_ERROR "check_format: ${checked} files, these differ from clang-format's layout "
                      "(clang-format -i FILE):\n  ${listed}")
endif()
message(STATUS "check_format: ${checked} files as clang-format writes them")
