cmake_minimum_required(VERSION 3.20)
project(blendmap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BLENDMAP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BLENDMAP_BUILD_STUDIO "Build render/, ui/ and blendmap-studio (needs GLFW, Dear ImGui, OpenGL)" ON)
option(BLENDMAP_BUILD_BENCHMARKS "Build blendmap-bench (Google Benchmark)" ON)
# Issue 10: the sanitizer build (scripts/test.sh's build-asan/) and the libFuzzer targets (scripts/fuzz.sh's
# build-fuzz/). Both instrument every target, so a report points into the library, not only into the harness.
option(BLENDMAP_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BLENDMAP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies BLENDMAP_SANITIZE)" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

if(BLENDMAP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "BLENDMAP_FUZZ needs clang (libFuzzer); the fuzz targets are not built with ${CMAKE_CXX_COMPILER_ID}")
  set(BLENDMAP_FUZZ OFF)
endif()
if(BLENDMAP_SANITIZE OR BLENDMAP_FUZZ)
  # Undefined behaviour stops the program (a finding), it does not print and carry on.
  set(BLENDMAP_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${BLENDMAP_SANITIZER_FLAGS})
  add_link_options(${BLENDMAP_SANITIZER_FLAGS})
endif()
if(BLENDMAP_FUZZ)
  # Coverage feedback in every library; the executables link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyobjloader REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)  # Debian: nlohmann-json3-dev

# Sources include each other from the project root: #include "core/formats/rig.h".
set(BLENDMAP_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
include(cmake/blendmap_layers.cmake)

add_subdirectory(core)
if(BLENDMAP_BUILD_STUDIO)
  add_subdirectory(render)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(BLENDMAP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
if(BLENDMAP_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(tests/bench)
  else()
    message(STATUS "Google Benchmark not found: blendmap-bench is not built (Debian: libbenchmark-dev)")
  endif()
endif()
