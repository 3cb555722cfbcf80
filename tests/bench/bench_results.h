#pragma once
// What blendmap-bench prints after the Google Benchmark table: per benchmark the median over repetitions of the time
// per iteration (wall clock and CPU), the targets of BENCHMARKS.md and the ratios between benchmarks of the same run.

#include <map>
#include <string>
#include <vector>

namespace blendmap::bench {

class Results {
 public:
  /// One repetition of a benchmark: milliseconds per iteration and its counters.
  void add(const std::string& name, double realMs, double cpuMs, const std::map<std::string, double>& counters);
  /// A value worth printing in the summary (agreement of labels, memory per frame, ...).
  void note(const std::string& key, double value) { notes_[key] = value; }
  bool has(const std::string& name) const { return runs_.count(name) > 0; }
  double medianRealMs(const std::string& name) const;
  double medianCpuMs(const std::string& name) const;
  double medianCounter(const std::string& name, const std::string& counter) const;
  int repetitions(const std::string& name) const;
  const std::map<std::string, double>& notes() const { return notes_; }

 private:
  struct Run {
    double realMs, cpuMs;
    std::map<std::string, double> counters;
  };
  std::map<std::string, std::vector<Run>> runs_;
  std::map<std::string, double> notes_;
};

Results& results();

}  // namespace blendmap::bench
