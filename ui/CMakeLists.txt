# blendmap::ui — the studio's immediate-mode panels (Dear ImGui). Panels edit plain state structs (ui_state.h) and
# call the app through an interface (actions.h); no solver code here. Depends on blendmap::render and core.
find_package(PkgConfig REQUIRED)
# Debian's imgui.pc adds -lstb, which the font code needs.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

blendmap_folder_sources(UI_SOURCES ui)
blendmap_layer(ui FOLDER ui DEPS render SOURCES ${UI_SOURCES} LINKS PkgConfig::IMGUI)
