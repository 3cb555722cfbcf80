# Errors, atomic files, text files, JSON, random numbers: what every layer uses.
blendmap_folder_sources(sources core/util)
blendmap_layer(util FOLDER core/util SOURCES ${sources} LINKS Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json)
