#include "core/pipeline/retarget_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/util/format.h"

namespace blendmap::core {

namespace {
Json num(double v) {
  return std::isfinite(v) ? Json(v) : Json();
}
}  // namespace

namespace {
// Per certified frame: (E - LB) / E.
std::vector<double> frameGaps(const TakeSolution& s) {
  std::vector<double> gaps;
  for (const FrameSolution& f : s.frames)
    if (const BpFrame* b = std::get_if<BpFrame>(&f); b && std::isfinite(b->lowerBound)) {
      const double e = b->energy.total();
      gaps.push_back(e > 0 ? std::max(0.0, (e - b->lowerBound) / e) : 0.0);
    }
  return gaps;
}
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

// Pose sets of three to six poses (SolverKind::PoseSets): the pair columns hold the set's first two poses, then
// pose_c, wc, pose_d, wd, ...; w0 = 1 - the sum of all weights.
std::string poseSetLabelsCsvText(const Retargeter& r, const TakeSolution& solution) {
  const auto& rig = r.rig();
  const int k = std::get<PoseSetFrame>(solution.frames[0]).sets.k;
  std::string out = "frame,marker,vertex,pose_a,pose_b,w0,wa,wb";
  for (int q = 2; q < k; ++q) out += std::string(",pose_") + char('a' + q) + ",w" + char('a' + q);
  out += "\n";
  char buf[64];
  for (int f = 0; f < r.numFrames(); ++f) {
    const PoseSetWeights& s = std::get<PoseSetFrame>(solution.frames[f]).sets;
    for (int i = 0; i < r.numFeatures(); ++i) {
      const int16_t* p = s.poses.data() + static_cast<size_t>(i) * k;
      const float* w = s.weights.data() + static_cast<size_t>(i) * k;
      double sum = 0.0;
      for (int q = 0; q < k; ++q) sum += w[q];
      out += std::to_string(r.take().frameNumbers[f]) + "," + r.take().markerNames[r.featureMarkers()[i]] + "," +
             std::to_string(r.featureVertices()[i]) + "," + rig.poseNames[p[0]] + "," + rig.poseNames[p[1]];
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f", 1.0 - sum, w[0], w[1]);
      out += buf;
      for (int q = 2; q < k; ++q) {
        std::snprintf(buf, sizeof buf, ",%.6f", w[q]);
        out += "," + rig.poseNames[p[q]] + buf;
      }
      out += "\n";
    }
  }
  return out;
}
}  // namespace

std::string labelsCsvText(const Retargeter& r, const TakeSolution& solution) {
  const auto& rig = r.rig();
  const auto& take = r.take();
  const auto& L = r.labels();
  std::string out = "frame,marker,vertex,pose_a,pose_b,w0,wa,wb\n";
  if (solution.params.solver == SolverKind::Global)
    // The global solve has no pose sets: one weight per pose for the whole face, written to curves.csv.
    return "# solver global: no pose sets; the per-frame pose weights are curves.csv\n" + out;
  const PoseSetFrame* sets = solution.frames.empty() ? nullptr : std::get_if<PoseSetFrame>(&solution.frames[0]);
  if (sets && sets->sets.k > 2) return poseSetLabelsCsvText(r, solution);
  out.reserve(static_cast<size_t>(r.numFrames()) * r.numFeatures() * 64);
  char buf[64];
  for (int f = 0; f < r.numFrames(); ++f) {
    const FeatureWeights& w = solution.frames[f].pairs();
    for (int i = 0; i < r.numFeatures(); ++i) {
      const int l = w.labels[i];
      out += std::to_string(take.frameNumbers[f]);
      out += ',';
      out += take.markerNames[r.featureMarkers()[i]];
      out += ',';
      out += std::to_string(r.featureVertices()[i]);
      out += ',';
      out += rig.poseNames[L.poseA(l)];
      out += ',';
      out += rig.poseNames[L.poseB(l)];
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f\n", 1.0 - w.wa[i] - w.wb[i], w.wa[i], w.wb[i]);
      out += buf;
    }
  }
  return out;
}

std::string curvesCsvText(const std::vector<std::string>& poseNames, const std::vector<int>& frameNumbers,
                          const Eigen::MatrixXd& curves) {
  std::string out = "frame";
  for (const auto& n : poseNames) out += "," + n;
  out += '\n';
  char buf[32];
  for (Eigen::Index f = 0; f < curves.rows(); ++f) {
    out += std::to_string(frameNumbers[f]);
    for (Eigen::Index p = 0; p < curves.cols(); ++p) {
      std::snprintf(buf, sizeof buf, ",%.6f", curves(f, p));
      out += buf;
    }
    out += '\n';
  }
  return out;
}

std::string curvesCsvText(const Retargeter& r, const Eigen::MatrixXd& curves) {
  return curvesCsvText(r.rig().poseNames, r.take().frameNumbers, curves);
}

namespace {
Json numbers(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push(num(x));
  return a;
}

// The global solve's cross-validation: its choice, its errors and the whole grid.
Json crossValidationJson(const GlobalRegularisationResult& cv) {
  Json j = Json::object();
  j.set("ran", cv.crossValidated);
  if (!cv.crossValidated) {
    j.set("reason", cv.reason);
    return j;
  }
  j.set("folds", cv.folds);
  j.set("frames", cv.frames);
  j.set("rms", num(cv.cvRms));
  j.set("rms_off", num(cv.cvRmsOff));
  j.set("rms_do_nothing", num(cv.cvRmsDoNothing));
  j.set("l1_scale", cv.l1Scale);
  j.set("l2_scale", cv.l2Scale);
  j.set("l1_grid", numbers(cv.l1Grid));
  j.set("l2_grid", numbers(cv.l2Grid));
  Json grid = Json::array();  // rows: l1; columns: l2
  for (Eigen::Index a = 0; a < cv.cvRmsGrid.rows(); ++a) {
    Json row = Json::array();
    for (Eigen::Index b = 0; b < cv.cvRmsGrid.cols(); ++b) row.push(num(cv.cvRmsGrid(a, b)));
    grid.push(row);
  }
  j.set("rms_grid", grid);
  j.set("ms", cv.ms);
  return j;
}

// One line on the global solve's regularisation for the summary.
std::string regularisationLine(const TakeSolution& s) {
  const GlobalSolveOptions& g = s.params.global;
  std::string out = "  regularisation      " + kGlobalRegularisationNames.str(g.regularisation);
  if (g.regularisation == GlobalRegularisation::Off) return out + " (plain bounded least squares)\n";
  out += ": l1 = " + fmt("%.4g", g.l1) + ", l2 = " + fmt("%.4g", g.l2);
  if (const GlobalRegularisationResult* cv = s.globalRegularisation.get()) {
    if (!cv->crossValidated) return out + " (no cross-validation: " + cv->reason + ")\n";
    out += " (CV held-out RMS " + fmt("%.5g", cv->cvRms) + "; unregularised " + fmt("%.5g", cv->cvRmsOff) +
           ", do-nothing " + fmt("%.5g", cv->cvRmsDoNothing) + "; " + std::to_string(cv->folds) + " folds x " +
           std::to_string(cv->frames) + " frames, " + fmt("%.0f", cv->ms) + " ms)";
  }
  return out + "\n";
}
}  // namespace

Json reportJson(const Retargeter& r, const TakeSolution& s, const Evaluation& ev, const ReportTimings& t) {
  const TakeMetrics& m = ev.metrics;
  const int nf = r.numFrames();
  Json j = Json::object();
  j.set("tool", "blendmap");
  j.set("solver", solverName(s.params.solver));
  j.set("ks", s.params.ks);
  if (s.params.solver == SolverKind::Bp) j.set("schedule", kScheduleNames.str(s.params.schedule));
  j.set("kt", s.params.kt);
  j.set("frames", nf);
  j.set("features", r.numFeatures());
  j.set("labels", r.labels().size());
  j.set("poses", r.rig().numPoses());
  j.set("vertices", r.rig().numVertices());
  j.set("welded_vertices", r.rig().weldedVertices);
  j.set("rig", r.rig().source);
  j.set("take", r.take().source);
  j.set("fps", r.take().fps);
  Json metrics = Json::object();
  metrics.set("marker_rms", num(m.markerRms));
  metrics.set("label_flips", num(m.labelFlips));
  metrics.set("edge_discontinuity", num(m.edgeDiscontinuity));
  metrics.set("poses_per_frame", num(m.posesPerFrame));
  metrics.set("active_poses_per_frame", num(m.activePosesPerFrame));
  metrics.set("active_pose_weight", kActivePoseWeight);
  metrics.set("curve_fit_rms", num(ev.curveFitRms));
  if (s.params.solver == SolverKind::Bp || s.params.solver == SolverKind::Independent) {
    // The whole take's energy: the frames' causal energies (each temporal term once, against the previous frame).
    double takeEnergy = 0.0;
    for (const FrameSolution& f : s.frames) takeEnergy += f.energy().total();
    metrics.set("take_energy", takeEnergy);
  }
  if (std::isfinite(m.heldoutMarkerRms)) metrics.set("heldout_marker_rms", m.heldoutMarkerRms);
  if (std::isfinite(m.heldoutMarkerRmsDoNothing))
    metrics.set("heldout_marker_rms_do_nothing", m.heldoutMarkerRmsDoNothing);
  if (m.hasTruth()) {
    metrics.set("dense_rms", num(m.denseRms));
    metrics.set("dense_rms_do_nothing", num(m.denseRmsDoNothing));
    metrics.set("dense_rms_ratio", num(m.denseRmsDoNothing > 0 ? m.denseRms / m.denseRmsDoNothing : NAN));
    metrics.set("jitter_ratio", num(m.jitterRatio));
  }
  if (const std::vector<double> gaps = frameGaps(s); !gaps.empty()) {
    // The certificate (SolveParams::certify): how far BP's energy can be from each frame's optimum.
    Json g = Json::object();
    g.set("median", quantile(gaps, 0.5));
    g.set("p90", quantile(gaps, 0.9));
    g.set("max", quantile(gaps, 1.0));
    g.set("frames", gaps.size());
    metrics.set("optimality_gap", g);
  }
  j.set("metrics", metrics);
  Json timings = Json::object();
  timings.set("unary_ms_per_frame", nf ? t.unaryMs / nf : 0.0);
  timings.set("solve_ms_per_frame", nf ? t.solveMs / nf : 0.0);
  timings.set("blend_ms_per_frame", nf ? t.blendMs / nf : 0.0);
  timings.set("load_ms", t.loadMs);
  timings.set("setup_ms", t.setupMs);
  timings.set("total_ms", t.totalMs);
  j.set("timings", timings);
  {
    // k_s and k_t are in units of sigma^2 per patch marker: the absolute values say what a label change costs in
    // squared rig units, and the rig-equivalent what k method.md's rig normalisation would need for the same solve.
    const PatchCostModel& c = r.costs();
    Json costs = Json::object();
    costs.set("scale", kCostScaleNames.str(c.usedScale()));
    costs.set("scale_requested", kCostScaleNames.str(r.setup().cost.scale));
    costs.set("sigma2", c.sigma2());
    costs.set("rig_sigma2", c.rigSigma2());
    costs.set("take_sigma2", r.takeSigma2());
    const double absolute = c.usedScale() == CostScale::Raw ? 1.0 : c.sigma2();
    costs.set("ks_absolute", s.params.ks * absolute);
    costs.set("kt_absolute", s.params.kt * absolute);
    costs.set("ks_rig_equivalent", s.params.ks * absolute / c.rigSigma2());
    costs.set("kt_rig_equivalent", s.params.kt * absolute / c.rigSigma2());
    j.set("costs", costs);
  }
  Json graph = Json::object();
  graph.set("kind", graphKindName(r.setup().graph.kind));
  graph.set("edges", r.graph().edges.size());
  j.set("graph", graph);
  // How feature weights spread over the mesh: what `blendmap export --split` needs to rebuild the blend exactly.
  const RetargetSetup& setup = r.setup();
  Json blend = Json::object();
  blend.set("radius", setup.blend.radius);
  blend.set("max_features", setup.blend.maxFeatures);
  blend.set("geodesic", setup.blend.geodesic);
  blend.set("own_vertex", setup.blend.ownVertex);
  blend.set("mode", kSetBlendModeNames.str(setup.poseBlend.mode));
  blend.set("consensus_off_surface", setup.poseBlend.consensusOffSurface);
  blend.set("sigma", r.blender().sigma());
  j.set("blend", blend);
  const Alignment& a = r.alignment();
  Json align = Json::object();
  align.set("neutral_frame", r.take().frameNumbers[a.neutralFrameIndex]);
  align.set("neutral_frames", a.neutralFrameCount);
  align.set("displacement", kDisplacementReferenceNames.str(a.reference));
  align.set("displacement_requested", kDisplacementReferenceNames.str(r.setup().alignment.reference));
  align.set("displacement_reason", a.displacementDecision.reason);
  if (r.setup().alignment.reference == DisplacementReference::Auto) {
    align.set("noise_level", a.displacementDecision.noiseLevel);
    align.set("displacement_threshold", a.displacementDecision.threshold);
  }
  align.set("scale", a.scale);
  align.set("neutral_rms", a.neutralRms);
  Json stable = Json::array();
  for (int mk : a.stableMarkers) stable.push(r.take().markerNames[mk]);
  align.set("stable_markers", stable);
  if (!a.stableChoice.markers.empty()) {
    align.set("stable_choice", kStableChoiceNames.str(a.stableChoice.used));
    align.set("stable_reason", a.stableChoice.reason);
    align.set("stable_rigidity_rig", a.stableChoice.rigRigidity);
    align.set("stable_rigidity_take", a.stableChoice.takeRigidity);
  } else {
    align.set("stable_choice", "named");
  }
  align.set("frames_without_stable_fit", a.framesWithoutStableFit);
  align.set("expression_rounds", r.setup().alignment.expressionRounds);
  if (!a.compensatedRms.empty()) {
    double sum = 0;
    for (double v : a.compensatedRms) sum += v;
    align.set("compensated_rms_mean", sum / static_cast<double>(a.compensatedRms.size()));
  }
  j.set("alignment", align);
  double meanSweeps = 0.0, convergedFraction = 0.0;
  for (const auto& f : s.frames) meanSweeps += f.iterations(), convergedFraction += f.converged();
  if (nf) meanSweeps /= nf, convergedFraction /= nf;
  if (s.params.solver == SolverKind::Bp) {
    Json bp = Json::object();
    bp.set("max_sweeps", s.params.bp.maxSweeps);
    bp.set("tolerance", s.params.bp.tolerance);
    bp.set("damping", s.params.bp.damping);
    bp.set("mean_sweeps", meanSweeps);
    bp.set("converged_fraction", convergedFraction);
    j.set("bp", bp);
  }
  if (s.params.solver == SolverKind::Global) {
    Json g = Json::object();
    g.set("temporal", s.params.global.temporal);
    g.set("regularisation", kGlobalRegularisationNames.str(s.params.global.regularisation));
    const bool off = s.params.global.regularisation == GlobalRegularisation::Off;
    g.set("l1", off ? 0.0 : s.params.global.l1);
    g.set("l2", off ? 0.0 : s.params.global.l2);
    if (s.globalRegularisation) g.set("cross_validation", crossValidationJson(*s.globalRegularisation));
    g.set("lower", s.params.global.lower);
    g.set("upper", s.params.global.upper);
    g.set("mean_iterations", meanSweeps);  // the solvers' per-frame iteration count (QP iterations for global)
    g.set("converged_fraction", convergedFraction);
    j.set("global", g);
  }
  Json perFrame = Json::array();
  for (int f = 0; f < nf; ++f) {
    const EnergyTerms& e = s.frames[f].energy();
    Json pf = Json::object();
    pf.set("frame", r.take().frameNumbers[f]);
    pf.set("energy", e.total());
    pf.set("unary", e.unary);
    pf.set("temporal", e.temporal);
    pf.set("spatial", e.spatial);
    if (const BpFrame* b = std::get_if<BpFrame>(&s.frames[f]); b && std::isfinite(b->lowerBound)) {
      pf.set("lower_bound", b->lowerBound);
      pf.set("gap", e.total() > 0 ? std::max(0.0, (e.total() - b->lowerBound) / e.total()) : 0.0);
    }
    if (f < static_cast<int>(m.frameFlips.size())) pf.set("flips", m.frameFlips[f]);
    if (f < static_cast<int>(m.framePoses.size())) pf.set("poses", m.framePoses[f]);
    if (f < static_cast<int>(m.frameActivePoses.size())) pf.set("active_poses", m.frameActivePoses[f]);
    if (f < static_cast<int>(m.frameMarkerRms.size())) pf.set("marker_rms", num(m.frameMarkerRms[f]));
    if (f < static_cast<int>(m.frameDenseRms.size())) pf.set("dense_rms", num(m.frameDenseRms[f]));
    perFrame.push(pf);
  }
  j.set("per_frame", perFrame);
  return j;
}

std::string summaryText(const Retargeter& r, const TakeSolution& s, const Evaluation& ev, const ReportTimings& t) {
  const TakeMetrics& m = ev.metrics;
  const int nf = r.numFrames();
  std::string out;
  out += "blendmap retarget: " + solverName(s.params.solver) + "  k_s = " + fmt("%g", s.params.ks) +
         "  k_t = " + fmt("%g", s.params.kt) + "\n";
  out += "  rig     " + r.rig().source + "  (" + std::to_string(r.rig().numVertices()) + " vertices, " +
         std::to_string(r.rig().numPoses()) + " poses, " + std::to_string(r.labels().size()) + " pose sets" +
         (r.rig().weldedVertices > 0 ? ", " + std::to_string(r.rig().weldedVertices) + " split vertices welded" : "") +
         (r.rig().meshDefects.empty() ? "" : ", " + r.rig().meshDefects.describe()) + ")\n";
  out += "  take    " + r.take().source + "  (" + std::to_string(nf) + " frames at " + fmt("%g", r.take().fps) +
         " fps, " + std::to_string(r.numFeatures()) + " features, " + std::to_string(r.graph().edges.size()) +
         " graph edges)\n";
  {
    const Alignment& a = r.alignment();
    const std::string neutral =
        a.neutralFrameCount > 1
            ? "neutral frames " + std::to_string(r.take().frameNumbers[a.neutralFrameIndex]) + "-" +
                  std::to_string(r.take().frameNumbers[a.neutralFrameIndex + a.neutralFrameCount - 1]) + " (median)"
            : "neutral frame " + std::to_string(r.take().frameNumbers[a.neutralFrameIndex]);
    out += "  align   scale " + fmt("%.6g", a.scale) + ", " + neutral + ", RMS " + fmt("%.4g", a.neutralRms) +
           " rig units, " + std::to_string(a.stableMarkers.size()) + " stable markers\n";
    out += "  displacement " + a.displacementDecision.reason + "\n";
    if (!a.stableChoice.markers.empty()) out += "  stable  " + a.stableChoice.reason + "\n";
  }
  {
    const PatchCostModel& c = r.costs();
    const double absolute = c.usedScale() == CostScale::Raw ? 1.0 : c.sigma2();
    out += "  costs   " + kCostScaleNames.str(c.usedScale()) + " scale, sigma^2 " + fmt("%.4g", c.sigma2()) +
           " (take " + fmt("%.4g", r.takeSigma2()) + ", rig " + fmt("%.4g", c.rigSigma2()) +
           ") squared rig units: k_s = " + fmt("%.4g", s.params.ks * absolute) +
           ", k_t = " + fmt("%.4g", s.params.kt * absolute) + " absolute (" +
           fmt("%.3g", s.params.ks * absolute / c.rigSigma2()) + ", " +
           fmt("%.3g", s.params.kt * absolute / c.rigSigma2()) + " in method.md's rig units)\n";
  }
  out += "  marker RMS          " + fmt("%.5g", m.markerRms) + " rig units\n";
  if (const std::vector<double> gaps = frameGaps(s); !gaps.empty())
    out += "  optimality gap      (E - lower bound) / E per frame: median " + fmt("%.3g", quantile(gaps, 0.5)) +
           ", 90% " + fmt("%.3g", quantile(gaps, 0.9)) + ", max " + fmt("%.3g", quantile(gaps, 1.0)) + " (" +
           std::to_string(gaps.size()) + " frames, tree decomposition)\n";
  if (s.params.solver == SolverKind::Global) out += regularisationLine(s);
  if (std::isfinite(m.heldoutMarkerRms)) {
    out += "  held-out marker RMS " + fmt("%.5g", m.heldoutMarkerRms) + " rig units";
    if (std::isfinite(m.heldoutMarkerRmsDoNothing) && m.heldoutMarkerRmsDoNothing > 0)
      out += " (do-nothing " + fmt("%.5g", m.heldoutMarkerRmsDoNothing) + ", ratio " +
             fmt("%.3f", m.heldoutMarkerRms / m.heldoutMarkerRmsDoNothing) + ")";
    out += "\n";
  }
  if (m.hasTruth()) {
    out += "  dense RMS           " + fmt("%.5g", m.denseRms) + " rig units (do-nothing " +
           fmt("%.5g", m.denseRmsDoNothing) + ", ratio " + fmt("%.3f", m.denseRms / m.denseRmsDoNothing) + ")\n";
    out += "  jitter ratio        " + fmt("%.3f", m.jitterRatio) + "\n";
  }
  if (std::isfinite(m.labelFlips)) {
    out += "  label flips         " + fmt("%.4f", m.labelFlips) + " per feature per frame\n";
    out += "  edge discontinuity  " + fmt("%.4f", m.edgeDiscontinuity) + "\n";
    out += "  poses per frame     " + fmt("%.2f", m.posesPerFrame) + "\n";
  } else {
    out += "  label flips         - (no pose sets: global solve)\n";
  }
  out += "  active poses        " + fmt("%.2f", m.activePosesPerFrame) + " per frame (weight > " +
         fmt("%g", kActivePoseWeight) + ")\n";
  out += "  curve fit RMS       " + fmt("%.5g", ev.curveFitRms) +
         " rig units (curves.csv as a plain blendshape sum vs mesh.pc2)\n";
  out += "  time per frame      unary " + fmt("%.2f", nf ? t.unaryMs / nf : 0.0) + " ms, solve " +
         fmt("%.2f", nf ? t.solveMs / nf : 0.0) + " ms, blend " + fmt("%.2f", nf ? t.blendMs / nf : 0.0) +
         " ms (load " + fmt("%.0f", t.loadMs) + " ms, setup " + fmt("%.0f", t.setupMs) + " ms)\n";
  return out;
}

}  // namespace blendmap::core
