find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests mirror the sources; system tests start real processes over real Fast DDS; layering
# checks the #include lines against docs/design.md §4; format, the layout against .clang-format.
set(otaform_test_suites core config output sim analysis idl runtime orchestrator channel agent deploy
                        system
                        layering format)
if(OTAFORM_SANITIZE)
  # The sanitizer build (tools/sanitize.sh) runs the unit tests, not the processes.
  list(REMOVE_ITEM otaform_test_suites system)
endif()
foreach(suite ${otaform_test_suites})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
