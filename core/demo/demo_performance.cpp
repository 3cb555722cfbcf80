#include "core/demo/demo_performance.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/demo/falloff.h"

namespace blendmap::core {

namespace {

using demo::clamp01;
using demo::smoothstep;

/// One expression event of the script: attack from `start`, hold, release, all in seconds; `peak` in [0, 1].
struct Event {
  const char* pose;
  double start, attack, hold, release, peak;
};

double envelope(const Event& e, double t) {
  const double a = e.start, b = a + e.attack, c = b + e.hold, d = c + e.release;
  if (t <= a || t >= d) return 0.0;
  if (t < b) return e.peak * smoothstep(a, b, t);
  if (t <= c) return e.peak;
  return e.peak * (1.0 - smoothstep(c, d, t));
}

constexpr double kScriptSeconds = 10.5;

/// The script. Talking is a train of overlapping syllables (jaw plus a mouth shape); moods and gestures ride on top.
std::vector<Event> performanceScript() {
  std::vector<Event> ev;
  // Syllables: time, jaw opening and the mouth shape that goes with it ("" for a plain open vowel).
  struct Syllable {
    double t, jaw;
    const char* shapeA;
    const char* shapeB;
    double shapeWeight;
  };
  const Syllable talk[] = {
      {0.30, 0.35, "mouthLowerDown_L", "mouthLowerDown_R", 0.4},
      {0.52, 0.15, "mouthClose", "mouthPress_L", 0.15},
      {0.74, 0.45, "mouthUpperUp_L", "mouthUpperUp_R", 0.35},
      {0.98, 0.25, "mouthFunnel", "", 0.6},
      {1.22, 0.20, "mouthRollLower", "", 0.6},
      {1.44, 0.30, "mouthPucker", "", 0.7},
      {1.70, 0.40, "mouthStretch_L", "mouthStretch_R", 0.45},
      {1.92, 0.20, "mouthShrugUpper", "", 0.5},
      {2.16, 0.50, "mouthUpperUp_R", "mouthLowerDown_L", 0.4},
      {2.40, 0.30, "mouthLowerDown_R", "", 0.5},
      {2.62, 0.12, "mouthPress_L", "mouthPress_R", 0.6},
      {2.88, 0.35, "mouthRollUpper", "", 0.5},
      {3.10, 0.20, "mouthShrugLower", "", 0.5},
      // second talking passage, worried
      {6.10, 0.30, "mouthStretch_L", "mouthStretch_R", 0.3},
      {6.33, 0.45, "mouthLowerDown_L", "", 0.35},
      {6.56, 0.2, "mouthClose", "", 0.2},
      {6.79, 0.40, "mouthFunnel", "", 0.4},
      {7.02, 0.25, "mouthPucker", "", 0.5},
      {7.25, 0.50, "mouthUpperUp_L", "mouthUpperUp_R", 0.3},
      {7.48, 0.20, "mouthRollLower", "", 0.4},
      {7.71, 0.35, "mouthStretch_R", "", 0.4},
      {7.94, 0.15, "mouthPress_R", "mouthPress_L", 0.5},
      {8.17, 0.40, "mouthLowerDown_R", "", 0.4},
      {8.40, 0.20, "mouthShrugLower", "", 0.4},
  };
  for (const auto& s : talk) {
    ev.push_back({"jawOpen", s.t - 0.06, 0.09, 0.04, 0.12, s.jaw});
    if (std::string(s.shapeA) == "mouthClose")  // lips sealed: exactly as much as the jaw opens, same timing
      ev.push_back({s.shapeA, s.t - 0.06, 0.09, 0.04, 0.12, s.jaw});
    else if (*s.shapeA)
      ev.push_back({s.shapeA, s.t - 0.08, 0.1, 0.05, 0.12, s.shapeWeight});
    if (*s.shapeB) ev.push_back({s.shapeB, s.t - 0.08, 0.1, 0.05, 0.12, 0.8 * s.shapeWeight});
  }
  const Event gestures[] = {
      // Talking 1: emphasis with the brows, a sideways jaw, a blink.
      {"browInnerUp_L", 0.55, 0.25, 0.5, 0.35, 0.5},
      {"browInnerUp_R", 0.58, 0.25, 0.5, 0.35, 0.45},
      {"eyeBlink_L", 1.10, 0.07, 0.04, 0.12, 1.0},
      {"eyeBlink_R", 1.10, 0.07, 0.04, 0.12, 1.0},
      {"browOuterUp_L", 1.95, 0.2, 0.4, 0.3, 0.45},
      {"browOuterUp_R", 1.95, 0.2, 0.4, 0.3, 0.35},
      {"jawLeft", 2.3, 0.25, 0.3, 0.25, 0.35},
      {"mouthLeft", 2.35, 0.25, 0.3, 0.25, 0.4},
      // An asymmetric smile that builds, with a blink, a dimple and a wink.
      {"mouthSmile_L", 3.35, 0.45, 1.0, 0.4, 0.9},
      {"mouthSmile_R", 3.45, 0.45, 0.8, 0.45, 0.65},
      {"cheekSquint_L", 3.5, 0.4, 0.9, 0.4, 0.6},
      {"eyeSquint_L", 3.55, 0.4, 0.8, 0.4, 0.35},
      {"eyeBlink_L", 3.90, 0.07, 0.04, 0.12, 0.95},
      {"eyeBlink_R", 3.90, 0.07, 0.04, 0.12, 0.95},
      {"mouthDimple_L", 4.05, 0.3, 0.4, 0.3, 0.45},
      {"eyeBlink_L", 4.45, 0.12, 0.2, 0.2, 1.0},  // wink
      // Skeptical: one brow down, the other up, a one-sided sneer and frown.
      {"browDown_R", 5.1, 0.3, 0.5, 0.35, 0.7},
      {"browOuterUp_L", 5.1, 0.3, 0.5, 0.35, 0.8},
      {"noseSneer_L", 5.2, 0.25, 0.35, 0.3, 0.6},
      {"mouthUpperUp_L", 5.25, 0.25, 0.3, 0.3, 0.3},
      {"mouthFrown_R", 5.15, 0.3, 0.4, 0.35, 0.45},
      {"cheekSquint_R", 5.2, 0.3, 0.4, 0.3, 0.35},
      {"eyeSquint_R", 5.2, 0.3, 0.4, 0.3, 0.3},
      // Talking 2: worried, then frowning in concentration; a sideways and a forward jaw, a blink.
      {"browInnerUp_L", 6.0, 0.35, 1.0, 0.4, 0.7},
      {"browInnerUp_R", 6.0, 0.35, 1.0, 0.4, 0.7},
      {"mouthFrown_L", 6.2, 0.3, 0.8, 0.35, 0.5},
      {"mouthFrown_R", 6.2, 0.3, 0.8, 0.35, 0.45},
      {"jawRight", 6.85, 0.25, 0.3, 0.25, 0.35},
      {"mouthRight", 6.95, 0.25, 0.3, 0.25, 0.4},
      {"eyeBlink_L", 7.2, 0.07, 0.04, 0.12, 1.0},
      {"eyeBlink_R", 7.2, 0.07, 0.04, 0.12, 1.0},
      {"mouthDimple_R", 7.35, 0.25, 0.3, 0.25, 0.35},
      {"browDown_L", 7.6, 0.3, 0.5, 0.3, 0.5},
      {"browDown_R", 7.6, 0.3, 0.5, 0.3, 0.45},
      {"noseSneer_R", 7.95, 0.2, 0.2, 0.25, 0.4},
      {"jawForward", 7.9, 0.2, 0.25, 0.25, 0.4},
      // Surprise, then a blow-out with puffed cheeks, a last blink and back to neutral.
      {"eyeWide_L", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"eyeWide_R", 8.65, 0.15, 0.55, 0.35, 0.85},
      {"browInnerUp_L", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"browInnerUp_R", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"browOuterUp_L", 8.65, 0.15, 0.55, 0.35, 0.85},
      {"browOuterUp_R", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"jawOpen", 8.7, 0.15, 0.45, 0.35, 0.6},
      {"cheekPuff_L", 9.5, 0.2, 0.3, 0.25, 0.85},
      {"cheekPuff_R", 9.5, 0.2, 0.3, 0.25, 0.8},
      {"mouthPucker", 9.5, 0.2, 0.3, 0.25, 0.35},
      {"eyeBlink_L", 10.1, 0.07, 0.04, 0.12, 1.0},
      {"eyeBlink_R", 10.1, 0.07, 0.04, 0.12, 1.0},
  };

  for (const auto& g : gestures) ev.push_back(g);
  return ev;
}

std::string mirrorName(const std::string& name) {
  auto endsWith = [&](const std::string& s) {
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (endsWith("_L")) return name.substr(0, name.size() - 2) + "_R";
  if (endsWith("_R")) return name.substr(0, name.size() - 2) + "_L";
  if (endsWith("Left")) return name.substr(0, name.size() - 4) + "Right";
  if (endsWith("Right")) return name.substr(0, name.size() - 5) + "Left";
  return name;
}

}  // namespace

Eigen::MatrixXd makeDemoPerformance(const Rig& rig, int frames, double fps, int leadIn) {
  if (frames <= 0) return {};
  const int poses = rig.numPoses();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(frames, poses);
  if (fps <= 0.0) fps = 60.0;
  leadIn = std::max(0, std::min(leadIn, frames));
  const std::vector<Event> script = performanceScript();
  // Resolve each event's pose once for the plain and the mirrored pass.
  std::vector<int> plain(script.size()), flipped(script.size());
  for (size_t e = 0; e < script.size(); ++e) {
    plain[e] = rig.poseIndex(script[e].pose);
    flipped[e] = rig.poseIndex(mirrorName(script[e].pose));
  }
  const double available = (frames - leadIn) / fps;
  const double speed = available > 0.0 && available < kScriptSeconds ? kScriptSeconds / available : 1.0;
  // Events on one pose combine like independent probabilities: 1 - prod(1 - w_i) stays in [0, 1] and is smooth.
  Eigen::VectorXd keep(poses);
  for (int f = leadIn; f < frames; ++f) {
    const double t = (f - leadIn) / fps * speed;
    const int pass = static_cast<int>(std::floor(t / kScriptSeconds));
    const double local = t - pass * kScriptSeconds;
    const bool mirror = (pass % 2) == 1;
    keep.setOnes();
    for (size_t e = 0; e < script.size(); ++e) {
      const int p = mirror ? flipped[e] : plain[e];
      if (p < 0) continue;
      const double value = envelope(script[e], local);
      if (value > 0.0) keep[p] *= 1.0 - clamp01(value);
    }
    for (int p = 0; p < poses; ++p) w(f, p) = clamp01(1.0 - keep[p]);
  }
  return w;
}

}  // namespace blendmap::core
