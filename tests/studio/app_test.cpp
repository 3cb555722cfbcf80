// StudioApp, the window-less app: actions as the panels call them, playback timing, the viewports' content, export,
// sessions (including one whose files moved) and the quit prompt.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "app/studio/studio_app.h"
#include "render/renderer.h"
#include "studio_test_support.h"

namespace fs = std::filesystem;
using namespace blendmap;
using studio::test::synchronousOptions;
using studio::test::TempDir;

TEST(StudioApp, OpensTheEmbeddedDefaultAndDrivesTheViewports) {
  TempDir tmp;
  studio::StudioApp app(synchronousOptions(tmp.path()));
  ASSERT_NE(app.document(), nullptr);
  EXPECT_TRUE(app.startupError().empty()) << app.startupError();
  app.update(0.0);
  app.setViewRects({{0, 0, 800, 600}});
  EXPECT_TRUE(app.settled());
  EXPECT_EQ(app.model().documentName, "embedded default");
  EXPECT_GE(app.model().lastVisibleSolveMs, 0.0);
  EXPECT_FALSE(app.model().bp.legend.empty());
  EXPECT_EQ(app.model().timeline.numFrames, app.document()->numFrames());

  // Lazy uploads: drawing twice uploads once; a new colouring uploads colours only.
  render::NullRenderer r;
  r.drawView({0, 0, 800, 600}, app.camera(), app.content(0), app.style(0));
  const long first = r.uploadStats().uploads;
  EXPECT_GT(first, 0);
  app.update(0.01);
  r.drawView({0, 0, 800, 600}, app.camera(), app.content(0), app.style(0));
  EXPECT_EQ(r.uploadStats().uploads, first);
  app.view().coloring.kind = ui::ColoringKind::Flips;
  app.viewChanged();
  app.update(0.02);
  r.drawView({0, 0, 800, 600}, app.camera(), app.content(0), app.style(0));
  EXPECT_EQ(r.uploadStats().uploads, first + 4)
      << "face colours, error-vector colours and the two marker layers' colours (their rims follow the face)";

  // Layers toggle what a viewport contains.
  app.view().layers.targets = app.view().layers.reconstructed = app.view().layers.errors = false;
  EXPECT_TRUE(app.content(0).points.empty());
  EXPECT_TRUE(app.content(0).lines.empty());

  // Compare: two viewports, the right one the baseline, with more pose sets on the face.
  app.view().layers.targets = true;
  app.view().coloring.kind = ui::ColoringKind::PoseSet;
  app.view().mode = ui::ViewMode::Compare;
  app.setFrame(400);
  app.update(0.03);
  EXPECT_EQ(app.numViews(), 2);
  EXPECT_TRUE(app.slot(1).baseline);
  EXPECT_LT(app.model().bp.legend.size(), app.model().independent.legend.size());
  app.setViewRects({{0, 0, 400, 600}, {402, 0, 400, 600}});
  const core::Json d = app.describeViews();
  ASSERT_EQ(d.find("views")->size(), 2u);
  EXPECT_GT(d.find("views")->asArray()[0].find("markers")->size(), 20u) << "markers project into the viewport";
  app.toggleBaseline();
  EXPECT_EQ(app.view().mode, ui::ViewMode::Independent);
}

TEST(StudioApp, PlaybackFollowsTheClockAndDropsFrames) {
  TempDir tmp;
  studio::StudioApp app(synchronousOptions(tmp.path()));
  app.update(10.0);
  app.setFrame(0);
  app.togglePlay();
  app.update(10.5);  // half a second at 60 fps, however few UI frames were drawn
  EXPECT_EQ(app.playback().frame, 30);
  app.update(11.0);
  EXPECT_EQ(app.playback().frame, 60);
  app.togglePlay();
  app.step(1);
  EXPECT_EQ(app.playback().frame, 61);
  app.step(-2);
  EXPECT_EQ(app.playback().frame, 59);
  app.setFrame(app.document()->numFrames() - 1);
  app.step(1);
  EXPECT_EQ(app.playback().frame, 0) << "loop wraps";
  app.update(11.1);
  ASSERT_FALSE(app.model().timeline.pops.empty());
  app.setFrame(0);
  app.jumpToNextPop();
  EXPECT_EQ(app.playback().frame, app.model().timeline.pops.front());
}

