// blendmap-bench's main: Google Benchmark's runner with a console reporter that also collects every repetition, then
// a summary of medians, targets and same-run ratios (the numbers BENCHMARKS.md records).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "bench_results.h"
#include "core/math/kernels.h"

namespace blendmap::bench {

void Results::add(const std::string& name, double realMs, double cpuMs, const std::map<std::string, double>& c) {
  runs_[name].push_back({realMs, cpuMs, c});
}

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

double Results::medianRealMs(const std::string& name) const {
  std::vector<double> v;
  for (const Run& r : runs_.at(name)) v.push_back(r.realMs);
  return median(v);
}
double Results::medianCpuMs(const std::string& name) const {
  std::vector<double> v;
  for (const Run& r : runs_.at(name)) v.push_back(r.cpuMs);
  return median(v);
}
double Results::medianCounter(const std::string& name, const std::string& counter) const {
  std::vector<double> v;
  for (const Run& r : runs_.at(name))
    if (r.counters.count(counter)) v.push_back(r.counters.at(counter));
  return median(v);
}
int Results::repetitions(const std::string& name) const {
  return static_cast<int>(runs_.at(name).size());
}

Results& results() {
  static Results r;
  return r;
}

namespace {

double toMs(double t, benchmark::TimeUnit unit) {
  switch (unit) {
    case benchmark::kNanosecond:
      return t * 1e-6;
    case benchmark::kMicrosecond:
      return t * 1e-3;
    case benchmark::kMillisecond:
      return t;
    case benchmark::kSecond:
      return t * 1e3;
  }
  return t;
}

class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      std::map<std::string, double> counters;
      for (const auto& [k, c] : r.counters) counters[k] = c.value;
      results().add(r.run_name.function_name, toMs(r.GetAdjustedRealTime(), r.time_unit),
                    toMs(r.GetAdjustedCPUTime(), r.time_unit), counters);
    }
  }
};

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "?";
}

