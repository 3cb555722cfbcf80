find_package(GTest REQUIRED)
include(GoogleTest)

# What every suite shares (support/): temporary folders, running the CLI, finding ../shared/data, small rigs.
add_library(blendmap_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/tiny_rig.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/c3d_writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/maya_scenes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/glb_playback.cpp)
target_include_directories(blendmap_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(blendmap_test_support PUBLIC blendmap::core)
# Tests find the real data and the built CLI through these.
target_compile_definitions(blendmap_test_support PRIVATE
  BLENDMAP_SHARED_DATA="${BLENDMAP_ROOT}/../shared/data"
  BLENDMAP_CLI="$<TARGET_FILE:blendmap>"
  BLENDMAP_SOURCE_DIR="${BLENDMAP_ROOT}")
# The CLI tests check that blendmap and blendmap-studio enforce the limits of the options they share alike.
if(TARGET blendmap-studio)
  target_compile_definitions(blendmap_test_support PRIVATE BLENDMAP_STUDIO_BIN="$<TARGET_FILE:blendmap-studio>")
else()
  target_compile_definitions(blendmap_test_support PRIVATE BLENDMAP_STUDIO_BIN="")
endif()

# One binary for the library's suites: every tests/core/*_test.cpp.
file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp)
add_executable(blendmap_core_tests ${CORE_TESTS})
# The glTF export tests parse the .glb back with tinygltf (the library the writer uses only to serialise).
find_package(TinyGLTF REQUIRED)
target_link_libraries(blendmap_core_tests PRIVATE blendmap_test_support GTest::gtest GTest::gtest_main TinyGLTF::TinyGLTF)
add_dependencies(blendmap_core_tests blendmap)
if(TARGET blendmap-studio)
  add_dependencies(blendmap_core_tests blendmap-studio)
endif()
gtest_discover_tests(blendmap_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# blendmap-studio's suites (logic without a window, and the real window under xvfb-run).
if(BLENDMAP_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
