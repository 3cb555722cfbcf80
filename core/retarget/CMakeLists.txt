# The Retargeter: a rig, a take and a map solved frame by frame with any solver kind.
blendmap_folder_sources(sources core/retarget)
blendmap_layer(retarget FOLDER core/retarget DEPS solve blend metrics align SOURCES ${sources})
