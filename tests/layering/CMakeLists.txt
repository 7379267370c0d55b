# The layering rules of docs/design.md §4 (tools/check_layering.cmake), read from the #include lines:
# the tree holds them, and the checker fails on a tree that breaks each of them (fixture/),
# naming file, line, include and rule. Plain CMake scripts: nothing to build.
set(checker ${PROJECT_SOURCE_DIR}/tools/check_layering.cmake)
add_test(NAME layering.TreeHoldsTheRules COMMAND ${CMAKE_COMMAND} -P ${checker})
add_test(NAME layering.CheckerNamesEveryViolationOfTheFixture
         COMMAND ${CMAKE_COMMAND} -DCHECKER=${checker}
                 -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/fixture
                 -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/fixture.expected
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_violations.cmake)
set_tests_properties(layering.TreeHoldsTheRules layering.CheckerNamesEveryViolationOfTheFixture
                     PROPERTIES LABELS layering TIMEOUT 120)
