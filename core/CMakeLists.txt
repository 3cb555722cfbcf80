# blendmap::core — the library. Eigen, tinyobjloader and the standard library only: no GL, no GLFW, no ImGui.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(blendmap_core STATIC ${CORE_SOURCES})
add_library(blendmap::core ALIAS blendmap_core)
target_include_directories(blendmap_core PUBLIC ${BLENDMAP_ROOT})
target_link_libraries(blendmap_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE tinyobjloader::tinyobjloader_double)
target_compile_definitions(blendmap_core PRIVATE TINYOBJLOADER_USE_DOUBLE)

# Vectorised kernels (core/simd/kernels.h): the portable variant is always built; on x86-64 the same source is also
# compiled for AVX2 and AVX-512 and chosen at run time. No FMA contraction anywhere, so every variant computes
# bitwise what the scalar reference computes. The default build stays portable: no -march=native.
include(CheckCXXCompilerFlag)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simd/kernels_generic.cpp PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  check_cxx_compiler_flag("-mavx2" BLENDMAP_CXX_HAS_AVX2)
  check_cxx_compiler_flag("-mavx512f -mavx512vl -mavx512bw -mavx512dq" BLENDMAP_CXX_HAS_AVX512)
  if(BLENDMAP_CXX_HAS_AVX2)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simd/kernels_avx2.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off" COMPILE_DEFINITIONS BLENDMAP_HAVE_AVX2_KERNELS)
  endif()
  if(BLENDMAP_CXX_HAS_AVX512)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simd/kernels_avx512.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512bw;-mavx512dq;-mno-fma;-ffp-contract=off"
      COMPILE_DEFINITIONS BLENDMAP_HAVE_AVX512_KERNELS)
  endif()
endif()
