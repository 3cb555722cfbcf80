#pragma once
// The inputs of blendmap-bench, built once per process from ../shared/data: the ICT-FaceKit rig, the Live Link
// curves bound to it, and the synthetic takes of BENCHMARKS.md (the same as `blendmap synth --markers 100
// --candidates 0-9408 --noise 0.03 --occlusion 0.01 --head-motion --unit-scale 10 --seed 1`, and its dense variant
// with every vertex 0-9408 a marker). Exits with a message when the data are absent.

#include <memory>
#include <string>
#include <vector>

#include "core/formats/rig.h"
#include "core/retarget/retargeter.h"
#include "core/synth/synth.h"

namespace blendmap::bench {

struct BenchData {
  std::string dataDir;
  std::shared_ptr<const core::Rig> rig;  ///< shared by every Retargeter of the benchmarks
  Eigen::MatrixXd curves;                ///< Live Link frames by rig poses
  core::SynthResult take100;
  std::unique_ptr<core::Retargeter> retargeter100;  ///< default setup (geodesic graph), unaries not precomputed
};

/// Loads and synthesises on first use (a few seconds), then returns the same object.
BenchData& benchData();

struct DenseData {
  core::SynthResult take;  ///< 9,409 markers v0 .. v9408, `frames` frames (30 neutral lead-in frames first)
  std::unique_ptr<core::Retargeter> retargeter;  ///< mesh-edge graph, own-vertex blending
};

/// The dense take (built on first use): the first `performanceFrames` Live Link frames after the lead-in.
DenseData& denseData();

/// Frames of the 100-marker take to solve causally (BLENDMAP_BENCH_FRAMES, default all 358).
int benchFrames();

/// The settings of method.md's table: normalised costs, k_s = k_t = 0.1, 6 sweeps, tolerance 1e-4, warm start.
core::SolveParams paperParams();

}  // namespace blendmap::bench
