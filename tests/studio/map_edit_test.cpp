// Marker map correction in the studio (issue #4: "pick a marker, pick a vertex, save"), without a window: the edit
// helpers, re-mapping through StudioApp (the rebuilt Retargeter uses the new vertex), undo, saving through core's
// atomic writer and reading the file back, sessions that keep unsaved edits, the quit prompt, and the background
// rebuild that never blocks the caller (edits made while it runs are queued, not lost).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "app/studio/session.h"
#include "app/studio/studio_app.h"
#include "core/demo/demo_scene.h"
#include "core/formats/marker_map_edit.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_io.h"
#include "studio_test_support.h"

namespace fs = std::filesystem;
using namespace blendmap;
using studio::test::synchronousOptions;
using studio::test::TempDir;

namespace {
/// A face vertex near marker m's vertex that is not already some marker's vertex.
int nearbyFreeVertex(const studio::Document& d, int m) {
  const Eigen::RowVector3d p = d.rig.neutral.row(d.markerVertices[m]);
  int best = -1;
  double bestD = 1e300;
  for (int v : d.faceVertices) {
    if (std::find(d.markerVertices.begin(), d.markerVertices.end(), v) != d.markerVertices.end()) continue;
    const double dist = (d.rig.neutral.row(v) - p).norm();
    if (dist < bestD) bestD = dist, best = v;
  }
  return best;
}

int featureOf(const core::Retargeter& r, int marker) {
  const auto& fm = r.featureMarkers();
  const auto it = std::find(fm.begin(), fm.end(), marker);
  return it == fm.end() ? -1 : static_cast<int>(it - fm.begin());
}
}  // namespace

TEST(MapEditHelpers, OverridesAreDroppedWhenTheyEqualTheFile) {
  std::vector<std::pair<std::string, int>> edits;
  studio::setMapOverride(edits, "a", 5, 3);
  studio::setMapOverride(edits, "b", 7, 7);  // the file's own vertex: no override
  ASSERT_EQ(edits.size(), 1u);
  studio::setMapOverride(edits, "a", 6, 3);
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].second, 6);
  studio::setMapOverride(edits, "a", 3, 3);  // back to the file's
  EXPECT_TRUE(edits.empty());

  core::Take take;
  take.markerNames = {"a", "b", "c"};
  const std::vector<int> file{10, 11, 12};
  const std::vector<int> v = studio::editedMarkerVertices(take, file, {{"c", 40}, {"zz", 1}, {"a", 30}});
  EXPECT_EQ(v, (std::vector<int>{30, 11, 40})) << "unknown markers are ignored";
}

