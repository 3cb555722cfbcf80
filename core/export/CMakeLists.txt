# Exports of a retarget's results for DCC tools: glTF 2.0 binary with morph targets and a weights animation (via
# Debian's libtinygltf, a shared library), split shapes that reproduce the local blend, MDD point caches, Maya .anim,
# Live Link CSV, and reading a retarget output folder back.
find_package(TinyGLTF REQUIRED)
blendmap_folder_sources(sources core/export)
blendmap_layer(export FOLDER core/export DEPS blend SOURCES ${sources} PRIVATE_LINKS TinyGLTF::TinyGLTF)
