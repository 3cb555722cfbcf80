#include "core/formats/livelink.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
// Seconds from "HH:MM:SS:FF.fff" at `rate` frames per second. Throws Error(`where`: ...) when malformed or when a
// field is out of range: hours 0-23, minutes and seconds 0-59, the frame field from 0 to below 1000 (a recording's
// frame within the second, with a sub-frame fraction). A 9999-hour timecode once overflowed the frame count.
double parseTimecode(const std::string& tc, double rate, const std::string& where) {
  long h, m, s;
  double frames;
  char c1, c2, c3;
  std::istringstream in(tc);
  if (!(in >> h >> c1 >> m >> c2 >> s >> c3 >> frames) || c1 != ':' || c2 != ':' || c3 != ':' ||
      (in >> std::ws, !in.eof()))
    throw Error(where + ": the timecode '" + tc + "' is not HH:MM:SS:FF.fff");
  auto outside = [&](const char* field, const std::string& value, const char* range) {
    return Error(where + ": the timecode '" + tc + "' has " + field + " " + value + ", outside " + range);
  };
  if (h < 0 || h > 23) throw outside("hour", std::to_string(h), "0..23");
  if (m < 0 || m > 59) throw outside("minute", std::to_string(m), "0..59");
  if (s < 0 || s > 59) throw outside("second", std::to_string(s), "0..59");
  if (!(frames >= 0.0 && frames < 1000.0)) {
    std::ostringstream v;
    v << frames;
    throw outside("frame", v.str(), "0..999");
  }
  return static_cast<double>(h) * 3600.0 + static_cast<double>(m) * 60.0 + static_cast<double>(s) + frames / rate;
}
}  // namespace

std::string arkitToRigName(const std::string& arkit) {
  if (arkit.empty()) return arkit;
  std::string n = arkit;
  n[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(n[0])));
  auto ends = [&](const std::string& suffix) {
    return n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends("Left")) return n.substr(0, n.size() - 4) + "_L";
  if (ends("Right")) return n.substr(0, n.size() - 5) + "_R";
  return n;
}

LiveLinkTake readLiveLinkCsv(const std::string& path, double fps, const ReadLimits& limits) {
  const std::string text = readTextFile(path, "Live Link Face CSV");
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ": the Live Link CSV is empty");
  auto header = splitFields(line);
  if (header.size() < 3 || header[0] != "Timecode")
    throw Error(path + ":1: not a Live Link Face CSV (the header should start with Timecode,BlendShapeCount,...)");
  LiveLinkTake take;
  take.source = path;
  std::vector<int> columns;
  for (size_t c = 1; c < header.size(); ++c) {
    if (header[c] == "BlendShapeCount") continue;
    take.channels.push_back(header[c]);
    columns.push_back(static_cast<int>(c));
  }
  // Timecode frames are counted at the recording's rate; Live Link Face records at 60 (or 30) fps.
  const double recordRate = fps > 0 ? fps : 60.0;
  std::vector<double> times;
  std::vector<Eigen::VectorXd> rows;
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line == "\r") continue;
    auto f = splitFields(line);
    const std::string where = path + ":" + std::to_string(lineNo);
    if (f.size() < header.size())
      throw Error(where + ": expected " + std::to_string(header.size()) + " fields, found " + std::to_string(f.size()) +
                  " (is the file truncated?)");
    const double t = parseTimecode(f[0], recordRate, where);
    Eigen::VectorXd v(columns.size());
    for (size_t k = 0; k < columns.size(); ++k)
      if (!parseDouble(f[columns[k]], v[static_cast<Eigen::Index>(k)]))
        throw Error(where + ": " + take.channels[k] + " = '" + f[columns[k]] + "' is not a number");
    if (!times.empty() && t <= times.back())
      throw Error(where + ": the timecode does not increase (" + f[0] + "); is the file sorted?");
    // The resampled grid spans the whole recording: a jump is checked where it is, before anything is allocated.
    if (!times.empty())
      checkFrameLimit(static_cast<int64_t>(std::floor((t - times.front()) * recordRate + 1e-6)) + 1, limits, where,
                      "the timecodes up to " + f[0]);
    times.push_back(t);
    rows.push_back(std::move(v));
  }
  if (rows.empty()) throw Error(path + ": the Live Link CSV has a header but no rows");
  take.fps = recordRate;
  const double dt = 1.0 / take.fps;
  const int n = static_cast<int>(std::floor((times.back() - times.front()) / dt + 1e-6)) + 1;
  checkMemoryLimit(static_cast<double>(n) * 8.0 * static_cast<double>(take.channels.size()), limits, path,
                   "the resampled curves (" + std::to_string(n) + " frames x " + std::to_string(take.channels.size()) +
                       " channels)");
  take.values.resize(n, static_cast<Eigen::Index>(take.channels.size()));
  size_t k = 0;
  int exact = 0;
  for (int f = 0; f < n; ++f) {
    const double t = times.front() + f * dt;
    while (k + 1 < times.size() && times[k + 1] <= t + 1e-9) ++k;
    if (k + 1 >= times.size()) {
      take.values.row(f) = rows.back().transpose();
    } else {
      const double a = std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
      take.values.row(f) = ((1.0 - a) * rows[k] + a * rows[k + 1]).transpose();
    }
    if (std::fabs(times[k] - t) < 0.25 * dt || (k + 1 < times.size() && std::fabs(times[k + 1] - t) < 0.25 * dt))
      ++exact;
  }
  take.droppedFrames = n - exact;
  return take;
}

CurveBinding bindLiveLink(const LiveLinkTake& take, const Rig& rig) {
  CurveBinding b;
  b.weights.setZero(take.values.rows(), rig.numPoses());
  std::vector<bool> driven(rig.numPoses(), false);
  for (size_t c = 0; c < take.channels.size(); ++c) {
    const std::string name = arkitToRigName(take.channels[c]);
    std::string lowerFirst = take.channels[c];
    if (!lowerFirst.empty()) lowerFirst[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(lowerFirst[0])));
    std::vector<int> poses;
    int p = rig.poseIndex(name);
    // ICT-FaceKit keeps jawLeft/mouthRight as whole names; try those before the _L/_R rule's siblings.
    if (p < 0) p = rig.poseIndex(lowerFirst);
    if (p >= 0) {
      poses.push_back(p);
    } else {
      int l = rig.poseIndex(name + "_L"), r = rig.poseIndex(name + "_R");
      if (l >= 0) poses.push_back(l);
      if (r >= 0) poses.push_back(r);
    }
    if (poses.empty()) {
      b.unmatched.push_back(take.channels[c]);
      continue;
    }
    for (int q : poses) {
      b.weights.col(q) = take.values.col(static_cast<Eigen::Index>(c)).cwiseMax(0.0).cwiseMin(1.0);
      driven[q] = true;
    }
  }
  for (int p = 0; p < rig.numPoses(); ++p)
    if (!driven[p]) b.undriven.push_back(rig.poseNames[p]);
  return b;
}

}  // namespace blendmap::core