TEST(MapEdit, RemapRebuildsWithTheNewVertexUndoesAndSavesARoundTrip) {
  TempDir tmp;
  studio::StudioApp app(synchronousOptions(tmp.path()));
  app.update(0.0);
  app.setViewRects({{0, 0, 800, 600}});
  studio::Document* d0 = app.document();
  ASSERT_NE(d0, nullptr);
  const core::Rig* rig0 = &d0->rig;
  const core::Take* take0 = &d0->take;
  const int m = 5;
  const int oldVertex = d0->markerVertices[m];
  const int newVertex = nearbyFreeVertex(*d0, m);
  ASSERT_GE(newVertex, 0);
  ASSERT_NE(newVertex, oldVertex);
  EXPECT_FALSE(app.model().mapEditor.unsaved);

  app.view().mapEdit.active = true;
  app.selectMapMarker(m);
  EXPECT_TRUE(app.view().mapEdit.pickingVertex);
  app.remapMarker(m, newVertex);
  app.update(0.1);
  studio::Document* d1 = app.document();
  ASSERT_NE(d1, nullptr);
  EXPECT_NE(d1, d0) << "a new document (and Retargeter) for the edited map";
  EXPECT_EQ(&d1->rig, rig0) << "the rebuilt document shares the rig, it does not copy it";
  EXPECT_EQ(&d1->take, take0) << "and the take";
  EXPECT_EQ(&d1->retargeter->rig(), rig0);
  EXPECT_EQ(&d1->retargeter->take(), take0);
  EXPECT_EQ(d1->markerVertices[m], newVertex);
  EXPECT_EQ(d1->retargeter->markerVertices()[m], newVertex);
  const int f = featureOf(*d1->retargeter, m);
  ASSERT_GE(f, 0);
  EXPECT_EQ(d1->retargeter->featureVertices()[f], newVertex) << "the rebuilt problem solves with the new vertex";
  EXPECT_EQ(d1->fileMarkerVertices[m], oldVertex);
  EXPECT_FALSE(d1->truth.empty()) << "the truth moved over to the rebuilt document";
  EXPECT_TRUE(app.settled());
  EXPECT_TRUE(app.model().mapEditor.unsaved);
  EXPECT_EQ(app.model().mapEditor.edited, 1);
  EXPECT_TRUE(app.model().unsaved) << "map edits are unsaved changes of the session too";
  ASSERT_EQ(app.mapHistory().size(), 1u);
  EXPECT_EQ(app.mapHistory()[0].from, oldVertex);
  EXPECT_EQ(app.mapHistory()[0].to, newVertex);
  // The overlay shows the old and the new vertex.
  EXPECT_GE(app.slot(0).mapPoints.positions.rows(), 2);
  EXPECT_GT(app.content(0).points.size(), 2u);

  // Quitting asks first.
  app.requestQuit();
  EXPECT_TRUE(app.model().quitPrompt);
  app.answerQuit(false, false);

  // Undo: back to the file's vertex and no edits.
  app.undoMapEdit();
  app.update(0.2);
  EXPECT_EQ(app.document()->markerVertices[m], oldVertex);
  EXPECT_EQ(app.document()->retargeter->markerVertices()[m], oldVertex);
  EXPECT_EQ(app.model().mapEditor.edited, 0);
  EXPECT_TRUE(app.mapHistory().empty());

  // Edit again and save: core's writer, read back by core's reader.
  app.remapMarker(m, newVertex);
  app.update(0.3);
  const std::string path = (tmp.path() / "edited_map.csv").string();
  app.saveMap(path);
  EXPECT_TRUE(app.model().errorMessage.empty()) << app.model().errorMessage;
  app.update(0.4);
  EXPECT_FALSE(app.model().mapEditor.unsaved);
  EXPECT_EQ(app.model().mapEditor.edited, 0) << "the saved file is the new reference";
  const core::MarkerMap saved = core::readMarkerMap(path, app.document()->rig.numVertices());
  const studio::Document& d = *app.document();
  ASSERT_EQ(saved.markers.size(), static_cast<size_t>(d.take.numMarkers()));
  for (int k = 0; k < d.take.numMarkers(); ++k)
    EXPECT_EQ(saved.vertices[saved.find(d.take.markerNames[k])], d.markerVertices[k]);
  EXPECT_EQ(saved.vertices[saved.find(d.take.markerNames[m])], newVertex);
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.rfind("# corrected in blendmap-studio", 0), 0u) << first;
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "no staging file left behind";
}

