#include "core/demo/demo_scene.h"

#include "core/demo/demo_performance.h"
#include "core/demo/demo_rig.h"
#include "core/synth/synth.h"

namespace blendmap::core {

DemoScene makeDemoScene(const DemoSceneOptions& options) {
  DemoScene s;
  s.rig = makeDemoRig();
  const Eigen::MatrixXd weights = makeDemoPerformance(s.rig, options.performanceFrames, 60.0, 0);
  SynthOptions o;
  o.markers = options.markers;
  o.noise = options.noise;
  o.headMotion = true;
  o.occlusion = options.occlusion;
  o.unitScale = options.unitScale;
  o.seed = options.seed;
  o.leadIn = 30;
  o.fps = 60.0;
  SynthResult r = synthesize(s.rig, weights, o);
  s.take = std::move(r.take);
  s.take.source = "demo take";
  s.map = std::move(r.map);
  s.markerVertices = s.map.vertices;
  s.truth = std::move(r.truth);
  s.truthCurves = std::move(r.curves);
  return s;
}

}  // namespace blendmap::core
