#include "app/cli/solve_options.h"

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::app {

void declareSolveOptions(Args& a) {
  a.option("preset", "PATH", "JSON file of option values (e.g. assets/presets/paper.json); flags given win")
      .option("solver", "bp|independent|global|sets",
              "bp: the paper's BP; independent: Pighin & Lewis baseline; global: bounded least squares, all poses;\n"
              "                            sets: BP over pruned lists of --set-size poses per feature (a variant)",
              "bp")
      .option("ks", "X", "spatial smoothness weight k_s (normalised cost units)", "0.1")
      .option("kt", "Y", "temporal smoothness weight k_t", "0.1")
      .option("global-kt", "L", "global solver: temporal weight lambda_t on |w - w_prev|^2 (normalised units)", "0")
      .option("set-size", "K", "sets: poses per pose set (2..6)", "3")
      .option("set-candidates", "C", "sets: poses kept per feature by the ranking fit (candidates: their K-subsets)",
              "8")
      .option("refit", "", "re-solve the chosen sets' weights jointly so the blended mesh fits the markers (box)")
      .option("refit-mu", "M", "refit: pull towards the per-patch weights (normalised units)", "0.01")
      .option("refit-smooth", "S", "refit: neighbours sharing a pose agree on its weight (normalised units)", "0")
      .option("refit-kt", "W", "refit: pull towards the previous frame's weights of kept poses (normalised units)", "0")
      .option("max-sweeps", "N", "cap on BP forward+backward sweeps per frame", "6")
      .option("tolerance", "T", "BP stops when no message changes by more than T", "1e-4")
      .option("damping", "D", "BP message damping in [0, 1)", "0")
      .option("cold-start", "", "start every frame's BP from zero messages (default: warm start)")
      .option("weights", "simplex|box", "pose weights: convex with the neutral (paper) or each in [0, 1]", "simplex")
      .option("raw-costs", "", "do not normalise costs by |patch| * sigma^2")
      .option("graph", "geodesic|knn|mesh", "feature graph: geodesic Voronoi, k nearest, or mesh edges", "geodesic")
      .option("k", "N", "neighbours per feature for --graph knn", "6")
      .option("dense", "", "dense mode: every take marker is a vertex v<i>; mesh-edge graph; own-vertex blending")
      .option("blend", "partition|per-pose",
              "partition: method.md's blend; per-pose: each pose averaged over the "
              "features whose set holds it",
              "partition")
      .option("consensus", "", "vertices on mesh parts without markers (teeth, eyes) take per-pose consensus weights")
      .option("blend-radius", "R", "blending Gaussian sigma, in units of the median marker spacing", "1")
      .option("neutral-frame", "N", "frame number of the neutral frame used for alignment", "first frame")
      .option("stable", "M1,M2,...", "markers used to remove head motion", "the markers poses move least")
      .option("no-stabilize", "", "do not remove head motion")
      .option("compensate", "R",
              "expression-compensated stabilisation: R rounds of a global expression fit and a rigid refit on all "
              "markers after the stable-marker fit (0: stable markers only, method.md)",
              "0")
      .option("displacement", "rig|take",
              "targets relative to the rig neutral (method.md) or to the take's neutral frame", "rig")
      .option("holdout", "K", "hide every K-th marker from the solve and report held-out marker RMS", "off")
      .option("threads", "N", "threads for unary costs, and for BP on dense graphs", "all cores")
      .option("fps", "F", "frame rate when the take does not say", "60");
}

void readSolveOptions(Args& a, core::RetargetJob& job) {
  using core::Error;
  if (a.has("preset")) a.applyPreset(a.str("preset"));
  job.params.solver = core::parseSolverKind(a.str("solver", "bp"));
  job.params.ks = a.number("ks", 0.1, 0.0, 1e6);
  job.params.kt = a.number("kt", 0.1, 0.0, 1e6);
  job.params.global.temporal = a.number("global-kt", 0.0, 0.0, 1e6);
  job.params.bp.maxSweeps = static_cast<int>(a.integer("max-sweeps", 6, 1, 10000));
  job.params.bp.tolerance = a.number("tolerance", 1e-4, 0.0, 1e6);
  job.params.bp.damping = a.number("damping", 0.0, 0.0, 0.999);
  job.params.bp.warmStart = !a.has("cold-start");
  job.params.sets.setSize = static_cast<int>(a.integer("set-size", 3, 2, 6));
  job.params.sets.candidatePoses = static_cast<int>(a.integer("set-candidates", 8, 2, 64));
  job.params.refit.enabled = a.has("refit");
  job.params.refit.regularisation = a.number("refit-mu", 0.01, 0.0, 1e6);
  job.params.refit.smoothness = a.number("refit-smooth", 0.0, 0.0, 1e6);
  job.params.refit.temporal = a.number("refit-kt", 0.0, 0.0, 1e6);
  if (a.has("weights")) {
    const std::string sw = a.str("weights");
    job.params.sets.domain = sw == "simplex" ? core::WeightDomain::Simplex : core::WeightDomain::Box;
  }
  const std::string w = a.str("weights", "simplex");
  if (w == "simplex")
    job.setup.cost.domain = core::WeightDomain::Simplex;
  else if (w == "box")
    job.setup.cost.domain = core::WeightDomain::Box;
  else
    throw Error("--weights must be simplex or box (got '" + w + "')");
  job.setup.cost.normalise = !a.has("raw-costs");
  job.setup.graph.kind = core::parseGraphKind(a.str("graph", a.has("dense") ? "mesh" : "geodesic"));
  job.setup.graph.k = static_cast<int>(a.integer("k", 6, 1, 64));
  job.setup.blend.ownVertex = a.has("dense");
  const std::string bm = a.str("blend", "partition");
  if (bm == "partition")
    job.setup.poseBlend.mode = core::SetBlendMode::Partition;
  else if (bm == "per-pose")
    job.setup.poseBlend.mode = core::SetBlendMode::PerPose;
  else
    throw Error("--blend must be partition or per-pose (got '" + bm + "')");
  job.setup.poseBlend.consensusOffSurface = a.has("consensus");
  job.setup.blend.radius = a.number("blend-radius", 1.0, 1e-3, 1e3);
  job.setup.alignment.neutralFrame = static_cast<int>(a.integer("neutral-frame", -1, -1, 1000000000));
  if (a.has("stable")) {
    for (const auto& s : core::splitFields(a.str("stable"), ','))
      if (!s.empty()) job.setup.alignment.stableMarkers.push_back(s);
  }
  job.setup.alignment.stabilize = !a.has("no-stabilize");
  job.setup.alignment.expressionRounds = static_cast<int>(a.integer("compensate", 0, 0, 20));
  const std::string d = a.str("displacement", "rig");
  if (d == "rig")
    job.setup.alignment.reference = core::DisplacementReference::RigNeutral;
  else if (d == "take")
    job.setup.alignment.reference = core::DisplacementReference::NeutralFrame;
  else
    throw Error("--displacement must be rig or take (got '" + d + "')");
  job.holdout = static_cast<int>(a.integer("holdout", 0, 0, 100000));
  if (job.holdout == 1) throw Error("--holdout 1 would hide every marker; use K >= 2 (5 hides every fifth)");
  job.setup.threads = static_cast<int>(a.integer("threads", 0, 0, 256));
  job.params.bp.threads = job.setup.threads;  // 0: all cores on large (dense) graphs, one thread otherwise
  job.fps = a.number("fps", 60.0, 1e-3, 1e5);
}

}  // namespace blendmap::app
