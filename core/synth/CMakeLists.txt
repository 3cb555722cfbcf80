# Synthetic takes with ground truth: a rig driven by Live Link curves, observed by virtual markers.
blendmap_folder_sources(sources core/synth)
blendmap_layer(synth FOLDER core/synth DEPS formats SOURCES ${sources})
