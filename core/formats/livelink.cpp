#include "core/formats/livelink.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
// Seconds from "HH:MM:SS:FF.fff" at `rate` frames per second; false if malformed.
bool parseTimecode(const std::string& tc, double rate, double& seconds) {
  int h, m, s;
  double frames;
  char c1, c2, c3;
  std::istringstream in(tc);
  if (!(in >> h >> c1 >> m >> c2 >> s >> c3 >> frames) || c1 != ':' || c2 != ':' || c3 != ':') return false;
  seconds = h * 3600.0 + m * 60.0 + s + frames / rate;
  return true;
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

LiveLinkTake readLiveLinkCsv(const std::string& path, double fps) {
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
    double t;
    if (!parseTimecode(f[0], recordRate, t))
      throw Error(where + ": the timecode '" + f[0] + "' is not HH:MM:SS:FF.fff");
    Eigen::VectorXd v(columns.size());
    for (size_t k = 0; k < columns.size(); ++k)
      if (!parseDouble(f[columns[k]], v[static_cast<Eigen::Index>(k)]))
        throw Error(where + ": " + take.channels[k] + " = '" + f[columns[k]] + "' is not a number");
    if (!times.empty() && t <= times.back())
      throw Error(where + ": the timecode does not increase (" + f[0] + "); is the file sorted?");
    times.push_back(t);
    rows.push_back(std::move(v));
  }
  if (rows.empty()) throw Error(path + ": the Live Link CSV has a header but no rows");
  take.fps = recordRate;
  const double dt = 1.0 / take.fps;
  const int n = static_cast<int>(std::floor((times.back() - times.front()) / dt + 1e-6)) + 1;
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
