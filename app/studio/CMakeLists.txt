# blendmap-studio: the interactive viewer and editor (issue #3).
#   blendmap_studio_logic  everything but the window (testable without GL: tests/studio/):
#     studio_app            the entry point: the document's life, the per-frame update, sessions
#     studio_actions        its ui::Actions, what the panels ask of it
#     document, session     what is open (rig, take, map, Retargeter; loaded off the UI thread) and saved sessions
#     solve_scheduler       incremental re-solves on a worker when the parameters change
#     view_slot             one viewport's mesh, markers, colours and legend, rebuilt only when they changed
#     face_coloring, visibility   colourings (colours from app/palette) and legends, the vertices in view
#     timeline_model, curves_model, hover_inspector, inspector   what the Timeline, Curves and Inspector show
#     map_editor            marker map corrections: undo, save, the rebuild queue, the overlay
#     playback_clock, picking, view_description, export_job, cache_key   playback, picking, screenshot JSON,
#                           export, cache keys
#   blendmap-studio        main.cpp + studio_window.cpp: GLFW, Dear ImGui's GLFW/OpenGL3 backends, the GlRenderer
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED)

set(STUDIO_WINDOW_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/studio_window.cpp)
file(GLOB STUDIO_LOGIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM STUDIO_LOGIC_SOURCES ${STUDIO_WINDOW_SOURCES})

add_library(blendmap_studio_logic STATIC ${STUDIO_LOGIC_SOURCES})
add_library(blendmap::studio_logic ALIAS blendmap_studio_logic)
target_include_directories(blendmap_studio_logic PUBLIC ${BLENDMAP_ROOT})
target_link_libraries(blendmap_studio_logic PUBLIC blendmap::ui blendmap::render blendmap::core blendmap::palette)

add_executable(blendmap-studio ${STUDIO_WINDOW_SOURCES})
target_link_libraries(blendmap-studio PRIVATE blendmap::studio_logic blendmap::options glfw OpenGL::GL ${CMAKE_DL_LIBS})
