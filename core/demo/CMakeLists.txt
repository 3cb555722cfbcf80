# The embedded default: a procedural demo rig and a scripted take with truth.
blendmap_folder_sources(sources core/demo)
blendmap_layer(demo FOLDER core/demo DEPS synth SOURCES ${sources})
