#pragma once
// Progress of a long command on stderr: what `retarget`, `batch`, `eval` and `export` show while they work.
//
// On a terminal (stderr is a tty) one line is redrawn in place, at most ten times a second:
//   retarget [##########..........]  50% solving  21.3 %/s  0:02 elapsed  0:02 left
// Elsewhere (a log file, a Slurm job's output) a plain line is printed every `interval` seconds (5 s by default, so a
// shorter run prints none; $BLENDMAP_PROGRESS_INTERVAL overrides it, 0 prints every update), so logs stay short:
//   retarget: 50% solving, 21.3 %/s, 2 s elapsed, about 2 s left
// Quiet reporters print nothing. The rate is units done per second since the start (per minute when below one per
// second); time left is what is left at that rate.

#include <chrono>
#include <iosfwd>
#include <string>

namespace blendmap::app {

class ProgressReporter {
 public:
  /// `task` prefixes every line ("retarget"); `unit` names what `done` counts ("%", "takes", "runs").
  ProgressReporter(std::string task, std::string unit, bool quiet);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Reports `done` of `total` units in `stage`. Returns true (a reporter never cancels), so it can be a job's
  /// progress callback.
  bool update(double done, double total, const std::string& stage);
  /// Erases the bar (terminal) so the caller can print a line; the next update draws it again at once.
  void clear();
  /// Ends the display: clears the terminal line; a plain reporter prints "<task>: <message>" if it is not empty.
  void finish(const std::string& message = "");

  /// Whether stderr is a terminal (the bar) or not (plain lines). For tests: BLENDMAP_PROGRESS=plain|bar forces it.
  static bool stderrIsTerminal();

 private:
  using Clock = std::chrono::steady_clock;
  std::string line(double done, double total, const std::string& stage, bool bar) const;

  std::string task_, unit_;
  bool quiet_ = false, terminal_ = false, drawn_ = false, finished_ = false;
  double interval_ = 5.0;
  Clock::time_point start_, last_;
  bool printed_ = false;
  size_t lastWidth_ = 0;
};

/// "0:07", "12:03", "1:02:03" for seconds.
std::string formatDuration(double seconds);

}  // namespace blendmap::app
