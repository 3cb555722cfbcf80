// The incremental re-solve (SolveScheduler) and the colourings on the embedded default: the visible frame first,
// then the whole take behind, cancelled and restarted by the next change, ending exactly where a plain causal solve
// of the same parameters ends; and BP's pose-set colouring uses fewer sets than the baseline's.

#include <gtest/gtest.h>

#include <set>
#include <thread>

#include "app/studio/face_coloring.h"
#include "app/studio/inspector.h"
#include "app/studio/solve_scheduler.h"
#include "core/pipeline/evaluation.h"
#include "core/util/error.h"

using namespace blendmap;

namespace {
class DemoDocument : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    doc_ = studio::loadDocument(studio::DocumentSource{}, core::RetargetSetup{}).release();
  }
  static void TearDownTestSuite() {
    delete doc_;
    doc_ = nullptr;
  }
  static studio::Document* doc_;
};
studio::Document* DemoDocument::doc_ = nullptr;

std::vector<std::vector<int>> labelsOf(const core::TakeSolution& s) {
  std::vector<std::vector<int>> out;
  for (const auto& f : s.frames) out.push_back(f.pairs().labels);
  return out;
}
}  // namespace

TEST_F(DemoDocument, DocumentIsReadyForTheViewport) {
  const studio::Document& d = *doc_;
  EXPECT_GT(d.rig.numVertices(), 1000);
  EXPECT_EQ(d.owner.size(), static_cast<size_t>(d.rig.numVertices()));
  EXPECT_FALSE(d.faceVertices.empty());
  EXPECT_FALSE(d.triangles.empty());
  EXPECT_FALSE(d.edges.empty());
  EXPECT_FALSE(d.truth.empty()) << "the embedded default carries its ground truth";
  EXPECT_GT(d.radius, 1.0f);
  for (int v : d.faceVertices) ASSERT_GE(d.owner[v], 0) << "every face vertex has an owning feature";
}

TEST_F(DemoDocument, SynchronousPassMatchesAPlainCausalSolve) {
  studio::SchedulerOptions o;
  o.background = false;
  studio::SolveScheduler s(*doc_, o);
  core::SolveParams p;
  p.ks = 0.3;
  const double ms = s.setParams(p, 100);
  EXPECT_GE(ms, 0.0);
  EXPECT_TRUE(s.idle());
  EXPECT_TRUE(s.solvedThrough(false, doc_->numFrames() - 1));
  EXPECT_TRUE(s.solvedThrough(true, doc_->numFrames() - 1)) << "the baseline is solved too";
  core::TakeSolution got, want = doc_->retargeter->solve(p);
  ASSERT_TRUE(s.completeSolution(false, got));
  EXPECT_EQ(labelsOf(got), labelsOf(want));
  core::SolveParams ind = p;
  ind.solver = core::SolverKind::Independent;
  core::TakeSolution base;
  ASSERT_TRUE(s.completeSolution(true, base));
  EXPECT_EQ(labelsOf(base), labelsOf(doc_->retargeter->solve(ind)));
  std::vector<ui::FrameStatus> status;
  std::vector<studio::FrameStats> stats;
  s.snapshot(false, status, stats);
  for (auto st : status) EXPECT_EQ(st, ui::FrameStatus::Solved);
  EXPECT_EQ(stats[0].flips, 0);
  EXPECT_GT(stats[1].markerCount, 0);
  EXPECT_GT(stats[1].denseCount, 0) << "truth gives dense statistics";
  EXPECT_EQ(stats[1].meanWeights.size(), doc_->rig.numPoses());
}

