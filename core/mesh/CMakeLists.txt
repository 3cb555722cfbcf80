# Polygon-mesh adjacency and geodesics on the neutral.
blendmap_folder_sources(sources core/mesh)
blendmap_layer(mesh FOLDER core/mesh DEPS util SOURCES ${sources})
