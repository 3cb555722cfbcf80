# blendmap-bench: Google Benchmark timings of the engine on the real data (../shared/data), recorded in
# BENCHMARKS.md. Benchmarks live beside the tests but are never part of the test run (nothing here is registered
# with CTest). Run: build/tests/bench/blendmap-bench (see BENCHMARKS.md for the command and options).

add_executable(blendmap-bench
  bench_main.cpp
  bench_data.cpp
  bench_causal.cpp
  bench_dense.cpp
  bench_mesh.cpp
  bench_rig_cache.cpp)
target_include_directories(blendmap-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(blendmap-bench PRIVATE blendmap::core benchmark::benchmark)
target_compile_definitions(blendmap-bench PRIVATE BLENDMAP_SHARED_DATA="${BLENDMAP_ROOT}/../shared/data")
