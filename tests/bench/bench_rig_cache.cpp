// Loading ICT-FaceKit (58 OBJs, 26,719 vertices) cold from its OBJ files and warm from the rig cache
// (core/formats/rig_cache.h), in the same run: the ratio BENCHMARKS.md records. The warm load includes hashing the
// rig's files (the cache key: every byte of the 143 MB), reading the entry, checking its payload hash and
// Rig::validate; the content-key line times the hashing alone. The cache lives in a temporary folder.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bench_results.h"
#include "core/formats/rig_cache.h"
#include "core/formats/rig_io.h"

namespace blendmap::bench {
namespace {

namespace fs = std::filesystem;

std::string ictPath() {
  const char* env = std::getenv("BLENDMAP_SHARED_DATA");
  const std::string path = std::string(env ? env : BLENDMAP_SHARED_DATA) + "/ict-facekit";
  if (!fs::is_directory(path)) {
    std::fprintf(stderr, "blendmap-bench: %s is missing (the rig benchmarks need ../shared/data)\n", path.c_str());
    std::exit(1);
  }
  return path;
}

/// A cache folder for this run, removed at exit.
struct BenchCache {
  std::string dir = (fs::temp_directory_path() / ("blendmap-bench-rig-cache-" + std::to_string(getpid()))).string();
  ~BenchCache() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};
BenchCache& benchCache() {
  static BenchCache c;
  return c;
}

void BM_RigLoadObjCold(benchmark::State& state) {
  const std::string path = ictPath();
  for (auto _ : state) {
    core::Rig rig = core::loadRig(path);
    benchmark::DoNotOptimize(rig.neutral.data());
  }
}

void BM_RigLoadCacheWarm(benchmark::State& state) {
  const std::string path = ictPath();
  core::RigCacheOptions cache{benchCache().dir, ""};
  core::loadRigCached(path, {}, cache);  // fill the cache (untimed)
  core::RigCacheStatus status;
  for (auto _ : state) {
    core::Rig rig = core::loadRigCached(path, {}, cache, &status);
    benchmark::DoNotOptimize(rig.neutral.data());
  }
  if (status.outcome != core::RigCacheStatus::Outcome::Hit) state.SkipWithError("the warm load was not a cache hit");
  std::error_code ec;
  results().note("rig cache entry, MB", static_cast<double>(fs::file_size(status.file, ec)) / 1e6);
}

void BM_RigContentKey(benchmark::State& state) {
  const std::string path = ictPath();
  for (auto _ : state) benchmark::DoNotOptimize(core::rigContentKey(path));
}

BENCHMARK(BM_RigLoadObjCold)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);
BENCHMARK(BM_RigLoadCacheWarm)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);
BENCHMARK(BM_RigContentKey)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

}  // namespace
}  // namespace blendmap::bench
