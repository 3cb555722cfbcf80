# The `blendmap` command line.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(blendmap ${CLI_SOURCES})
target_link_libraries(blendmap PRIVATE blendmap::core)