TEST(StudioApp, ParameterChangesReSolveAndMarkTheSessionUnsaved) {
  TempDir tmp;
  studio::StudioApp app(synchronousOptions(tmp.path()));
  app.update(0.0);
  EXPECT_FALSE(app.model().unsaved);
  core::SolveParams p = app.editParams();
  p.ks = 3.0;
  app.setParams(p);
  EXPECT_TRUE(app.model().unsaved);
  EXPECT_DOUBLE_EQ(app.scheduler()->params().ks, 3.0);
  app.update(0.1);
  EXPECT_TRUE(app.settled());
  p.ks = -1;  // refused, the old value stays
  app.setParams(p);
  EXPECT_FALSE(app.model().errorMessage.empty());
  EXPECT_DOUBLE_EQ(app.editParams().ks, 3.0);
  app.dismissError();
  // Quitting with unsaved changes asks first.
  app.requestQuit();
  EXPECT_TRUE(app.model().quitPrompt);
  EXPECT_FALSE(app.quitRequested());
  app.answerQuit(false, false);
  EXPECT_FALSE(app.quitRequested());
  app.requestQuit();
  app.answerQuit(false, true);
  EXPECT_TRUE(app.quitRequested());
}

TEST(StudioApp, SessionsSaveAndReopenAndMovedFilesGiveAMessage) {
  TempDir tmp;
  const std::string session = (tmp.path() / "a.blendmap.json").string();
  {
    studio::StudioApp app(synchronousOptions(tmp.path()));
    core::SolveParams p = app.editParams();
    p.kt = 0.7;
    app.setParams(p);
    app.view().mode = ui::ViewMode::Compare;
    app.camera().yaw = 0.3f;
    app.setFrame(42);
    app.saveSession(session);
    EXPECT_FALSE(app.model().unsaved);
    EXPECT_EQ(app.model().sessionPath, session);
  }
  {
    studio::StudioOptions o = synchronousOptions(tmp.path());
    o.sessionPath = session;
    studio::StudioApp app(o);
    app.update(0.0);
    ASSERT_NE(app.document(), nullptr);
    EXPECT_DOUBLE_EQ(app.scheduler()->params().kt, 0.7);
    EXPECT_EQ(app.view().mode, ui::ViewMode::Compare);
    EXPECT_FLOAT_EQ(app.camera().yaw, 0.3f);
    EXPECT_EQ(app.playback().frame, 42);
    EXPECT_TRUE(app.model().errorMessage.empty());
  }
  // A session whose files are gone: a clear message, the parameters applied, the open scene kept, no crash.
  const std::string lost = (tmp.path() / "lost.json").string();
  std::ofstream(lost) << R"({"format": "blendmap-studio session", "version": 1,
    "document": {"demo": false, "rig": "/nonexistent/ict", "take": "/nonexistent/take.csv"},
    "params": {"solver": "bp", "ks": 0.9, "kt": 0.1}})";
  studio::StudioApp app(synchronousOptions(tmp.path()));
  app.open(ui::FileKind::Session, lost);
  EXPECT_NE(app.model().errorMessage.find("not there"), std::string::npos) << app.model().errorMessage;
  EXPECT_NE(app.model().errorMessage.find("/nonexistent/ict"), std::string::npos);
  ASSERT_NE(app.document(), nullptr);
  EXPECT_TRUE(app.document()->source.demo);
  EXPECT_DOUBLE_EQ(app.scheduler()->params().ks, 0.9);
  // At start-up the same session is a start-up error (headless runs exit with it) over the embedded default.
  studio::StudioOptions o = synchronousOptions(tmp.path());
  o.sessionPath = lost;
  studio::StudioApp startup(o);
  EXPECT_NE(startup.startupError().find("not there"), std::string::npos);
  // Opening a rig that does not exist keeps the open scene and says which file.
  app.dismissError();
  app.open(ui::FileKind::Rig, "/nonexistent/rig");
  app.open(ui::FileKind::Take, "/nonexistent/take.csv");
  EXPECT_NE(app.model().errorMessage.find("/nonexistent/rig"), std::string::npos) << app.model().errorMessage;
  EXPECT_TRUE(app.document()->source.demo);
}

