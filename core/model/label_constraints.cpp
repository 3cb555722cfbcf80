#include "core/model/label_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/util/error.h"
#include "core/util/json.h"

namespace blendmap::core {

bool LabelConstraints::touches(int frame) const {
  for (const LabelConstraint& c : items)
    if (frame >= c.firstFrame && frame <= c.lastFrame) return true;
  return false;
}

void LabelConstraints::apply(int frame, const LabelSet& labels, float* unary) const {
  const int L = labels.size();
  const float inf = std::numeric_limits<float>::infinity();
  for (const LabelConstraint& c : items) {
    if (frame < c.firstFrame || frame > c.lastFrame) continue;
    for (int i : c.features) {
      float* u = unary + static_cast<size_t>(i) * L;
      for (int l = 0; l < L; ++l) {
        const bool ok =
            c.forced >= 0 ? l == c.forced : c.posesAllowed[labels.poseA(l)] && c.posesAllowed[labels.poseB(l)];
        if (!ok) u[l] = inf;
      }
      if (std::none_of(u, u + L, [](float x) { return std::isfinite(x); }))
        throw Error(source + ": " + c.description + " leaves marker " + featureNames[i] +
                    " no pose set at frame index " + std::to_string(frame) +
                    " together with the constraints before it; make them agree");
    }
  }
}

LabelConstraints parseLabelConstraints(const std::string& text, const std::string& source,
                                       const std::vector<std::string>& featureNames,
                                       const std::vector<int>& frameNumbers,
                                       const std::vector<std::string>& poseNames) {
  LabelConstraints out;
  out.source = source;
  out.featureNames = featureNames;
  const Json doc = Json::parse(text, source);
  const Json* list = doc.isObject() ? doc.find("constraints") : nullptr;
  if (!list || !list->isArray())
    throw Error(source + ": expected {\"constraints\": [ ... ]} (see core/model/label_constraints.h)");
  std::unordered_map<std::string, int> feature, pose;
  for (size_t i = 0; i < featureNames.size(); ++i) feature[featureNames[i]] = static_cast<int>(i);
  for (size_t p = 0; p < poseNames.size(); ++p) pose[poseNames[p]] = static_cast<int>(p);
  const LabelSet labels(static_cast<int>(poseNames.size()));
  int n = 0;
  for (const Json& e : list->asArray()) {
    ++n;
    const std::string at = source + ": constraint " + std::to_string(n);
    if (!e.isObject()) throw Error(at + " is not an object");
    for (const auto& [key, value] : e.asObject())
      if (key != "markers" && key != "frames" && key != "force" && key != "forbid" && key != "only")
        throw Error(at + ": unknown key '" + key + "' (use markers, frames, force, forbid or only)");
    LabelConstraint c;
    const Json* markers = e.find("markers");
    if (!markers || !markers->isArray() || markers->size() == 0)
      throw Error(at + ": needs \"markers\": a list of the run's marker names");
    for (const Json& m : markers->asArray()) {
      const std::string& name = m.asString("marker name");
      auto it = feature.find(name);
      if (it == feature.end())
        throw Error(at + ": marker '" + name +
                    "' is not a feature of this run (not in the take, unmapped or held out)");
      c.features.push_back(it->second);
    }
    c.firstFrame = 0;
    c.lastFrame = static_cast<int>(frameNumbers.size()) - 1;
    if (const Json* frames = e.find("frames")) {
      if (!frames->isArray() || frames->size() != 2)
        throw Error(at + ": \"frames\" must be [first, last] (take frame numbers, inclusive)");
      const int a = static_cast<int>(frames->asArray()[0].asNumber("first frame"));
      const int b = static_cast<int>(frames->asArray()[1].asNumber("last frame"));
      const auto lo = std::lower_bound(frameNumbers.begin(), frameNumbers.end(), a);
      const auto hi = std::upper_bound(frameNumbers.begin(), frameNumbers.end(), b);
      if (a > b || lo == frameNumbers.end() || hi == frameNumbers.begin() || lo >= hi)
        throw Error(at + ": frames [" + std::to_string(a) + ", " + std::to_string(b) + "] hold no frame of the take (" +
                    std::to_string(frameNumbers.front()) + " .. " + std::to_string(frameNumbers.back()) + ")");
      c.firstFrame = static_cast<int>(lo - frameNumbers.begin());
      c.lastFrame = static_cast<int>(hi - frameNumbers.begin()) - 1;
    }
    auto poseList = [&](const char* key) {
      std::vector<int> ps;
      for (const Json& p : e.find(key)->asArray(key)) {
        const std::string& name = p.asString("pose name");
        auto it = pose.find(name);
        if (it == pose.end()) throw Error(at + ": '" + name + "' is not a pose of the rig");
        ps.push_back(it->second);
      }
      return ps;
    };
    const int kinds = e.contains("force") + e.contains("forbid") + e.contains("only");
    if (kinds != 1) throw Error(at + ": give exactly one of \"force\", \"forbid\" or \"only\"");
    std::string what;
    if (e.contains("force")) {
      const std::vector<int> ps = poseList("force");
      if (ps.size() != 2 || ps[0] == ps[1]) throw Error(at + ": \"force\" takes two different poses (a pose set)");
      c.forced = labels.index(std::min(ps[0], ps[1]), std::max(ps[0], ps[1]));
      what = "forces {" + poseNames[ps[0]] + ", " + poseNames[ps[1]] + "}";
    } else if (e.contains("forbid")) {
      c.posesAllowed.assign(poseNames.size(), 1);
      for (int p : poseList("forbid")) c.posesAllowed[p] = 0;
      if (std::count(c.posesAllowed.begin(), c.posesAllowed.end(), 1) < 2)
        throw Error(at + ": forbids all but " +
                    std::to_string(std::count(c.posesAllowed.begin(), c.posesAllowed.end(), 1)) +
                    " poses; a pose set needs two");
      what = "forbids " + std::to_string(e.find("forbid")->size()) + " pose(s)";
    } else {
      c.posesAllowed.assign(poseNames.size(), 0);
      for (int p : poseList("only")) c.posesAllowed[p] = 1;
      if (std::count(c.posesAllowed.begin(), c.posesAllowed.end(), 1) < 2)
        throw Error(at + ": \"only\" needs at least two different poses (a pose set holds two)");
      what = "restricts to " + std::to_string(e.find("only")->size()) + " poses";
    }
    c.description = "constraint " + std::to_string(n) + " (" + std::to_string(c.features.size()) + " markers, frames " +
                    std::to_string(frameNumbers[c.firstFrame]) + "-" + std::to_string(frameNumbers[c.lastFrame]) +
                    ", " + what + ")";
    out.items.push_back(std::move(c));
  }
  return out;
}

}  // namespace blendmap::core
