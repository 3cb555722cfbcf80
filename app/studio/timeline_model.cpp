#include "app/studio/timeline_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/metrics/metrics.h"

namespace blendmap::studio {

void fillTimelineProgress(const SchedulerProgress& p, ui::TimelineModel& tl) {
  tl.solving = p.running;
  tl.progress = p.total > 0 ? static_cast<double>(p.done) / p.total : 0.0;
  tl.etaSeconds = p.etaSeconds;
  tl.progressText = p.running ? (p.phase.empty() ? std::string("queued") : p.phase) + ": " + std::to_string(p.done) +
                                    "/" + std::to_string(p.total) + " frames"
                              : "all frames solved";
}

std::vector<int> fillTimelineFrames(const Document& doc, const std::vector<SolvedFrame>& primary,
                                    const std::vector<SolvedFrame>& shown, ui::TimelineModel& tl,
                                    const std::vector<SolvedFrame>* overlay) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const int nf = doc.numFrames();
  tl.numFrames = nf;
  tl.fps = doc.take.fps;
  tl.frameNumbers = doc.take.frameNumbers;
  tl.status.resize(nf);
  for (int f = 0; f < nf; ++f) tl.status[f] = primary[f].solution.solved() ? primary[f].status : ui::FrameStatus::Stale;
  for (int f = 0; f < nf; ++f)
    if (primary[f].status == ui::FrameStatus::InProgress) tl.status[f] = ui::FrameStatus::InProgress;
  tl.energy.assign(nf, kNaN);
  tl.flips.assign(nf, kNaN);
  tl.error.assign(nf, kNaN);
  std::vector<int> pops;
  const int popThreshold = std::max(1, static_cast<int>(std::ceil(0.05 * doc.numFeatures())));
  for (int f = 0; f < nf; ++f) {
    if (!shown[f].solution.solved()) continue;
    tl.energy[f] = static_cast<float>(shown[f].stats.energy);
    tl.flips[f] = static_cast<float>(shown[f].stats.flips);
    tl.error[f] = static_cast<float>(shown[f].stats.markerRms());
    if (f > 0 && shown[f].stats.flips >= popThreshold) pops.push_back(f);
  }
  tl.pops = pops;
  tl.overlayFlips.clear();
  if (overlay) {
    tl.overlayFlips.assign(nf, kNaN);
    for (int f = 0; f < nf && f < static_cast<int>(overlay->size()); ++f)
      if ((*overlay)[f].solution.solved()) tl.overlayFlips[f] = static_cast<float>((*overlay)[f].stats.flips);
  }
  return pops;
}

ui::TakeMetricsModel takeMetrics(const Document& doc, const std::vector<SolvedFrame>& frames, bool baseline) {
  ui::TakeMetricsModel t;
  t.totalFrames = static_cast<int>(frames.size());
  std::vector<std::vector<int>> labels;
  double mSq = 0, dSq = 0, nSq = 0;
  long mN = 0, dN = 0;
  for (const SolvedFrame& fr : frames) {
    if (!fr.solution.solved()) break;
    labels.push_back(fr.solution.pairs().labels);
    if (fr.status == ui::FrameStatus::Solved || baseline) ++t.solvedFrames;
    mSq += fr.stats.markerSq;
    mN += fr.stats.markerCount;
    dSq += fr.stats.denseSq;
    nSq += fr.stats.nothingSq;
    dN += fr.stats.denseCount;
  }
  if (!labels.empty()) {
    core::TakeMetrics m;
    core::labelMetrics(labels, doc.retargeter->graph(), doc.labels(), m);
    t.labelFlips = std::isfinite(m.labelFlips) ? m.labelFlips : 0.0;
    t.edgeDiscontinuity = m.edgeDiscontinuity;
    t.posesPerFrame = m.posesPerFrame;
  }
  t.markerRms = mN ? std::sqrt(mSq / mN) : 0.0;
  if (dN) {
    t.denseRms = std::sqrt(dSq / dN);
    t.denseRmsDoNothing = std::sqrt(nSq / dN);
  }
  return t;
}

}  // namespace blendmap::studio
