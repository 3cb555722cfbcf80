# Blending of the chosen pose sets into a mesh (partition of unity over features).
blendmap_folder_sources(sources core/blend)
blendmap_layer(blend FOLDER core/blend DEPS model SOURCES ${sources})
