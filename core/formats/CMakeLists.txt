# Readers and writers of rigs (OBJ folders, rig.json), takes (CSV, TRC, Maya ASCII, C3D), marker maps, PC2 and
# Live Link Face CSV, and the in-memory Rig and Take they produce.
find_package(TinyGLTF REQUIRED)
find_package(assimp REQUIRED)
blendmap_folder_sources(sources core/formats)
blendmap_layer(formats FOLDER core/formats DEPS mesh SOURCES ${sources}
               PRIVATE_LINKS tinyobjloader::tinyobjloader_double TinyGLTF::TinyGLTF assimp::assimp)
target_compile_definitions(blendmap_formats PRIVATE TINYOBJLOADER_USE_DOUBLE)
