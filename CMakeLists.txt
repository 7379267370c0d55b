cmake_minimum_required(VERSION 3.22)
project(otaform VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Every executable lands in build/bin so the launcher finds its siblings.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(OTAFORM_BUILD_TESTS "Build the unit and system tests" ON)
option(OTAFORM_BUILD_BENCH "Build the benchmarks" ON)
# docs/fuzzing.md. OTAFORM_SANITIZE: everything built with ASan + UBSan (any compiler).
# OTAFORM_FUZZ: only the libFuzzer targets of fuzz/ and the libraries they test, instrumented
# (clang, a build folder of its own: tools/fuzz.sh).
option(OTAFORM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OTAFORM_FUZZ "Build only the libFuzzer targets (fuzz/); needs clang" OFF)

# Unity builds (CMake's UNITY_BUILD): every target compiles its sources in batches of 8, so that
# Fast DDS, nlohmann::json, Eigen, CLI11 and GoogleTest are parsed once per batch instead of once
# per file (a fresh build on 2 cores: docs/development.md). Sources that share a batch
# share their anonymous namespaces: a name defined twice is a compile error, never a silent mix.
# -DOTAFORM_UNITY_BUILD=OFF for quicker rebuilds of one changed file while developing.
option(OTAFORM_UNITY_BUILD "Compile each target's sources in batches (unity build)" ON)
set(CMAKE_UNITY_BUILD ${OTAFORM_UNITY_BUILD})

set(otaform_sanitizers -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
if(OTAFORM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OTAFORM_FUZZ=ON needs clang (libFuzzer): CC=clang CXX=clang++ cmake ...")
  endif()
  # fuzzer-no-link: coverage for libFuzzer in the libraries; the targets link -fsanitize=fuzzer.
  # Debug info comes from the build type (tools/fuzz.sh: -gline-tables-only, file and line in
  # the reports); a -g here would come later on the command line and override it.
  add_compile_options(-fsanitize=fuzzer-no-link ${otaform_sanitizers} -fno-omit-frame-pointer)
  add_link_options(${otaform_sanitizers})
  set(OTAFORM_BUILD_TESTS OFF)
  set(OTAFORM_BUILD_BENCH OFF)
elseif(OTAFORM_SANITIZE)
  add_compile_options(${otaform_sanitizers} -fno-omit-frame-pointer -g)
  add_link_options(${otaform_sanitizers})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

add_library(otaform_warnings INTERFACE)
# -Werror=switch-enum: every switch over an enum names each of its values (no default: a new
# value is a compile error where it must be handled).
target_compile_options(otaform_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Werror=switch -Werror=switch-enum)
if(OTAFORM_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # A batch #includes its sources, and GCC takes an included file for a header: a class of a .cc
  # with a member of that file's anonymous namespace would be a real problem in a header, not here.
  target_compile_options(otaform_warnings INTERFACE -Wno-subobject-linkage)
endif()

set(otaform_components core config output sim analysis idl runtime agent channel orchestrator deploy cli)
if(OTAFORM_FUZZ)
  set(otaform_components core config idl)  # what the fuzz targets test
endif()
foreach(component ${otaform_components})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# What `otaform` needs at run time, and no more: the front door and the three processes it
# launches from its own folder. tools/paper.sh builds only this; tools/test.sh builds everything.
if(NOT OTAFORM_FUZZ)
  add_custom_target(otaform_programs)
  add_dependencies(otaform_programs otaform otaform-agent otaform-channel otaform-orchestrator)
endif()

if(OTAFORM_BUILD_TESTS)
  enable_testing()
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
    add_subdirectory(tests)
  endif()
endif()
# `import otaform` (python/CMakeLists.txt): built where pybind11 and Python's headers are, with
# its pytest suite among the tests.
if(NOT OTAFORM_FUZZ)
  add_subdirectory(python)
endif()
# Fuzz targets: libFuzzer runs (OTAFORM_FUZZ) or replays of their corpus as unit tests.
if(OTAFORM_FUZZ OR OTAFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(OTAFORM_BUILD_BENCH)
  if(EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
