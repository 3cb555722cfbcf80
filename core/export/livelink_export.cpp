#include "core/export/livelink_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/formats/livelink.h"
#include "core/util/error.h"
#include "core/util/json.h"

namespace blendmap::core {

const std::vector<std::string>& liveLinkBlendShapeNames() {
  static const std::vector<std::string> names = {"EyeBlinkLeft",
                                                 "EyeLookDownLeft",
                                                 "EyeLookInLeft",
                                                 "EyeLookOutLeft",
                                                 "EyeLookUpLeft",
                                                 "EyeSquintLeft",
                                                 "EyeWideLeft",
                                                 "EyeBlinkRight",
                                                 "EyeLookDownRight",
                                                 "EyeLookInRight",
                                                 "EyeLookOutRight",
                                                 "EyeLookUpRight",
                                                 "EyeSquintRight",
                                                 "EyeWideRight",
                                                 "JawForward",
                                                 "JawRight",
                                                 "JawLeft",
                                                 "JawOpen",
                                                 "MouthClose",
                                                 "MouthFunnel",
                                                 "MouthPucker",
                                                 "MouthRight",
                                                 "MouthLeft",
                                                 "MouthSmileLeft",
                                                 "MouthSmileRight",
                                                 "MouthFrownLeft",
                                                 "MouthFrownRight",
                                                 "MouthDimpleLeft",
                                                 "MouthDimpleRight",
                                                 "MouthStretchLeft",
                                                 "MouthStretchRight",
                                                 "MouthRollLower",
                                                 "MouthRollUpper",
                                                 "MouthShrugLower",
                                                 "MouthShrugUpper",
                                                 "MouthPressLeft",
                                                 "MouthPressRight",
                                                 "MouthLowerDownLeft",
                                                 "MouthLowerDownRight",
                                                 "MouthUpperUpLeft",
                                                 "MouthUpperUpRight",
                                                 "BrowDownLeft",
                                                 "BrowDownRight",
                                                 "BrowInnerUp",
                                                 "BrowOuterUpLeft",
                                                 "BrowOuterUpRight",
                                                 "CheekPuff",
                                                 "CheekSquintLeft",
                                                 "CheekSquintRight",
                                                 "NoseSneerLeft",
                                                 "NoseSneerRight",
                                                 "TongueOut"};
  return names;
}

const std::vector<std::string>& liveLinkRotationNames() {
  static const std::vector<std::string> names = {"HeadYaw",     "HeadPitch",     "HeadRoll",
                                                 "LeftEyeYaw",  "LeftEyePitch",  "LeftEyeRoll",
                                                 "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
  return names;
}

std::vector<std::string> ChannelMap::unmapped() const {
  std::vector<std::string> out;
  const auto& names = liveLinkBlendShapeNames();
  for (size_t c = 0; c < channels.size() && c < names.size(); ++c)
    if (channels[c].sources.empty()) out.push_back(names[c]);
  return out;
}

namespace {

int indexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace

ChannelMap defaultChannelMap(const std::vector<std::string>& poseNames) {
  ChannelMap map;
  for (const std::string& arkit : liveLinkBlendShapeNames()) {
    ChannelMapping m;
    std::string lowered = arkit;
    lowered[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(lowered[0])));
    // The same order of names as bindLiveLink tries (formats/livelink.cpp), so export inverts import.
    if (const int p = indexOf(poseNames, arkitToRigName(arkit)); p >= 0) {
      m.sources.push_back({p, 1.0});
    } else if (const int q = indexOf(poseNames, lowered); q >= 0) {
      m.sources.push_back({q, 1.0});
    } else {
      const int l = indexOf(poseNames, lowered + "_L"), r = indexOf(poseNames, lowered + "_R");
      if (l >= 0 && r >= 0) m.sources = {{l, 0.5}, {r, 0.5}};
    }
    map.channels.push_back(m);
  }
  return map;
}

ChannelMap readChannelMap(const std::string& path, const std::vector<std::string>& poseNames) {
  const Json j = Json::parseFile(path);
  if (!j.isObject()) throw Error(path + ": a channel map is a JSON object {\"channels\": {...}}");
  const Json* defaults = j.find("defaults");
  if (defaults && !defaults->isBool()) throw Error(path + ": \"defaults\" must be true or false");
  ChannelMap map = defaultChannelMap(poseNames);
  if (defaults && !defaults->asBool())
    for (ChannelMapping& m : map.channels) m = ChannelMapping{};
  const Json* channels = j.find("channels");
  if (!channels) return map;
  if (!channels->isObject()) throw Error(path + ": \"channels\" must be an object of ARKit names");
  const auto& names = liveLinkBlendShapeNames();
  for (const auto& [arkit, spec] : channels->asObject()) {
    const std::string where = path + ": channels." + arkit;
    const int c = indexOf(names, arkit);
    if (c < 0)
      throw Error(where + ": not an ARKit blend shape of Live Link Face (e.g. JawOpen, EyeBlinkLeft, BrowInnerUp)");
    if (!spec.isObject()) throw Error(where + " must be an object ({} for none)");
    ChannelMapping m;
    auto number = [&](const Json& v, const std::string& key) {
      if (!v.isNumber() || !std::isfinite(v.asNumber())) throw Error(where + "." + key + " must be a finite number");
      return v.asNumber();
    };
    for (const auto& [key, value] : spec.asObject()) {
      if (key == "poses") {
        if (!value.isObject()) throw Error(where + ".poses must be an object {\"<rig pose>\": weight}");
        for (const auto& [pose, weight] : value.asObject()) {
          const int p = indexOf(poseNames, pose);
          if (p < 0) throw Error(where + ".poses: the rig has no pose '" + pose + "'");
          m.sources.push_back({p, number(weight, "poses." + pose)});
        }
      } else if (key == "gain") {
        m.gain = number(value, key);
      } else if (key == "offset") {
        m.offset = number(value, key);
      } else if (key == "clamp") {
        if (!value.isArray() || value.size() != 2) throw Error(where + ".clamp must be [low, high]");
        m.lo = number(value.asArray()[0], "clamp[0]");
        m.hi = number(value.asArray()[1], "clamp[1]");
        if (m.lo > m.hi) throw Error(where + ".clamp: the low end exceeds the high end");
      } else {
        throw Error(where + ": unknown key '" + key + "' (use poses, gain, offset, clamp)");
      }
    }
    map.channels[c] = m;
  }
  return map;
}

std::string liveLinkTimecode(long frame, double fps) {
  const double t = static_cast<double>(frame) / fps;
  long seconds = static_cast<long>(std::floor(t + 1e-9));
  double within = (static_cast<double>(frame) - static_cast<double>(seconds) * fps);
  if (within < 0) within = 0;
  const long h = (seconds / 3600) % 24, m = (seconds / 60) % 60, s = seconds % 60;
  const long ff = static_cast<long>(std::floor(within + 1e-9));
  const long milli = std::lround((within - static_cast<double>(ff)) * 1000.0);
  char buf[96];  // room for any long, so the compiler can see nothing is cut
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld:%02ld.%03ld", h, m, s, ff, std::min(milli, 999L));
  return buf;
}

std::string liveLinkCsv(const Eigen::MatrixXd& curves, double fps, const ChannelMap& map) {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw Error("Live Link CSV: the frame rate must be positive");
  const auto& names = liveLinkBlendShapeNames();
  const auto& rotations = liveLinkRotationNames();
  if (map.channels.size() != names.size())
    throw Error("Live Link CSV: the channel map has " + std::to_string(map.channels.size()) + " channels, not " +
                std::to_string(names.size()));
  for (const ChannelMapping& m : map.channels)
    for (const auto& s : m.sources)
      if (s.pose < 0 || s.pose >= curves.cols())
        throw Error("Live Link CSV: a channel reads pose " + std::to_string(s.pose) + " of " +
                    std::to_string(curves.cols()));
  std::string out = "Timecode,BlendShapeCount";
  for (const auto& n : names) out += "," + n;
  for (const auto& n : rotations) out += "," + n;
  out += "\n";
  const std::string count = std::to_string(names.size() + rotations.size());
  char buf[32];
  for (Eigen::Index f = 0; f < curves.rows(); ++f) {
    out += liveLinkTimecode(static_cast<long>(f), fps) + "," + count;
    for (const ChannelMapping& m : map.channels) {
      double v = 0.0;
      if (!m.sources.empty()) {
        double sum = 0.0;
        for (const auto& s : m.sources) sum += s.weight * curves(f, s.pose);
        v = std::clamp(m.gain * sum + m.offset, m.lo, m.hi);
      }
      std::snprintf(buf, sizeof buf, ",%.10f", v);
      out += buf;
    }
    for (size_t r = 0; r < rotations.size(); ++r) out += ",0.0000000000";
    out += "\n";
  }
  return out;
}

}  // namespace blendmap::core
