#include "core/formats/take_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "core/formats/take_formats.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string_view> splitLines(const std::string& text) {
  std::vector<std::string_view> lines;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    pos = end + 1;
  }
  return lines;
}

bool blank(std::string_view s) {
  return s.find_first_not_of(" \t") == std::string_view::npos;
}

void checkFps(double fps, const std::string& source) {
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 100000.0)
    throw Error(source + ": the frame rate " + std::to_string(fps) + " is not usable; give a positive --fps");
}
}  // namespace

Take readTakeCsv(const std::string& path, const TakeLoadOptions& options) {
  const std::string text = readTextFile(path, "take");
  const auto lines = splitLines(text);
  Take take;
  take.source = path;
  take.fps = options.fps;
  size_t li = 0;
  // Optional leading comments; "# fps: 60" sets the frame rate.
  for (; li < lines.size() && (blank(lines[li]) || lines[li][0] == '#'); ++li) {
    std::string c = toLower(std::string(lines[li]));
    size_t k = c.find("fps");
    if (k != std::string::npos) {
      std::string rest = c.substr(k + 3);
      rest.erase(0, rest.find_first_not_of(" :=\t"));
      double v;
      if (parseDouble(rest, v)) take.fps = v;
    }
  }
  checkFps(take.fps, path);
  if (li >= lines.size()) throw Error(path + ": the take is empty (expected a header frame,marker,x,y,z)");
  auto header = splitFields(lines[li]);
  int col[5] = {-1, -1, -1, -1, -1};
  const char* names[5] = {"frame", "marker", "x", "y", "z"};
  for (size_t c = 0; c < header.size(); ++c)
    for (int k = 0; k < 5; ++k)
      if (toLower(header[c]) == names[k]) col[k] = static_cast<int>(c);
  for (int k = 0; k < 5; ++k)
    if (col[k] < 0)
      throw Error(path + ":" + std::to_string(li + 1) + ": the header has no '" + names[k] +
                  "' column; a take CSV starts with frame,marker,x,y,z");
  const size_t needed = static_cast<size_t>(*std::max_element(col, col + 5)) + 1;

  struct Sample {
    long frame;
    int marker;
    double x, y, z;
    size_t line;  ///< 1-based, for errors found after parsing
  };
  std::vector<Sample> samples;
  std::unordered_map<std::string, int> markerIndex;
  for (size_t l = li + 1; l < lines.size(); ++l) {
    if (blank(lines[l]) || lines[l][0] == '#') continue;
    const std::string where = path + ":" + std::to_string(l + 1);
    auto f = splitFields(lines[l]);
    if (f.size() < needed)
      throw Error(where + ": expected " + std::to_string(needed) + " fields, found " + std::to_string(f.size()) +
                  " (is the file truncated?)");
    long frame;
    if (!parseInt(f[col[0]], frame) || frame < 0 || frame > std::numeric_limits<int>::max())
      throw Error(where + ": the frame '" + f[col[0]] + "' is not an integer from 0 to " +
                  std::to_string(std::numeric_limits<int>::max()));
    const std::string& name = f[col[1]];
    if (name.empty()) throw Error(where + ": the marker name is empty");
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      const std::string& s = f[col[2 + k]];
      if (!parseDouble(s, xyz[k])) {
        std::string low = toLower(s);
        if (low.find("nan") != std::string::npos || low.find("inf") != std::string::npos || s.empty())
          throw Error(where + ": marker '" + name + "' has a missing or non-finite coordinate ('" + s +
                      "'); to mark an occluded sample, leave its row out");
        throw Error(where + ": marker '" + name + "': '" + s + "' is not a number");
      }
      if (!coordinateInRange(xyz[k])) throw Error(where + ": marker '" + name + "': " + coordinateRangeMessage(xyz[k]));
    }
    auto it = markerIndex.find(name);
    int m;
    if (it == markerIndex.end()) {
      m = static_cast<int>(take.markerNames.size());
      markerIndex.emplace(name, m);
      take.markerNames.push_back(name);
    } else {
      m = it->second;
    }
    samples.push_back({frame, m, xyz[0], xyz[1], xyz[2], l + 1});
  }
  if (samples.empty()) throw Error(path + ": the take has a header but no samples");
  long first = samples[0].frame, last = samples[0].frame;
  for (const auto& s : samples) first = std::min(first, s.frame), last = std::max(last, s.frame);
  const int64_t span = static_cast<int64_t>(last) - first + 1;
  checkFrameLimit(span, options.limits, path,
                  "the frame numbers " + std::to_string(first) + " .. " + std::to_string(last));
  const int nf = static_cast<int>(span);
  const int nm = take.numMarkers();
  checkMemoryLimit(takeBytes(nf, nm), options.limits, path,
                   "the take (" + std::to_string(nf) + " frames x " + std::to_string(nm) + " markers)");
  take.positions.assign(nf, Eigen::MatrixXd::Constant(nm, 3, kNaN));
  for (int f = 0; f < nf; ++f) take.frameNumbers.push_back(static_cast<int>(first + f));
  for (const auto& s : samples) {
    auto& P = take.positions[s.frame - first];
    if (!std::isnan(P(s.marker, 0)))
      throw Error(path + ":" + std::to_string(s.line) + ": marker '" + take.markerNames[s.marker] +
                  "' appears twice in frame " + std::to_string(s.frame));
    P.row(s.marker) << s.x, s.y, s.z;
  }
  take.validate();
  return take;
}

