# blendmap::core — the library. Eigen, tinyobjloader and the standard library only: no GL, no GLFW, no ImGui.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(blendmap_core STATIC ${CORE_SOURCES})
add_library(blendmap::core ALIAS blendmap_core)
target_include_directories(blendmap_core PUBLIC ${BLENDMAP_ROOT})
target_link_libraries(blendmap_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE tinyobjloader::tinyobjloader_double)
target_compile_definitions(blendmap_core PRIVATE TINYOBJLOADER_USE_DOUBLE)
