# blendmap::core — the library, one target per folder, each linking only downwards (cmake/blendmap_layers.cmake makes
# a header of a higher layer invisible to a lower one). Eigen, tinyobjloader, tinygltf and the standard library only:
# no GL, no GLFW, no ImGui.
#
#   util -> math -> mesh -> formats -> align -> model -> solve, blend, metrics -> retarget -> pipeline
#                           formats, mesh -> synth -> demo
#                           formats -> export (glTF, MDD: libtinygltf)
foreach(layer util math mesh formats align model solve blend metrics retarget pipeline synth demo export)
  add_subdirectory(${layer})
endforeach()

# Everything in core, for the app and the tests.
add_library(blendmap_core INTERFACE)
add_library(blendmap::core ALIAS blendmap_core)
target_include_directories(blendmap_core INTERFACE ${BLENDMAP_ROOT})
target_link_libraries(blendmap_core INTERFACE blendmap::pipeline blendmap::demo blendmap::export)
