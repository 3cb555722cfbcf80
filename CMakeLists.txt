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

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-restrict)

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
if(BLENDMAP_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(tests/bench)
  else()
    message(STATUS "Google Benchmark not found: blendmap-bench is not built (Debian: libbenchmark-dev)")
  endif()
endif()
