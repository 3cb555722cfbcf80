# Take-to-rig alignment (similarity on the neutral frame, rigid stabilisation), the global pose weight fit it shares
# with the global solver, and marker-map fitting.
blendmap_folder_sources(sources core/align)
blendmap_layer(align FOLDER core/align DEPS formats math SOURCES ${sources})
