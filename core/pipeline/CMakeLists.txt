# One call from files to outputs: retarget a whole take, evaluate it, write labels, curves, mesh and report.
blendmap_folder_sources(sources core/pipeline)
blendmap_layer(pipeline FOLDER core/pipeline DEPS retarget SOURCES ${sources})
