# The retargeting model: feature graph, pose-set labels, patch (unary) costs.
blendmap_folder_sources(sources core/model)
blendmap_layer(model FOLDER core/model DEPS formats math SOURCES ${sources})
