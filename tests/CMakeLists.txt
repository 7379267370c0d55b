find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests mirror the sources; system tests start real processes over real Fast DDS; layering
# checks the #include lines against docs/design.md §4.
foreach(suite core config output sim analysis idl runtime orchestrator deploy system layering)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
