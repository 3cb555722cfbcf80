#include "app/eval/eval_takes.h"

#include "core/formats/livelink.h"
#include "core/formats/marker_map.h"
#include "core/formats/pc2.h"
#include "core/formats/take_io.h"
#include "core/pipeline/evaluation.h"
#include "core/synth/synth.h"
#include "core/util/error.h"

namespace blendmap::app {

EvalTake ictLiveLinkTake(const core::Rig& rig, const std::string& liveLinkCsv, int holdout) {
  core::SynthOptions o;
  o.markers = 100;
  o.candidates = core::parseVertexRanges("0-9408", rig.numVertices());
  o.noise = 0.03;
  o.occlusion = 0.01;
  o.headMotion = true;
  o.unitScale = 10.0;
  o.seed = 1;
  const core::LiveLinkTake ll = core::readLiveLinkCsv(liveLinkCsv, o.fps);
  const core::CurveBinding binding = core::bindLiveLink(ll, rig);
  core::SynthResult s = core::synthesize(rig, binding.weights, o);
  EvalTake t;
  t.name = holdout > 0 ? "ict_livelink_holdout" : "ict_livelink";
  t.title = holdout > 0 ? "ICT-FaceKit + Live Link, every " + std::to_string(holdout) + "th marker held out"
                        : "ICT-FaceKit + Live Link (100 synthetic markers, ground truth)";
  t.vertices = core::resolveMarkerVertices(s.take, &s.map, rig.numVertices());
  t.take = std::make_shared<const core::Take>(std::move(s.take));
  t.truth = std::move(s.truth);
  if (holdout > 0) t.baseOptions = "--holdout " + std::to_string(holdout);
  return t;
}

EvalTake animFaceTake(const core::Rig& rig, const std::string& name, const std::string& title,
                      const std::string& maPath, const std::string& mapPath, int holdout, int stride) {
  EvalTake t;
  t.name = name;
  t.title = title;
  core::Take take = core::loadTake(maPath);
  if (stride > 1) {
    core::Take sub = take;
    sub.positions.clear();
    sub.frameNumbers.clear();
    for (int f = 0; f < take.numFrames(); f += stride) {
      sub.positions.push_back(take.positions[f]);
      sub.frameNumbers.push_back(take.frameNumbers[f]);
    }
    sub.fps = take.fps / stride;
    take = std::move(sub);
  }
  const core::MarkerMap map = core::readMarkerMap(mapPath, rig.numVertices(), &rig.neutral);
  t.vertices = core::resolveMarkerVertices(take, &map, rig.numVertices());
  t.take = std::make_shared<const core::Take>(std::move(take));
  // The defaults decide displacement (the actor's own neutral) and stable markers (the take's rigid cluster) from
  // the data, as for any user (issue 11): no per-take options but the held-out markers.
  t.baseOptions = "--holdout " + std::to_string(holdout);
  return t;
}

EvalTake fileTake(const core::Rig& rig, const std::string& takePath, const std::string& mapPath,
                  const std::string& truthPath, const std::string& baseOptions, const std::string& name,
                  const std::string& title) {
  EvalTake t;
  t.name = name;
  t.title = title.empty() ? takePath : title;
  t.take = std::make_shared<const core::Take>(core::loadTake(takePath));
  core::MarkerMap map;
  if (!mapPath.empty()) map = core::readMarkerMap(mapPath, rig.numVertices(), &rig.neutral);
  t.vertices = core::resolveMarkerVertices(*t.take, mapPath.empty() ? nullptr : &map, rig.numVertices());
  if (!truthPath.empty()) {
    t.truth = core::readPc2(truthPath);
    core::checkTruth(t.truth, rig.numVertices(), t.take->numFrames(), truthPath);
  }
  t.baseOptions = baseOptions;
  return t;
}

}  // namespace blendmap::app