TEST(MapEdit, FilesSessionsAndTheSavedMapPath) {
  // The embedded default written out as files, so the map path is a real file.
  TempDir tmp;
  core::DemoScene scene = core::makeDemoScene();
  const fs::path rig = tmp.path() / "rig", takePath = tmp.path() / "take.csv", mapPath = tmp.path() / "map.csv";
  core::saveRig(scene.rig, rig.string());
  core::writeTakeCsv(scene.take, takePath.string());
  core::MarkerMap map;
  for (int k = 0; k < scene.take.numMarkers(); ++k)
    core::setMarkerVertex(map, scene.take.markerNames[k], scene.markerVertices[k], scene.rig.numVertices());
  core::saveMarkerMap(map, mapPath.string());

  studio::StudioOptions o = synchronousOptions(tmp.path() / "cfg");
  o.source.demo = false;
  o.source.rig = rig.string();
  o.source.take = takePath.string();
  o.source.map = mapPath.string();
  const std::string session = (tmp.path() / "s.blendmap.json").string();
  int m = 3, newVertex = -1;
  {
    studio::StudioApp app(o);
    app.update(0.0);
    ASSERT_NE(app.document(), nullptr) << app.model().errorMessage;
    newVertex = nearbyFreeVertex(*app.document(), m);
    app.remapMarker(m, newVertex);
    app.update(0.1);
    // A session saved with unsaved map edits keeps them.
    app.saveSession(session);
    EXPECT_TRUE(app.model().mapEditor.unsaved) << "still in no map file";
  }
  {
    studio::StudioOptions so = synchronousOptions(tmp.path() / "cfg");
    so.sessionPath = session;
    studio::StudioApp app(so);
    app.update(0.0);
    ASSERT_NE(app.document(), nullptr) << app.model().errorMessage;
    EXPECT_EQ(app.document()->markerVertices[m], newVertex) << "the session brought the edit back";
    EXPECT_EQ(app.document()->retargeter->markerVertices()[m], newVertex);
    EXPECT_TRUE(app.model().mapEditor.unsaved);
    // Saving the map: the session now refers to the new file and holds no edits.
    const std::string saved = (tmp.path() / "map_edited.csv").string();
    app.saveMap(saved);
    EXPECT_FALSE(app.model().mapEditor.unsaved);
    EXPECT_TRUE(app.model().unsaved);
    const studio::Session s = app.currentSession();
    EXPECT_EQ(fs::path(s.source.map).filename(), "map_edited.csv");
    EXPECT_TRUE(s.source.mapEdits.empty());
    app.saveSession(session);
  }
  {
    studio::StudioOptions so = synchronousOptions(tmp.path() / "cfg");
    so.sessionPath = session;
    studio::StudioApp app(so);
    app.update(0.0);
    ASSERT_NE(app.document(), nullptr);
    EXPECT_EQ(fs::path(app.document()->source.map).filename(), "map_edited.csv");
    EXPECT_EQ(app.document()->markerVertices[m], newVertex);
    EXPECT_FALSE(app.model().mapEditor.unsaved);
  }
  // Sessions carry the take's alignment choices too.
  studio::Session s;
  s.source.demo = false;
  s.source.rig = rig.string();
  s.source.take = takePath.string();
  s.source.displacement = core::DisplacementReference::NeutralFrame;
  s.source.stableChoice = core::StableChoice::Take;
  s.source.costScale = core::CostScale::Rig;
  s.source.neutralFrameLast = 9;
  s.source.stableMarkers = {"a", "b", "c"};
  s.source.neutralFrame = 4;
  s.source.mapEdits = {{"x", 12}};
  const studio::Session back = studio::sessionFromJson(studio::sessionToJson(s, session), session);
  EXPECT_EQ(back.source, s.source);
}

TEST(MapEdit, BackgroundRebuildKeepsTheUiFreeAndQueuesLaterEdits) {
  TempDir tmp;
  studio::StudioOptions o;
  o.persistent = false;
  o.configDir = tmp.path().string();
  studio::StudioApp app(o);
  using Clock = std::chrono::steady_clock;
  const auto wait = [&](auto done) {
    const auto t0 = Clock::now();
    double t = 0;
    while (!done() && Clock::now() - t0 < std::chrono::seconds(120)) {
      app.update(t += 0.05);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  wait([&] { return app.document() != nullptr; });
  ASSERT_NE(app.document(), nullptr);
  app.setViewRects({{0, 0, 800, 600}});
  const studio::Document* d0 = app.document();
  const int a = 2, b = 9;
  const int va = nearbyFreeVertex(*d0, a), vb = nearbyFreeVertex(*d0, b);
  const auto t0 = Clock::now();
  app.remapMarker(a, va);
  app.remapMarker(b, vb);  // while the first rebuild runs: queued
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  EXPECT_LT(ms, 200.0) << "re-mapping returns at once; the rebuild runs on a worker";
  EXPECT_TRUE(app.rebuilding());
  EXPECT_EQ(app.requestedMarkerVertices()[a], va);
  EXPECT_EQ(app.requestedMarkerVertices()[b], vb);
  EXPECT_EQ(app.document(), d0) << "the old document stays on screen meanwhile";
  app.update(1000.0);
  EXPECT_TRUE(app.model().mapEditor.rebuilding);
  wait([&] { return !app.rebuilding(); });
  ASSERT_FALSE(app.rebuilding());
  EXPECT_EQ(app.document()->retargeter->markerVertices()[a], va);
  EXPECT_EQ(app.document()->retargeter->markerVertices()[b], vb);
  EXPECT_EQ(app.mapHistory().size(), 2u);
}
