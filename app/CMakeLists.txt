# Colour maps and palettes of the studio and the eval figures: a layer of its own that sees nothing else (no core,
# no GL, no ImGui), linked by both.
blendmap_folder_sources(PALETTE_SOURCES app/palette)
blendmap_layer(palette FOLDER app/palette SOURCES ${PALETTE_SOURCES})

# The options `blendmap` and `blendmap-studio` share, declared once (names, defaults, ranges, help), and the CLI11
# parsing, presets and messages both use.
find_package(CLI11 REQUIRED)
file(GLOB OPTIONS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/options/*.cpp)
add_library(blendmap_options STATIC ${OPTIONS_SOURCES})
add_library(blendmap::options ALIAS blendmap_options)
target_link_libraries(blendmap_options PUBLIC blendmap::core CLI11::CLI11)

# The `blendmap` command line.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/batch/*.cpp)
add_executable(blendmap ${CLI_SOURCES})
target_link_libraries(blendmap PRIVATE blendmap::options blendmap::core blendmap::palette)

# The interactive studio (GLFW + Dear ImGui + OpenGL 3.3), issue #3.
if(BLENDMAP_BUILD_STUDIO)
  add_subdirectory(studio)
endif()

# Feasibility checks behind results/README.md (needs ../shared/data; not part of the tests).
add_executable(blendmap-oracles ${CMAKE_CURRENT_SOURCE_DIR}/oracles/oracles_main.cpp)
target_link_libraries(blendmap-oracles PRIVATE blendmap::core)
