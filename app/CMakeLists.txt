# The `blendmap` command line.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp)
add_executable(blendmap ${CLI_SOURCES})
target_link_libraries(blendmap PRIVATE blendmap::core)

# The interactive studio (GLFW + Dear ImGui + OpenGL 3.3), issue #3.
if(BLENDMAP_BUILD_STUDIO)
  add_subdirectory(studio)
endif()

# Feasibility checks behind results/README.md (needs ../shared/data; not part of the tests).
add_executable(blendmap-oracles ${CMAKE_CURRENT_SOURCE_DIR}/oracles/oracles_main.cpp)
target_link_libraries(blendmap-oracles PRIVATE blendmap::core)
