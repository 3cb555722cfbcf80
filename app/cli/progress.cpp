#include "app/cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

namespace blendmap::app {

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

bool ProgressReporter::stderrIsTerminal() {
  if (const char* forced = std::getenv("BLENDMAP_PROGRESS")) {
    if (std::strcmp(forced, "plain") == 0) return false;
    if (std::strcmp(forced, "bar") == 0) return true;
  }
  return isatty(STDERR_FILENO) != 0;
}

ProgressReporter::ProgressReporter(std::string task, std::string unit, bool quiet)
    : task_(std::move(task)), unit_(std::move(unit)), quiet_(quiet), terminal_(stderrIsTerminal()) {
  if (const char* s = std::getenv("BLENDMAP_PROGRESS_INTERVAL")) {
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end != s && std::isfinite(v) && v >= 0) interval_ = v;
  }
  start_ = last_ = Clock::now();
}

ProgressReporter::~ProgressReporter() {
  if (!finished_ && drawn_) std::cerr << "\n" << std::flush;  // an error follows: keep the last state visible
}

std::string ProgressReporter::line(double done, double total, const std::string& stage, bool bar) const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double fraction = total > 0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const bool perMinute = rate > 0 && rate < 1.0 && unit_ != "%";
  char rateText[64];
  std::snprintf(rateText, sizeof rateText, "%.3g %s/%s", perMinute ? rate * 60 : rate, unit_.c_str(),
                perMinute ? "min" : "s");
  const double left = rate > 0 ? (total - done) / rate : NAN;
  char pct[16];
  std::snprintf(pct, sizeof pct, "%3.0f%%", 100.0 * fraction);
  std::string s;
  if (bar) {
    const int width = 20, full = static_cast<int>(std::floor(fraction * width));
    s = task_ + " [" + std::string(full, '#') + std::string(width - full, '.') + "] " + pct + " " + stage + "  " +
        rateText + "  " + formatDuration(elapsed) + " elapsed  " +
        (std::isfinite(left) ? formatDuration(left) + " left" : std::string("?"));
  } else {
    s = task_ + ": " + pct + " " + stage + ", " + rateText + ", " + formatDuration(elapsed) + " elapsed, " +
        (std::isfinite(left) ? "about " + formatDuration(left) + " left" : "time left unknown");
  }
  return s;
}

bool ProgressReporter::update(double done, double total, const std::string& stage) {
  if (quiet_ || finished_) return true;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (terminal_) {
    if (drawn_ && since < 0.1 && done < total) return true;  // the end is always drawn
    std::string s = line(done, total, stage, true);
    const size_t width = s.size();
    if (width < lastWidth_) s += std::string(lastWidth_ - width, ' ');
    lastWidth_ = width;
    std::cerr << "\r" << s << std::flush;
    drawn_ = true;
  } else {
    if (since < interval_) return true;  // a run shorter than the interval prints nothing
    std::cout << std::flush;             // what the command printed so far comes first in a log of both streams
    std::cerr << line(done, total, stage, false) << "\n" << std::flush;
    printed_ = true;
  }
  last_ = now;
  return true;
}

void ProgressReporter::clear() {
  if (quiet_ || !terminal_ || !drawn_) return;
  std::cerr << "\r" << std::string(lastWidth_, ' ') << "\r" << std::flush;
  drawn_ = false;
}

void ProgressReporter::finish(const std::string& message) {
  if (quiet_ || finished_) return;
  finished_ = true;
  if (terminal_) {
    if (drawn_) std::cerr << "\r" << std::string(lastWidth_, ' ') << "\r" << std::flush;
  } else if (!message.empty()) {
    std::cerr << task_ << ": " << message << "\n" << std::flush;
  }
}

}  // namespace blendmap::app
