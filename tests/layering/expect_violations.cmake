# Runs CHECKER over FIXTURE and passes only when it fails reporting exactly the violations of
# EXPECTED: each expected line starts a reported line, and no other violation is reported.
#   cmake -DCHECKER=tools/check_layering.cmake -DFIXTURE=dir -DEXPECTED=file -P expect_violations.cmake
cmake_minimum_required(VERSION 3.22)
foreach(var CHECKER FIXTURE EXPECTED)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "expect_violations: -D${var}=... is required")
  endif()
endforeach()

execute_process(COMMAND "${CMAKE_COMMAND}" -DROOT=${FIXTURE} -P "${CHECKER}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(output "${out}${err}")
string(REPLACE ";" "," output "${output}")  # a CMake list below: no separators in it
message(STATUS "check_layering over ${FIXTURE} exited with ${rc}:\n${output}")
if(rc EQUAL 0)
  message(FATAL_ERROR "check_layering passed a tree that breaks the layering, expected it to fail")
endif()

file(STRINGS "${EXPECTED}" expected REGEX "^[^#]")
set(problems)
foreach(line IN LISTS expected)
  string(FIND "\n${output}" "\n${line}: " at)  # the explanation follows
  if(at EQUAL -1)
    list(APPEND problems "not reported: ${line}")
  endif()
endforeach()
# Every violation line ("file:line: #include ..." or "file:line: namespace eprosima ..."), to
# catch reports nobody expects.
string(REGEX MATCHALL "(^|\n)[^ \n]+:[0-9]+: (#include|namespace) [^\n]*" reported "${output}")
list(LENGTH reported reported_count)
list(LENGTH expected expected_count)
if(NOT reported_count EQUAL expected_count)
  list(APPEND problems "${reported_count} violations reported, expected ${expected_count}")
endif()
if(problems)
  list(JOIN problems "\n  " text)
  message(FATAL_ERROR "check_layering over ${FIXTURE}:\n  ${text}")
endif()
message(STATUS "check_layering failed on ${FIXTURE} as expected, naming its ${expected_count} violations")
