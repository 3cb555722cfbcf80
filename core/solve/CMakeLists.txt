# Min-sum loopy belief propagation (pose-pair and generalised set messages), energies, solver visitors.
blendmap_folder_sources(sources core/solve)
blendmap_layer(solve FOLDER core/solve DEPS model SOURCES ${sources})
