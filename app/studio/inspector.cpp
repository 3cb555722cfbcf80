#include "app/studio/inspector.h"

#include <algorithm>
#include <numeric>

namespace blendmap::studio {

ui::InspectorModel inspectFeature(Document& doc, int frame, const core::FrameSolution& solution,
                                  const core::FrameSolution* previous, const core::SolveParams& params, int feature,
                                  const FrameStats* stats, const InspectOptions& options) {
  ui::InspectorModel m;
  core::Retargeter& r = *doc.retargeter;
  if (feature < 0 || feature >= r.numFeatures() || !solution.solved()) return m;
  const core::LabelSet& labels = r.labels();
  m.valid = true;
  m.feature = feature;
  m.marker = doc.take.markerNames[r.featureMarkers()[feature]];
  const int chosen = solution.pairs().labels[feature];
  m.poseA = doc.rig.poseNames[labels.poseA(chosen)];
  m.poseB = doc.rig.poseNames[labels.poseB(chosen)];
  m.wa = solution.pairs().wa[feature];
  m.wb = solution.pairs().wb[feature];
  m.w0 = 1.0 - m.wa - m.wb;
  if (stats && stats->featureError.size() > feature && std::isfinite(stats->featureError[feature]))
    m.error = stats->featureError[feature];

  auto costs = r.frameCosts(frame);
  const int L = labels.size();
  const float* unary = costs->unary.data() + static_cast<size_t>(feature) * L;
  const bool temporal = previous && previous->solved();
  const bool bp = params.solver == core::SolverKind::Bp;
  const std::vector<int>& nb = r.graph().neighbours[feature];
  std::vector<double> local(L);
  for (int t = 0; t < L; ++t) {
    double c = unary[t];
    if (bp) {
      if (temporal) c += params.kt * labels.distance(t, previous->pairs().labels[feature]);
      for (int j : nb) c += params.ks * labels.distance(t, solution.pairs().labels[j]);
    }
    local[t] = c;
  }
  std::vector<int> order(L);
  std::iota(order.begin(), order.end(), 0);
  const int keep = std::min(L, options.alternatives + 1);
  std::partial_sort(order.begin(), order.begin() + keep, order.end(),
                    [&](int a, int b) { return local[a] != local[b] ? local[a] < local[b] : a < b; });
  order.resize(keep);
  if (std::find(order.begin(), order.end(), chosen) == order.end()) order.back() = chosen;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return local[a] < local[b]; });
  for (int t : order) {
    ui::InspectorModel::Alternative a;
    a.poseA = doc.rig.poseNames[labels.poseA(t)];
    a.poseB = doc.rig.poseNames[labels.poseB(t)];
    a.dataCost = unary[t];
    a.localCost = local[t];
    a.chosen = t == chosen;
    m.alternatives.push_back(a);
  }
  return m;
}

}  // namespace blendmap::studio
