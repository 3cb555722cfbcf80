# blendmap::ui — the studio's immediate-mode panels (Dear ImGui). Panels edit plain state structs (ui_state.h) and
# call the app through an interface (actions.h); no solver code here. Depends on blendmap::render and core.
find_package(PkgConfig REQUIRED)
# Debian's imgui.pc adds -lstb, which the font code needs.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

file(GLOB UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(blendmap_ui STATIC ${UI_SOURCES})
add_library(blendmap::ui ALIAS blendmap_ui)
target_include_directories(blendmap_ui PUBLIC ${BLENDMAP_ROOT})
target_link_libraries(blendmap_ui PUBLIC blendmap::render PkgConfig::IMGUI)
