#include "core/formats/take_maya.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "core/formats/maya_ascii.h"
#include "core/util/error.h"
#include "core/util/limits.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// "ForeHead_M_translateX" -> ("ForeHead_M", 0); a numeric suffix is allowed ("..._translateY1").
bool curveNameAxis(const std::string& name, std::string& base, int& axis) {
  size_t end = name.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(name[end - 1]))) --end;
  static const std::string kSuffix = "_translate";
  if (end < kSuffix.size() + 2) return false;
  const char a = name[end - 1];
  if (a != 'X' && a != 'Y' && a != 'Z') return false;
  if (name.compare(end - 1 - kSuffix.size(), kSuffix.size(), kSuffix) != 0) return false;
  base = name.substr(0, end - 1 - kSuffix.size());
  axis = a - 'X';
  return true;
}

double snapRate(double fps) {
  const double r = std::round(fps);
  if (std::abs(fps - r) <= 1e-6 * fps) return r;
  const double ntsc = std::round(fps * 1.001);
  if (std::abs(fps - ntsc / 1.001) <= 1e-6 * fps) return ntsc * 1000.0 / 1001.0;
  return fps;
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

Take readTakeMaya(const std::string& path, const TakeLoadOptions& options) {
  MayaTakeInfo info;
  return readTakeMaya(path, options, info);
}

Take readTakeMaya(const std::string& path, const TakeLoadOptions& options, MayaTakeInfo& info) {
  info = MayaTakeInfo{};
  MayaScene scene = parseMayaAscii(readTextFile(path, "take"), path);
  info.linearUnit = scene.units.linearUnit;
  info.metresPerUnit = scene.units.metresPerUnit;
  info.timeUnit = scene.units.timeUnit;
  info.timeUnitFps = scene.units.timeUnitFps;

  // Keys: complete, as many as declared, increasing in time.
  for (MayaCurve& c : scene.curves) {
    const long n = static_cast<long>(c.t.size());
    if (c.declared >= 0 && n != c.declared)
      throw Error(path + ":" + std::to_string(c.declaredLine) + ": curve '" + c.name + "' declares " +
                  std::to_string(c.declared) + " keys but " + std::to_string(n) + " were given" +
                  (n < c.declared ? " (is the file truncated?)" : ""));
    for (long k = 0; k < n; ++k) {
      if (k > 0 && !(c.t[k] > c.t[k - 1]))
        throw Error(path + ":" + std::to_string(c.line) + ": curve '" + c.name +
                    "': key times must increase, but key " + std::to_string(k) + " at " + fmt(c.t[k]) + " follows " +
                    fmt(c.t[k - 1]));
    }
  }

  // Which curve drives which axis: connections first, then the <transform>_translateX naming convention.
  auto& xf = scene.transforms;
  for (const MayaConnection& con : scene.connections) {
    const int c = scene.findCurve(con.src);
    if (c < 0 || scene.curves[c].t.empty() || (con.srcAttr != "o" && con.srcAttr != "output")) continue;
    const int axis = mayaTranslateAxis(con.dstAttr);
    const int t = axis < 0 ? -1 : scene.findTransform(con.dst);
    if (t < 0) continue;
    int& slot = xf[t].curve[axis];
    if (slot >= 0 && slot != c)
      throw Error(path + ":" + std::to_string(con.line) + ": two curves drive '" + con.dst + "." + con.dstAttr +
                  "' ('" + scene.curves[slot].name + "' and '" + scene.curves[c].name + "')");
    slot = c;
    scene.curves[c].used = true;
  }
  for (size_t c = 0; c < scene.curves.size(); ++c) {
    MayaCurve& curve = scene.curves[c];
    if (curve.used || curve.t.empty()) continue;
    std::string base;
    int axis;
    if (!curveNameAxis(curve.name, base, axis)) continue;
    const int t = scene.findTransform(base);
    if (t < 0 || xf[t].curve[axis] >= 0) continue;
    xf[t].curve[axis] = static_cast<int>(c);
    curve.used = true;
  }

  std::vector<int> markers;
  for (size_t t = 0; t < xf.size(); ++t)
    if (!xf[t].excluded && (xf[t].curve[0] >= 0 || xf[t].curve[1] >= 0 || xf[t].curve[2] >= 0))
      markers.push_back(static_cast<int>(t));
  if (markers.empty())
    throw Error(path + ": no animated marker found: expected transforms animated by animCurveTL nodes " +
                "(<Marker>_translateX/Y/Z with setAttr \".ktv[...]\" keys)");

  // The key grid: the most common spacing between consecutive keys.
  std::vector<double> diffs;
  double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
  for (int t : markers)
    for (int c : xf[t].curve) {
      if (c < 0) continue;
      const auto& times = scene.curves[c].t;
      tmin = std::min(tmin, times.front());
      tmax = std::max(tmax, times.back());
      for (size_t k = 1; k < times.size(); ++k) diffs.push_back(times[k] - times[k - 1]);
    }
  double step = 1.0;
  if (!diffs.empty()) {
    std::sort(diffs.begin(), diffs.end());
    size_t bestStart = 0, bestCount = 0;
    for (size_t s = 0; s < diffs.size();) {
      size_t e = s;
      while (e < diffs.size() && diffs[e] - diffs[s] <= 1e-6 * diffs[s]) ++e;
      if (e - s > bestCount) bestStart = s, bestCount = e - s;
      s = e;
    }
    double sum = 0.0;
    for (size_t k = bestStart; k < bestStart + bestCount; ++k) sum += diffs[k];
    step = sum / static_cast<double>(bestCount);
  }
  const double spanSteps = (tmax - tmin) / step;
  const std::string span =
      "the keys (" + fmt(tmax - tmin) + " " + info.timeUnit + " at a spacing of " + fmt(step) + ")";
  if (!(spanSteps + 1.0 <= static_cast<double>(options.limits.maxFrames)))  // also refuses NaN and infinity
    checkFrameLimit(std::isfinite(spanSteps) && spanSteps < 9e18 ? static_cast<int64_t>(spanSteps) + 1 : INT64_MAX,
                    options.limits, path, span);
  const long lastIndex = std::lround(spanSteps);
  if (lastIndex > 0 && std::abs(spanSteps - static_cast<double>(lastIndex)) < 1e-3)
    step = (tmax - tmin) / static_cast<double>(lastIndex);
  const int numFrames = static_cast<int>(lastIndex) + 1;
  const double firstFrame = std::round(tmin / step);
  if (std::abs(firstFrame) + numFrames > 2e9) throw Error(path + ": the key times are out of range");
  info.keyStep = step;
  info.firstKeyTime = tmin;

  Take take;
  take.source = path;
  take.fps = snapRate(info.timeUnitFps / step);
  take.frameNumbers.resize(numFrames);
  for (int k = 0; k < numFrames; ++k) take.frameNumbers[k] = static_cast<int>(firstFrame) + k;

  // Marker names: short names, DAG paths where two markers share one.
  std::unordered_map<std::string, int> nameCount;
  for (int t : markers) ++nameCount[xf[t].name];
  for (int t : markers) take.markerNames.push_back(nameCount[xf[t].name] > 1 ? xf[t].path.substr(1) : xf[t].name);

  const int nm = static_cast<int>(markers.size());
  checkMemoryLimit(takeBytes(numFrames, nm), options.limits, path,
                   "the take (" + std::to_string(numFrames) + " frames x " + std::to_string(nm) + " markers)");
  take.positions.assign(numFrames, Eigen::MatrixXd::Constant(nm, 3, kNaN));
  const double eps = 1e-6 * step;
  std::vector<char> has(numFrames);
  for (int m = 0; m < nm; ++m) {
    const MayaTransform& tr = xf[markers[m]];
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    std::fill(has.begin(), has.end(), 0);
    bool resampled = false;
    const std::vector<double>* firstTimes = nullptr;
    for (int c : tr.curve) {
      if (c < 0) continue;
      const auto& times = scene.curves[c].t;
      lo = std::max(lo, times.front());
      hi = std::min(hi, times.back());
      for (double t : times) {
        const double g = (t - tmin) / step;
        const long k = std::lround(g);
        has[std::clamp<long>(k, 0, numFrames - 1)] = 1;
        if (std::abs(g - static_cast<double>(k)) > 1e-4) resampled = true;
      }
      if (!firstTimes) {
        firstTimes = &times;
      } else if (times.size() != firstTimes->size()) {
        resampled = true;
      } else {
        for (size_t k = 0; k < times.size() && !resampled; ++k)
          if (std::abs(times[k] - (*firstTimes)[k]) > eps) resampled = true;
      }
    }
    const long kLo = std::max<long>(0, static_cast<long>(std::ceil((lo - tmin) / step - 1e-6)));
    const long kHi = std::min<long>(numFrames - 1, static_cast<long>(std::floor((hi - tmin) / step + 1e-6)));
    bool any = false;
    for (long k = kLo; k <= kHi; ++k) any = any || has[k];
    if (!any)
      throw Error(path + ":" + std::to_string(tr.line) + ": marker '" + take.markerNames[m] +
                  "': its translate curves do not overlap in time, so it has no sample");
    if (resampled) info.resampledMarkers.push_back(take.markerNames[m]);
    for (int axis = 0; axis < 3; ++axis) {
      const int c = tr.curve[axis];
      if (c < 0) {
        for (long k = kLo; k <= kHi; ++k)
          if (has[k]) take.positions[k](m, axis) = tr.translate[axis];
        continue;
      }
      const auto& times = scene.curves[c].t;
      const auto& values = scene.curves[c].v;
      const size_t n = times.size();
      size_t j = 0;
      for (long k = kLo; k <= kHi; ++k) {
        if (!has[k]) continue;
        const double tk = tmin + static_cast<double>(k) * step;
        while (j + 1 < n && times[j + 1] <= tk + eps) ++j;
        double v;
        if (std::abs(times[j] - tk) <= eps || j + 1 >= n || tk < times[j]) {
          v = values[j];
        } else {
          const double a = (tk - times[j]) / (times[j + 1] - times[j]);
          v = values[j] + a * (values[j + 1] - values[j]);
        }
        take.positions[k](m, axis) = v;
      }
    }
  }
  take.validate();
  return take;
}

}  // namespace blendmap::core
