# blendmap::render — OpenGL 3.3 core drawing of the face, marker points and error lines, behind a small interface
# (render/renderer.h) so tests run without a window. Depends on blendmap::core only; GL entry points come from
# libepoxy. The GLSL in /shaders is embedded at build time (embed_shaders.cmake), never read at run time.
find_package(OpenGL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${BLENDMAP_ROOT}/shaders/*.glsl)
list(SORT SHADER_FILES)
string(REPLACE ";" "|" SHADER_FILES_ARG "${SHADER_FILES}")
set(EMBEDDED_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${EMBEDDED_SHADERS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED_SHADERS_CPP} "-DFILES=${SHADER_FILES_ARG}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)

blendmap_folder_sources(RENDER_SOURCES render)
blendmap_layer(render FOLDER render DEPS pipeline demo SOURCES ${RENDER_SOURCES} ${EMBEDDED_SHADERS_CPP}
               PRIVATE_LINKS PkgConfig::EPOXY OpenGL::GL PkgConfig::STB)