TEST_F(DemoDocument, FrameStatsAreTheReportsPerFrameMetrics) {
  // The studio's per-frame numbers and report.json's are one computation (core/metrics/frame_metrics.h): equal, not
  // close, for the paper's solver and for pose sets (whose flips count sets, not their dominant pairs).
  for (core::SolverKind kind : {core::SolverKind::Bp, core::SolverKind::PoseSets}) {
    studio::SchedulerOptions o;
    o.background = false;
    o.baseline = false;
    studio::SolveScheduler s(*doc_, o);
    core::SolveParams p;
    p.solver = kind;
    s.setParams(p, 0);
    core::TakeSolution sol;
    ASSERT_TRUE(s.completeSolution(false, sol));
    std::vector<ui::FrameStatus> status;
    std::vector<studio::FrameStats> stats;
    s.snapshot(false, status, stats);
    const core::Evaluation ev = core::evaluate(*doc_->retargeter, sol, &doc_->truth);
    const core::TakeMetrics& m = ev.metrics;
    ASSERT_EQ(stats.size(), m.frameMarkerRms.size());
    for (size_t f = 0; f < stats.size(); ++f) {
      const std::string what = core::solverName(kind) + " frame " + std::to_string(f);
      ASSERT_EQ(stats[f].markerRms(), m.frameMarkerRms[f]) << what;
      ASSERT_EQ(stats[f].denseRms(), m.frameDenseRms[f]) << what;
      ASSERT_EQ(stats[f].flips, m.frameFlips[f]) << what;
      ASSERT_EQ(stats[f].poses, m.framePoses[f]) << what;
      ASSERT_EQ(stats[f].meanWeights, ev.meanWeights.row(static_cast<Eigen::Index>(f)).transpose().cast<float>())
          << what;
    }
  }
}

TEST_F(DemoDocument, BackgroundPassIsCancelledAndRestartedByTheNextChange) {
  studio::SolveScheduler s(*doc_);
  const int visible = 250;
  core::SolveParams p;
  p.ks = 0.05;
  s.setParams(p, visible);
  // The visible frame is there at once, before the background pass reaches it.
  studio::SolvedFrame f;
  ASSERT_TRUE(s.frame(false, visible, f));
  EXPECT_TRUE(f.status == ui::FrameStatus::Preview || f.status == ui::FrameStatus::Solved);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  // Change again mid-pass (a slider drag): earlier work is cancelled, every frame ends with the last parameters.
  p.ks = 0.8;
  p.kt = 0.4;
  s.setParams(p, visible);
  p.ks = 1.5;
  const double ms = s.setParams(p, visible);
  EXPECT_GE(ms, 0.0);
  EXPECT_EQ(s.params().ks, 1.5);
  s.wait();
  EXPECT_TRUE(s.idle());
  core::TakeSolution got;
  ASSERT_TRUE(s.completeSolution(false, got));
  EXPECT_EQ(labelsOf(got), labelsOf(doc_->retargeter->solve(p)))
      << "after cancellations the take equals a fresh causal solve with the final parameters";
  EXPECT_GT(s.progress().lastTakeSeconds, 0.0);
  EXPECT_FALSE(s.progress().running);
}

TEST_F(DemoDocument, StaleFramesAreMarkedUntilReSolved) {
  studio::SolveScheduler s(*doc_);
  core::SolveParams p;
  s.setParams(p, 0);
  s.wait();
  p.ks = 2.0;
  s.setParams(p, 10);
  std::vector<ui::FrameStatus> status;
  std::vector<studio::FrameStats> stats;
  s.snapshot(false, status, stats);
  // Right after the change nothing past the worker's position can be solved with the new parameters.
  EXPECT_NE(status.back(), ui::FrameStatus::Solved);
  s.wait();
  s.snapshot(false, status, stats);
  EXPECT_EQ(status.back(), ui::FrameStatus::Solved);
  core::SolveParams bad;
  bad.ks = -1.0;
  EXPECT_THROW(s.setParams(bad, 0), core::Error);
}

