# Small dense solvers (bounded QP, closed-form pose-pair and pose-set QPs) and the vectorised kernels.
blendmap_folder_sources(sources core/math)
blendmap_layer(math FOLDER core/math DEPS util SOURCES ${sources})

# Vectorised kernels (core/math/kernels.h): the portable variant is always built; on x86-64 the same source is also
# compiled for AVX2 and AVX-512 and chosen at run time. No FMA contraction anywhere, so every variant computes
# bitwise what the scalar reference computes. The default build stays portable: no -march=native.
include(CheckCXXCompilerFlag)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kernels_generic.cpp PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  check_cxx_compiler_flag("-mavx2" BLENDMAP_CXX_HAS_AVX2)
  check_cxx_compiler_flag("-mavx512f -mavx512vl -mavx512bw -mavx512dq" BLENDMAP_CXX_HAS_AVX512)
  if(BLENDMAP_CXX_HAS_AVX2)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kernels_avx2.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off" COMPILE_DEFINITIONS BLENDMAP_HAVE_AVX2_KERNELS)
  endif()
  if(BLENDMAP_CXX_HAS_AVX512)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/kernels_avx512.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512bw;-mavx512dq;-mno-fma;-ffp-contract=off"
      COMPILE_DEFINITIONS BLENDMAP_HAVE_AVX512_KERNELS)
  endif()
endif()