TEST(StudioApp, ExportWritesWhatTheCliWrites) {
  TempDir tmp;
  studio::StudioApp app(synchronousOptions(tmp.path()));
  app.update(0.0);
  const fs::path out = tmp.path() / "export-bp";
  app.exportResult(core::SolverKind::Bp, out.string());
  for (int k = 0; k < 600 && (app.model().exporting || !fs::exists(out / "report.json")); ++k) {
    app.update(0.1 * k);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (const char* f : {"labels.csv", "curves.csv", "mesh.pc2", "report.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  // The DCC files beside them (the embedded default is at 60 fps, Maya's ntscf, so the .anim is written too).
  for (const char* f : {"result.glb", "result_livelink.csv", "result.anim", "result_split.glb"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_TRUE(app.model().errorMessage.empty()) << app.model().errorMessage;
  EXPECT_NE(app.model().statusLine.find("exported"), std::string::npos);
  EXPECT_NE(app.model().statusLine.find("result.glb, result_livelink.csv, result.anim, result_split.glb"),
            std::string::npos)
      << app.model().statusLine;
}

TEST(StudioApp, LegendCountsWhatTheViewportShows) {
  TempDir tmp;
  studio::StudioApp app(synchronousOptions(tmp.path()));
  app.setViewRects({{0, 0, 800, 600}});
  app.setFrame(400);
  app.update(0.0);
  const studio::Document& d = *app.document();
  // The legend's sets and shares are exactly those of the face vertices the viewport shows, by area.
  auto check = [&](const char* what) {
    const std::vector<char>& vis = app.slot(0).visible;
    ASSERT_EQ(vis.size(), static_cast<size_t>(d.rig.numVertices())) << what;
    const core::FrameSolution& sol = app.slot(0).current.solution;
    std::map<int, double> area;
    double total = 0;
    for (int v : d.faceVertices)
      if (vis[v] && d.owner[v] >= 0) area[sol.pairs().labels[d.owner[v]]] += d.vertexArea[v], total += d.vertexArea[v];
    const auto& legend = app.model().bp.legend;
    ASSERT_EQ(legend.size(), area.size()) << what;
    double sum = 0;
    for (const auto& e : legend) {
      ASSERT_TRUE(area.count(e.label)) << what;
      EXPECT_NEAR(e.coverage, area[e.label] / total, 1e-9) << what;
      sum += e.coverage;
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << what;
    EXPECT_TRUE(app.model().bp.legendScope.inView);
    EXPECT_GE(app.model().bp.legendScope.setsOnFace, static_cast<int>(legend.size()));
  };
  check("front");
  const double frontShare = app.model().bp.legendScope.visibleShare;
  EXPECT_GT(frontShare, 0.2);
  EXPECT_LT(frontShare, 0.95) << "the sides and the far side of the face are not in view from the front";
  // From the character's left only that side shows: fewer of the face's vertices, and the legend follows.
  app.cameraPreset(true);
  app.update(0.1);
  check("side");
  EXPECT_LT(app.model().bp.legendScope.visibleShare, frontShare);
  // Zoomed in on a small part of the face, the legend covers that part only.
  app.cameraPreset(false);
  app.camera().zoom(12);
  app.update(0.2);
  check("zoomed");
  EXPECT_LT(app.model().bp.legendScope.visibleShare, 0.5 * frontShare);
  EXPECT_LT(app.slot(0).visibilityMs, 250.0);
}

TEST(StudioApp, ASetHasOneColourInEveryViewPaneLegendAndRun) {
  TempDir tmp;
  std::map<std::string, ui::Rgb> seen;  // poses -> colour, over everything below
  int checked = 0, shared = 0;
  auto record = [&](const ui::SolverView& sv, const std::string& where) {
    for (const ui::LegendEntry& e : sv.legend) {
      const std::string key = e.poseA + "+" + e.poseB;
      auto [it, fresh] = seen.emplace(key, e.color);
      EXPECT_EQ(it->second, e.color) << key << " in " << where;
      ++checked;
      shared += !fresh;
    }
  };
  for (int run = 0; run < 2; ++run) {
    studio::StudioApp app(synchronousOptions(tmp.path()));
    app.setFrame(run == 0 ? 300 : 450);
    app.setFrame(300);
    app.setViewRects({{0, 0, 800, 600}});
    app.update(0.0);
    record(app.model().bp, "the BP view, run " + std::to_string(run));
    app.view().mode = ui::ViewMode::Compare;
    app.viewChanged();
    app.setViewRects({{0, 0, 400, 600}, {400, 0, 400, 600}});
    app.update(0.1);
    record(app.model().bp, "the compare view's BP pane, run " + std::to_string(run));
    record(app.model().independent, "the compare view's baseline pane, run " + std::to_string(run));
    app.view().mode = ui::ViewMode::Independent;
    app.viewChanged();
    app.setViewRects({{0, 0, 800, 600}});
    app.update(0.2);
    record(app.model().independent, "the baseline view, run " + std::to_string(run));
  }
  EXPECT_GT(shared, checked / 2) << "sets were seen in several places";
  // Sets on screen at once are apart: the legends of the compare view name distinct colours for distinct sets.
  std::set<ui::Rgb> colours;
  for (const auto& [poses, c] : seen) colours.insert(c);
  EXPECT_EQ(colours.size(), seen.size());
}

TEST(StudioApp, CurvesNameTheShownSolverAndOverlayTheTruthAndTheTimelineTheBaselinesFlips) {
  TempDir tmp;
  studio::StudioApp app(synchronousOptions(tmp.path()));
  app.setViewRects({{0, 0, 800, 600}});
  app.update(0.0);
  const studio::Document& d = *app.document();
  ASSERT_EQ(d.truthCurves.rows(), d.numFrames()) << "the embedded default has its truth curves";
  auto checkCurves = [&](const std::string& solver) {
    const ui::CurvesModel& c = app.model().curves;
    EXPECT_NE(c.title.find("(" + solver + ")"), std::string::npos) << c.title;
    EXPECT_TRUE(c.hasTruth);
    ASSERT_EQ(c.truth.size(), c.series.size());
    int truths = 0;
    for (size_t k = 0; k < c.series.size(); ++k)
      if (c.truth[k]) {
        ++truths;
        ASSERT_GT(k, 0u);
        EXPECT_EQ(c.colors[k], c.colors[k - 1]) << "a truth curve has its pose's colour";
        const std::string pose = c.names[k].substr(0, c.names[k].find(" (truth)"));
        const int p = d.rig.poseIndex(pose);
        ASSERT_GE(p, 0) << c.names[k];
        for (int f = 0; f < d.numFrames(); f += 50) EXPECT_FLOAT_EQ(c.series[k][f], float(d.truthCurves(f, p)));
      }
    EXPECT_EQ(2 * truths, static_cast<int>(c.series.size())) << "each pose's curve with its truth";
  };
  checkCurves("BP");
  EXPECT_TRUE(app.model().timeline.overlayFlips.empty()) << "no overlay outside the compare view";
  app.view().mode = ui::ViewMode::Independent;
  app.viewChanged();
  app.update(0.1);
  checkCurves("independent");
  EXPECT_EQ(app.model().curves.title.find("BP"), std::string::npos);
  app.view().mode = ui::ViewMode::Compare;
  app.viewChanged();
  app.setViewRects({{0, 0, 400, 600}, {400, 0, 400, 600}});
  app.update(0.2);
  const ui::TimelineModel& tl = app.model().timeline;
  ASSERT_EQ(tl.overlayFlips.size(), tl.flips.size());
  double bp = 0, base = 0;
  for (size_t f = 1; f < tl.flips.size(); ++f) bp += tl.flips[f], base += tl.overlayFlips[f];
  EXPECT_LT(bp, base) << "the overlay is the baseline's flips, which BP's smoothing reduces";

  // truth_curves.csv beside a take: columns by pose name, rows by the take's frame numbers, the rest NaN.
  const fs::path csv = fs::path(tmp.path()) / "truth_curves.csv";
  {
    std::ofstream o(csv);
    o << "frame," << d.rig.poseNames[2] << ",notAPose," << d.rig.poseNames[0] << "\n";
    for (int f = 5; f < 10; ++f) o << d.take.frameNumbers[f] << "," << 0.1 * f << ",9," << 0.5 << "\n";
  }
  const Eigen::MatrixXd t = studio::readTruthCurves(csv.string(), d.rig, d.take);
  ASSERT_EQ(t.rows(), d.numFrames());
  ASSERT_EQ(t.cols(), d.rig.numPoses());
  EXPECT_DOUBLE_EQ(t(7, 2), 0.7);
  EXPECT_DOUBLE_EQ(t(9, 0), 0.5);
  EXPECT_TRUE(std::isnan(t(4, 2)));
  EXPECT_TRUE(std::isnan(t(7, 1)));
}
