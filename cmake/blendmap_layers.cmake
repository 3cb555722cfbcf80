# One CMake target per layer, each seeing only the layers below it.
#
# Every source includes headers from the project root ("core/model/label_set.h"). A layer does not get the project
# root as its include directory: it gets a folder of its own in the build tree holding symbolic links to its own
# folder and to the folders of the layers it links (directly or not). A header of a layer above is then simply not
# there, so an include that runs back up fails to compile, naming the file, instead of holding by convention.
#
# blendmap_layer(<name> FOLDER <path from the root> [DEPS <layer>...] [SOURCES ...] [INTERFACE_ONLY])
#   creates target blendmap_<name> (alias blendmap::<name>), links DEPS publicly and records the visible folders.

function(blendmap_layer name)
  cmake_parse_arguments(L "" "FOLDER" "DEPS;SOURCES;LINKS;PRIVATE_LINKS" ${ARGN})
  set(visible ${L_FOLDER})
  foreach(dep ${L_DEPS})
    get_property(dep_visible GLOBAL PROPERTY BLENDMAP_LAYER_VISIBLE_${dep})
    if(NOT dep_visible)
      message(FATAL_ERROR "blendmap_layer(${name}): layer ${dep} must be declared before it is used")
    endif()
    list(APPEND visible ${dep_visible})
  endforeach()
  list(REMOVE_DUPLICATES visible)
  set_property(GLOBAL PROPERTY BLENDMAP_LAYER_VISIBLE_${name} ${visible})

  set(farm ${CMAKE_BINARY_DIR}/layers/${name})
  file(REMOVE_RECURSE ${farm})
  foreach(folder ${visible})
    get_filename_component(parent ${farm}/${folder} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${BLENDMAP_ROOT}/${folder} ${farm}/${folder} SYMBOLIC)
  endforeach()

  set(target blendmap_${name})
  add_library(${target} STATIC ${L_SOURCES})
  add_library(blendmap::${name} ALIAS ${target})
  target_include_directories(${target} PRIVATE ${farm})
  foreach(dep ${L_DEPS})
    target_link_libraries(${target} PUBLIC blendmap::${dep})
  endforeach()
  if(L_LINKS)
    target_link_libraries(${target} PUBLIC ${L_LINKS})
  endif()
  if(L_PRIVATE_LINKS)
    target_link_libraries(${target} PRIVATE ${L_PRIVATE_LINKS})
  endif()
endfunction()

# Sources of one folder (not recursive): a folder is a target.
function(blendmap_folder_sources out folder)
  file(GLOB sources CONFIGURE_DEPENDS ${BLENDMAP_ROOT}/${folder}/*.cpp)
  set(${out} ${sources} PARENT_SCOPE)
endfunction()
