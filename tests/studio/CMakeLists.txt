# blendmap-studio suites (issue #3):
#   blendmap_studio_tests      the app's logic without a window or GL context: state, layout, the colour palettes
#                              (app/palette, shared with the eval figures), legends, picking, camera, lazy uploads,
#                              the incremental solve scheduler, sessions, export, the StudioApp actions
#   blendmap_studio_gui_tests  the real blendmap-studio window under xvfb-run (Mesa llvmpipe), asserting on the
#                              pixels of its screenshots; skips only when xvfb-run is missing
find_package(PkgConfig REQUIRED)
pkg_check_modules(STUDIO_TEST_STB REQUIRED IMPORTED_TARGET stb)
find_program(XVFB_RUN xvfb-run)

add_executable(blendmap_studio_tests
  ${CMAKE_CURRENT_SOURCE_DIR}/logic_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/palette_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scheduler_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/app_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/map_edit_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/session_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/visibility_test.cpp)
target_link_libraries(blendmap_studio_tests PRIVATE blendmap::studio_logic blendmap_test_support GTest::gtest
                      GTest::gtest_main)
gtest_discover_tests(blendmap_studio_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(blendmap_studio_gui_tests ${CMAKE_CURRENT_SOURCE_DIR}/gui_test.cpp)
target_link_libraries(blendmap_studio_gui_tests PRIVATE blendmap::core PkgConfig::STUDIO_TEST_STB GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(blendmap_studio_gui_tests PRIVATE
  BLENDMAP_STUDIO="$<TARGET_FILE:blendmap-studio>"
  BLENDMAP_XVFB_RUN="${XVFB_RUN}")
add_dependencies(blendmap_studio_gui_tests blendmap-studio)
# Each test starts its own Xvfb through `xvfb-run -a`; run them one at a time so two cores are not oversubscribed.
gtest_discover_tests(blendmap_studio_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