TEST_F(DemoDocument, PoseSetColouringAndLegendAgree) {
  studio::SchedulerOptions o;
  o.background = false;
  studio::SolveScheduler s(*doc_, o);
  s.setParams(core::SolveParams{}, 0);
  studio::SolvedFrame f;
  ASSERT_TRUE(s.frame(false, 300, f));
  palette::PoseSetColors palette;
  palette.resolve(studio::setsOnFace(*doc_, f.solution));
  studio::ColoringInputs in;
  in.doc = doc_;
  in.solution = &f.solution;
  in.stats = &f.stats;
  in.frame = 300;
  const studio::ColoringResult c = studio::colorFace(in, ui::Coloring{}, palette);
  EXPECT_TRUE(c.categorical);
  const auto legend = studio::poseSetLegend(*doc_, f.solution, palette);
  std::set<std::tuple<float, float, float>> colours;
  for (int v : doc_->faceVertices) {
    const palette::Color want =
        palette.color(studio::labelKey(doc_->labels(), f.solution.pairs().labels[doc_->owner[v]]));
    ASSERT_EQ(Eigen::RowVector3f(c.colors.row(v)), studio::colorRow(want)) << "vertex " << v;
    colours.insert({want[0], want[1], want[2]});
  }
  EXPECT_EQ(colours.size(), legend.size()) << "the legend lists exactly the sets on the face";
  double total = 0;
  for (size_t k = 0; k < legend.size(); ++k) {
    total += legend[k].coverage;
    if (k) {
      EXPECT_GE(legend[k - 1].coverage, legend[k].coverage) << "largest first";
    }
    EXPECT_FALSE(legend[k].poseA.empty());
  }
  EXPECT_NEAR(total, 1.0, 1e-9);
  // Weight colouring comes with a colour bar; error colouring against the truth too.
  ui::Coloring w{ui::ColoringKind::Weight, doc_->rig.poseNames[0]};
  EXPECT_TRUE(studio::colorFace(in, w, palette).bar.visible);
  render::Points3f mesh = doc_->retargeter->blendFrame(f.solution).cast<float>();
  in.mesh = &mesh;
  in.errorScale = 0.3;
  const auto e = studio::colorFace(in, ui::Coloring{ui::ColoringKind::Error, ""}, palette);
  EXPECT_TRUE(e.bar.visible);
  EXPECT_NE(e.bar.title.find("truth"), std::string::npos);
}

TEST_F(DemoDocument, BpUsesFewerPoseSetsOverTheFaceThanTheBaseline) {
  studio::SchedulerOptions o;
  o.background = false;
  studio::SolveScheduler s(*doc_, o);
  s.setParams(core::SolveParams{}, 0);
  palette::PoseSetColors palette;
  int bpTotal = 0, baseTotal = 0;
  for (int frame = 60; frame < doc_->numFrames(); frame += 60) {
    studio::SolvedFrame bp, base;
    ASSERT_TRUE(s.frame(false, frame, bp));
    ASSERT_TRUE(s.frame(true, frame, base));
    const int nBp = static_cast<int>(studio::poseSetLegend(*doc_, bp.solution, palette).size());
    const int nBase = static_cast<int>(studio::poseSetLegend(*doc_, base.solution, palette).size());
    EXPECT_LE(nBp, nBase) << "frame " << frame;
    bpTotal += nBp;
    baseTotal += nBase;
  }
  EXPECT_LT(2 * bpTotal, baseTotal) << "BP: " << bpTotal << " sets over the sampled frames, baseline: " << baseTotal;
}

TEST_F(DemoDocument, InspectorListsTheChosenSetAndCheaperOrCloseAlternatives) {
  studio::SchedulerOptions o;
  o.background = false;
  studio::SolveScheduler s(*doc_, o);
  core::SolveParams p;
  s.setParams(p, 0);
  studio::SolvedFrame f, prev;
  ASSERT_TRUE(s.frame(false, 200, f));
  ASSERT_TRUE(s.frame(false, 199, prev));
  const ui::InspectorModel m = studio::inspectFeature(*doc_, 200, f.solution, &prev.solution, p, 3, &f.stats);
  ASSERT_TRUE(m.valid);
  EXPECT_EQ(m.feature, 3);
  EXPECT_NEAR(m.w0 + m.wa + m.wb, 1.0, 1e-6);
  ASSERT_GE(m.alternatives.size(), 2u);
  int chosen = 0;
  for (size_t k = 0; k < m.alternatives.size(); ++k) {
    chosen += m.alternatives[k].chosen;
    if (k) {
      EXPECT_LE(m.alternatives[k - 1].localCost, m.alternatives[k].localCost);
    }
    EXPECT_GE(m.alternatives[k].localCost, m.alternatives[k].dataCost - 1e-9) << "smoothness terms are >= 0";
  }
  EXPECT_EQ(chosen, 1);
  auto costs = doc_->retargeter->frameCosts(200);
  const int L = doc_->labels().size();
  const int label = f.solution.pairs().labels[3];
  for (const auto& a : m.alternatives)
    if (a.chosen) {
      EXPECT_FLOAT_EQ(static_cast<float>(a.dataCost), costs->unary[3 * L + label]);
    }
  EXPECT_FALSE(studio::inspectFeature(*doc_, 200, f.solution, &prev.solution, p, -1, nullptr).valid);
}
