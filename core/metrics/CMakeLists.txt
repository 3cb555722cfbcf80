# Marker and dense errors, label flips, edge discontinuity, poses per frame.
blendmap_folder_sources(sources core/metrics)
blendmap_layer(metrics FOLDER core/metrics DEPS model SOURCES ${sources})