Take readTakeTrc(const std::string& path, const TakeLoadOptions& options) {
  const std::string text = readTextFile(path, "take");
  const auto lines = splitLines(text);
  if (lines.size() < 5 || lines[0].rfind("PathFileType", 0) != 0)
    throw Error(path + ": not a TRC file (the first line should start with PathFileType)");
  auto keys = splitFields(lines[1], '\t');
  auto values = splitFields(lines[2], '\t');
  Take take;
  take.source = path;
  take.fps = options.fps;
  for (size_t k = 0; k < keys.size() && k < values.size(); ++k) {
    double v;
    if (keys[k] == "DataRate" && parseDouble(values[k], v)) take.fps = v;
  }
  checkFps(take.fps, path);
  auto nameFields = splitFields(lines[3], '\t');
  if (nameFields.size() < 3 || toLower(nameFields[0]) != "frame#")
    throw Error(path + ":4: expected 'Frame#<tab>Time<tab>marker names'");
  for (size_t k = 2; k < nameFields.size(); ++k)
    if (!nameFields[k].empty()) take.markerNames.push_back(nameFields[k]);
  const int nm = take.numMarkers();
  if (nm == 0) throw Error(path + ":4: the TRC names no markers");
  // One line per frame: the line count bounds the frames before any is allocated.
  checkFrameLimit(static_cast<int64_t>(lines.size()) - 5, options.limits, path, "the TRC's lines");
  checkMemoryLimit(takeBytes(static_cast<double>(lines.size()) - 5, nm), options.limits, path,
                   "the take (" + std::to_string(lines.size() - 5) + " lines x " + std::to_string(nm) + " markers)");
  for (size_t l = 5; l < lines.size(); ++l) {
    if (blank(lines[l])) continue;
    const std::string where = path + ":" + std::to_string(l + 1);
    auto f = splitFields(lines[l], '\t');
    long frame;
    if (!parseInt(f[0], frame) || frame < std::numeric_limits<int>::min() || frame > std::numeric_limits<int>::max())
      throw Error(where + ": the frame number '" + f[0] + "' is not an integer that fits 32 bits");
    Eigen::MatrixXd P = Eigen::MatrixXd::Constant(nm, 3, kNaN);
    for (int m = 0; m < nm; ++m) {
      double xyz[3];
      int got = 0;
      bool empty = true;
      for (int k = 0; k < 3; ++k) {
        size_t c = 2 + 3 * static_cast<size_t>(m) + static_cast<size_t>(k);
        if (c >= f.size() || f[c].empty()) continue;
        empty = false;
        if (!parseDouble(f[c], xyz[k]))
          throw Error(where + ": marker '" + take.markerNames[m] + "': '" + f[c] + "' is not a number");
        if (!coordinateInRange(xyz[k]))
          throw Error(where + ": marker '" + take.markerNames[m] + "': " + coordinateRangeMessage(xyz[k]));
        ++got;
      }
      if (got == 3) {
        P.row(m) << xyz[0], xyz[1], xyz[2];
      } else if (!empty) {
        throw Error(where + ": marker '" + take.markerNames[m] + "' has only " + std::to_string(got) +
                    " of 3 coordinates (is the file truncated?)");
      }
    }
    take.frameNumbers.push_back(static_cast<int>(frame));
    take.positions.push_back(std::move(P));
  }
  if (take.positions.empty()) throw Error(path + ": the TRC has no frames");
  take.validate();
  return take;
}

Take loadTake(const std::string& path, const TakeLoadOptions& options) {
  const TakeReader* reader = findTakeReader(path);
  if (!reader) throw Error(path + ": unknown take format; use a long CSV (frame,marker,x,y,z), TRC" + takeFormatList());
  return reader->read(path, options);
}

std::string takeCsvText(const Take& take) {
  std::string out = "frame,marker,x,y,z\n";
  out.reserve(static_cast<size_t>(take.numFrames()) * take.numMarkers() * 40);
  char buf[160];
  for (int f = 0; f < take.numFrames(); ++f)
    for (int m = 0; m < take.numMarkers(); ++m) {
      if (!take.present(f, m)) continue;
      const auto& P = take.positions[f];
      std::snprintf(buf, sizeof buf, "%d,%s,%.6f,%.6f,%.6f\n", take.frameNumbers[f], take.markerNames[m].c_str(),
                    P(m, 0), P(m, 1), P(m, 2));
      out += buf;
    }
  return out;
}

void writeTakeCsv(const Take& take, const std::string& path) {
  writeFileAtomic(path, takeCsvText(take));
}

void writeTakeTrc(const Take& take, const std::string& path, const std::string& units) {
  writeFileAtomic(path, [&](std::ostream& o) {
    o << "PathFileType\t4\t(X/Y/Z)\t" << path << "\n";
    o << "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
    o << take.fps << '\t' << take.fps << '\t' << take.numFrames() << '\t' << take.numMarkers() << '\t' << units << '\t'
      << take.fps << '\t' << (take.frameNumbers.empty() ? 1 : take.frameNumbers[0]) << '\t' << take.numFrames() << "\n";
    o << "Frame#\tTime";
    for (const auto& n : take.markerNames) o << '\t' << n << "\t\t";
    o << "\n\t";
    for (int m = 0; m < take.numMarkers(); ++m) o << "\tX" << m + 1 << "\tY" << m + 1 << "\tZ" << m + 1;
    o << "\n\n";
    char buf[64];
    for (int f = 0; f < take.numFrames(); ++f) {
      o << take.frameNumbers[f];
      std::snprintf(buf, sizeof buf, "\t%.6f", f / take.fps);
      o << buf;
      for (int m = 0; m < take.numMarkers(); ++m) {
        if (!take.present(f, m)) {
          o << "\t\t\t";
          continue;
        }
        const auto& P = take.positions[f];
        std::snprintf(buf, sizeof buf, "\t%.6f\t%.6f\t%.6f", P(m, 0), P(m, 1), P(m, 2));
        o << buf;
      }
      o << "\n";
    }
  });
}

}  // namespace blendmap::core
