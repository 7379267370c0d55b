# The tree's C++ is clang-format's layout (tools/check_format.cmake), and the check fails on a file
# that is not (misformatted.cc.in). clang-format comes with tools/setup.sh's test packages.
find_program(CLANG_FORMAT NAMES clang-format clang-format-14 REQUIRED)
set(checker ${PROJECT_SOURCE_DIR}/tools/check_format.cmake)
add_test(NAME format.TheTreeIsFormatted
         COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -P ${checker})
add_test(NAME format.TheCheckFailsOnAMisformattedFile
         COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT}
                 -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/misformatted.cc.in -DASSUME=misformatted.cc
                 -P ${checker})
# Passes only on the checker's refusal naming the file (not on any failure, e.g. no clang-format).
set_tests_properties(format.TheCheckFailsOnAMisformattedFile PROPERTIES PASS_REGULAR_EXPRESSION
                     "-i FILE\\):[\n ]*[^\n]*tests/format/misformatted\\.cc\\.in")
set_tests_properties(format.TheTreeIsFormatted format.TheCheckFailsOnAMisformattedFile
                     PROPERTIES LABELS format TIMEOUT 300)