void printSummary(const std::string& loadBefore) {
  const Results& R = results();
  std::printf(
      "\n==== blendmap-bench summary (medians over repetitions; wall clock, and CPU time of the timed thread) ====\n");
  std::printf("machine: %s, %u hardware threads; kernels: %s; load average before %s, after %s\n", cpuModel().c_str(),
              std::thread::hardware_concurrency(), core::simd::kernels().name, loadBefore.c_str(),
              loadAverage().c_str());
  auto line = [&](const char* what, const std::string& name, double perIterDivisor, const char* unit) {
    if (!R.has(name)) return;
    std::printf("  %-58s %10.3f %s wall  %10.3f %s cpu  (%d reps)\n", what, R.medianRealMs(name) / perIterDivisor, unit,
                R.medianCpuMs(name) / perIterDivisor, unit, R.repetitions(name));
  };
  if (R.has("BM_CausalFast")) {
    const double frames = R.medianCounter("BM_CausalFast", "frames");
    line("causal BP + unary, 1 thread, fast: per frame", "BM_CausalFast", frames, "ms");
    const double fastWall = 1000.0 * frames / R.medianRealMs("BM_CausalFast");
    const double fastCpu = 1000.0 * frames / R.medianCpuMs("BM_CausalFast");
    std::printf("  %-58s %10.1f fps wall %10.1f fps cpu  (target >= 300)\n", "  = frames per second", fastWall,
                fastCpu);
    if (R.has("BM_CausalReferenceDouble")) {
      const double rf = R.medianCounter("BM_CausalReferenceDouble", "frames");
      line("causal BP + unary, 1 thread, plain double reference: per frame", "BM_CausalReferenceDouble", rf, "ms");
      const double refWall = 1000.0 * rf / R.medianRealMs("BM_CausalReferenceDouble");
      const double refCpu = 1000.0 * rf / R.medianCpuMs("BM_CausalReferenceDouble");
      std::printf("  %-58s %10.1f fps wall %10.1f fps cpu\n", "  = frames per second", refWall, refCpu);
      std::printf("  %-58s %10.1fx wall %10.1fx cpu\n", "  ratio fast / reference", fastWall / refWall,
                  fastCpu / refCpu);
    }
  }
  for (const auto& [name, what] :
       {std::pair<const char*, const char*>{"BM_CausalFastTwoThreads", "causal BP + unary, BP sweeps on 2 threads"},
        {"BM_CausalFastColdStart", "causal BP + unary, 1 thread, no warm start"}})
    if (R.has(name) && R.has("BM_CausalFast")) {
      line((std::string(what) + ": per frame").c_str(), name, R.medianCounter(name, "frames"), "ms");
      std::printf("  %-58s %10.2fx wall  mean sweeps %.2f (warm, 1 thread: %.2f)\n", "  time / fast (1 thread, warm)",
                  R.medianRealMs(name) / R.medianRealMs("BM_CausalFast"), R.medianCounter(name, "mean_sweeps"),
                  R.medianCounter("BM_CausalFast", "mean_sweeps"));
    }
  line("re-solve one frame after a k_s change (cached, warm)", "BM_ResolveAfterKsChange", 1.0, "ms");
  line("re-solve one frame after a k_t change (cached, warm)", "BM_ResolveAfterKtChange", 1.0, "ms");
  line("one BP iteration, fast message (kernels, skip unchanged)", "BM_BpIterationFast", 1.0, "ms");
  line("one BP iteration, fast message (kernels, every message)", "BM_BpIterationFastNoSkip", 1.0, "ms");
  line("one BP iteration, fast message (scalar)", "BM_BpIterationFastScalar", 1.0, "ms");
  line("one BP iteration, textbook O(L^2) message", "BM_BpIterationTextbook", 1.0, "ms");
  for (const char* fast : {"BM_BpIterationFast", "BM_BpIterationFastNoSkip"})
    if (R.has(fast) && R.has("BM_BpIterationTextbook"))
      std::printf("  %-58s %10.0fx wall %10.0fx cpu  (target >= 100)\n",
                  fast == std::string("BM_BpIterationFast") ? "  ratio textbook / fast (skip unchanged)"
                                                            : "  ratio textbook / fast (every message)",
                  R.medianRealMs("BM_BpIterationTextbook") / R.medianRealMs(fast),
                  R.medianCpuMs("BM_BpIterationTextbook") / R.medianCpuMs(fast));
  line("unary costs of one frame (projection + all labels)", "BM_UnaryFrame", 1.0, "ms");
  line("unary label kernel alone, one frame", "BM_UnaryKernelOnly", 1.0, "ms");
  if (R.has("BM_UnaryThroughRetargeter"))
    line("unary costs through Retargeter::frameCosts, per frame of the take", "BM_UnaryThroughRetargeter",
         R.medianCounter("BM_UnaryThroughRetargeter", "frames"), "ms");
  if (R.has("BM_DenseFrame")) {
    const double frames = R.medianCounter("BM_DenseFrame", "frames");
    line("dense (9,409 features, mesh edges), 2 threads: per frame", "BM_DenseFrame", frames * 1000.0, "s ");
    std::printf("  %-58s %10.3f s  (target <= 0.5)\n", "  = wall seconds per frame",
                R.medianRealMs("BM_DenseFrame") / (frames * 1000.0));
    std::printf("  %-58s %10.3f s\n", "  of which unary costs (wall)",
                R.medianCounter("BM_DenseFrame", "unary_s_per_frame"));
    std::printf("  %-58s %10.3f s\n", "  of which BP (wall)", R.medianCounter("BM_DenseFrame", "bp_s_per_frame"));
  }
  line("dense, 1 thread: per frame", "BM_DenseFrameOneThread",
       1000.0 *
           std::max(1.0, R.has("BM_DenseFrameOneThread") ? R.medianCounter("BM_DenseFrameOneThread", "frames") : 1.0),
       "s ");
  line("ICT-FaceKit rig load, cold: parse 58 OBJs (loadRig)", "BM_RigLoadObjCold", 1.0, "ms");
  line("ICT-FaceKit rig load, warm rig cache (hash files + read entry)", "BM_RigLoadCacheWarm", 1.0, "ms");
  line("  of which the content key (hash of the rig's 143 MB)", "BM_RigContentKey", 1.0, "ms");
  if (R.has("BM_RigLoadObjCold") && R.has("BM_RigLoadCacheWarm"))
    std::printf("  %-58s %10.1fx wall %10.1fx cpu\n", "  ratio cold / warm",
                R.medianRealMs("BM_RigLoadObjCold") / R.medianRealMs("BM_RigLoadCacheWarm"),
                R.medianCpuMs("BM_RigLoadObjCold") / R.medianCpuMs("BM_RigLoadCacheWarm"));
  for (const auto& [k, v] : R.notes()) std::printf("  %-58s %14.6g\n", k.c_str(), v);
}

}  // namespace
}  // namespace blendmap::bench

int main(int argc, char** argv) {
  const std::string loadBefore = blendmap::bench::loadAverage();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  blendmap::bench::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  blendmap::bench::printSummary(loadBefore);
  benchmark::Shutdown();
  return 0;
}
