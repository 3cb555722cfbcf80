// The studio's GL-free building blocks: view state, the window layout, camera maths, mesh data, lazy uploads through
// the renderer interface, picking, embedded shaders, sessions and recent files, plot axes and the frame ruler.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <vector>

#include "app/studio/picking.h"
#include "app/studio/session.h"
#include "core/mesh/polygon_mesh.h"
#include "core/mesh/triangulation.h"
#include "core/util/error.h"
#include "render/camera.h"
#include "render/mesh_data.h"
#include "render/renderer.h"
#include "render/shader_sources.h"
#include "studio_test_support.h"
#include "ui/axis.h"
#include "ui/layout.h"
#include "ui/ui_state.h"

namespace fs = std::filesystem;
using namespace blendmap;
using studio::test::TempDir;

TEST(UiState, ColoringNamesRoundTrip) {
  for (const std::string name : {"poseset", "weight:jawOpen", "error", "flips", "plain"}) {
    ui::Coloring c;
    ASSERT_TRUE(ui::parseColoring(name, c)) << name;
    EXPECT_EQ(ui::coloringName(c), name);
  }
  ui::Coloring c;
  std::string err;
  EXPECT_FALSE(ui::parseColoring("weight:", c, &err));
  EXPECT_FALSE(ui::parseColoring("rainbow", c, &err));
  EXPECT_NE(err.find("poseset"), std::string::npos) << "the error lists what is accepted";
  ui::ViewMode m;
  EXPECT_TRUE(ui::parseViewMode("compare", m));
  EXPECT_EQ(m, ui::ViewMode::Compare);
  EXPECT_FALSE(ui::parseViewMode("both", m, &err));
  EXPECT_EQ(err, "unknown view mode 'both' (use bp, independent or compare)");
  // The old spelling is still read and written the new way.
  EXPECT_TRUE(ui::parseViewMode("baseline", m));
  EXPECT_EQ(ui::viewModeName(m), "independent");
  for (const std::string bad : {"weight", "poseset:jawOpen", "error:x"}) EXPECT_FALSE(ui::parseColoring(bad, c)) << bad;
  EXPECT_FALSE(ui::parseColoring("rainbow", c, &err));
  EXPECT_EQ(err, "unknown colouring 'rainbow' (use poseset, weight:<pose>, error, flips or plain)");
}

TEST(Layout, ViewportsFillTheMiddleBetweenThePanels) {
  for (const float strip : {0.0f, 58.0f})
    for (const auto& [w, h] : {std::pair{1600, 900}, std::pair{1920, 1080}, std::pair{640, 400}}) {
      for (int views : {1, 2}) {
        ui::LayoutOptions o;
        o.metricsStrip = strip;
        const ui::StudioLayout l = ui::computeLayout(w, h, 19.0f, views, o);
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(views) + " views, strip " +
                     std::to_string(strip));
        // Side panels keep their size in a large window and shrink to a share of a small one.
        EXPECT_FLOAT_EQ(l.left, std::min(o.leftWidth, 0.3f * w));
        EXPECT_FLOAT_EQ(l.right, std::min(o.rightWidth, 0.25f * w));
        EXPECT_FLOAT_EQ(l.top + l.middleHeight + l.bottom, static_cast<float>(h));
        ASSERT_EQ(static_cast<int>(l.views.size()), views);
        // The viewports lie between the columns, below the menu and above the bottom panels, side by side with a
        // 2-pixel gap, together spanning the area.
        const render::ViewRect& a = l.area;
        EXPECT_EQ(a.x, static_cast<int>(l.left));
        EXPECT_EQ(a.y, 19);
        EXPECT_LE(a.x + a.width, static_cast<int>(w - l.right) + 1);
        EXPECT_LE(a.y + a.height, static_cast<int>(h - l.bottom) + 1);
        int covered = 0;
        ASSERT_EQ(l.strips.size(), l.views.size());
        for (size_t i = 0; i < l.views.size(); ++i) {
          const render::ViewRect& r = l.views[i];
          // Each viewport sits under its metrics strip, which spans its width: nothing of the metrics over the face.
          const render::ViewRect& s = l.strips[i];
          EXPECT_EQ(s.y, a.y);
          EXPECT_EQ(s.x, r.x);
          EXPECT_EQ(s.width, r.width);
          EXPECT_EQ(s.height, static_cast<int>(strip));
          EXPECT_EQ(r.y, s.y + s.height);
          EXPECT_EQ(r.height, a.height - s.height);
          EXPECT_GT(r.width, 0);
          if (i) {
            EXPECT_EQ(r.x, l.views[i - 1].x + l.views[i - 1].width + 2);
          }
          covered += r.width;
        }
        EXPECT_EQ(l.views.front().x, a.x);
        EXPECT_EQ(l.views.back().x + l.views.back().width, a.x + a.width);
        EXPECT_EQ(covered, a.width - 2 * (views - 1));
      }
    }
}

TEST(Camera, ProjectsTargetToCentreAndRaysInvertProjection) {
  render::OrbitCamera cam;
  cam.frame(Eigen::Vector3f(1, 2, 3), 10.0f);
  Eigen::Vector3f s;
  ASSERT_TRUE(cam.project(Eigen::Vector3f(1, 2, 3), 800, 600, s));
  EXPECT_NEAR(s.x(), 400.0f, 1e-3);
  EXPECT_NEAR(s.y(), 300.0f, 1e-3);
  // Front view looks down -z: a point to the right (+x) projects right of centre, a point above (+y) above it.
  ASSERT_TRUE(cam.project(Eigen::Vector3f(4, 5, 3), 800, 600, s));
  EXPECT_GT(s.x(), 400.0f);
  EXPECT_LT(s.y(), 300.0f);
  const render::Ray r = cam.ray(s.x(), s.y(), 800, 600);
  const Eigen::Vector3f p(4, 5, 3);
  const float t = (p - r.origin).dot(r.direction);
  EXPECT_LT((r.origin + t * r.direction - p).norm(), 1e-3f);
  const float d = cam.distance;
  cam.zoom(1);
  EXPECT_NEAR(cam.distance, 0.9f * d, 1e-4);
  cam.presetSide();
  EXPECT_GT(cam.eye().x(), cam.target.x() + 0.5f * cam.distance) << "side view looks from +x";
  cam.orbit(0, 1e6);
  EXPECT_LT(cam.pitch, 1.56f) << "pitch stays short of the pole";
}

TEST(MeshData, TakesTheMeshModulesTrianglesEdgesAndNormals) {
  // Two quads sharing an edge, in the z = 0 plane, as the studio prepares them (document.cpp).
  const std::vector<int> offsets{0, 4, 8};
  const std::vector<int> indices{0, 1, 4, 3, 1, 2, 5, 4};
  Eigen::MatrixXd neutral(6, 3);
  neutral << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0;
  render::MeshData mesh;
  mesh.triangles = core::triangulatePolygons(neutral, offsets, indices).indices;
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_EQ(core::PolygonMesh(neutral, offsets, indices).edges().size(), 7u) << "the shared edge once, no diagonals";
  mesh.dirty = 0;
  mesh.setPositions(neutral.cast<float>());
  EXPECT_EQ(mesh.dirty, render::kDirtyPositions | render::kDirtyNormals);
  for (int v = 0; v < 6; ++v) EXPECT_NEAR(mesh.normals(v, 2), 1.0f, 1e-5) << v;
}

TEST(Renderer, UploadsAreLazyAndDrivenByDirtyFlags) {
  render::NullRenderer r;
  render::MeshData mesh;
  mesh.triangles = {0, 1, 2};
  mesh.edges = {0, 1, 1, 2, 2, 0};
  render::Points3f p(3, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  mesh.setPositions(p);
  mesh.setColors(render::Points3f::Ones(3, 3));
  render::PointLayer pts;
  pts.positions = p;
  pts.colors = p;
  render::ViewContent c;
  c.mesh = &mesh;
  c.points.push_back(&pts);
  r.drawView({0, 0, 10, 10}, render::OrbitCamera{}, c, {});
  EXPECT_EQ(r.uploadStats().uploads, 7) << "5 mesh fields + 2 point fields the first time";
  r.drawView({0, 0, 10, 10}, render::OrbitCamera{}, c, {});
  EXPECT_EQ(r.uploadStats().uploads, 7) << "nothing changed, nothing uploaded";
  mesh.setColors(render::Points3f::Zero(3, 3));
  r.drawView({0, 0, 10, 10}, render::OrbitCamera{}, c, {});
  EXPECT_EQ(r.uploadStats().uploads, 8) << "a new colouring uploads colours only";
  EXPECT_EQ(mesh.dirty, 0u);
}

TEST(Picking, HitsTheNearestTriangleAndMarker) {
  render::Points3f p(6, 3);
  // Two parallel triangles facing +z, the front one at z = 1.
  p << -1, -1, 0, 1, -1, 0, 0, 1, 0, -1, -1, 1, 1, -1, 1, 0, 1, 1;
  const std::vector<uint32_t> tris{0, 1, 2, 3, 4, 5};
  render::Ray ray{Eigen::Vector3f(0.9f, -0.9f, 10), Eigen::Vector3f(0, 0, -1)};
  const studio::MeshHit hit = studio::pickMesh(p, tris, ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.triangle, 1);
  EXPECT_EQ(hit.vertex, 4) << "the corner nearest the hit point";
  EXPECT_NEAR(hit.distance, 9.0f, 1e-4);
  ray.origin = Eigen::Vector3f(5, 5, 10);
  EXPECT_FALSE(studio::pickMesh(p, tris, ray).hit);

  render::OrbitCamera cam;
  cam.frame(Eigen::Vector3f::Zero(), 2.0f);
  render::Points3f markers(3, 3);
  markers << 0, 0, 0, std::nanf(""), 0, 0, 1, 0, 0;
  Eigen::Vector3f s;
  ASSERT_TRUE(cam.project(markers.row(2).transpose(), 400, 400, s));
  EXPECT_EQ(studio::pickMarker(markers, cam, 400, 400, s.x() + 2, s.y(), 6.0f), 2);
  EXPECT_EQ(studio::pickMarker(markers, cam, 400, 400, 200, 200, 6.0f), 0);
  EXPECT_EQ(studio::pickMarker(markers, cam, 400, 400, 5, 5, 6.0f), -1);
}

TEST(Shaders, AreEmbeddedAtBuildTime) {
  for (const std::string name : {"mesh.vert.glsl", "mesh.frag.glsl", "points.vert.glsl", "points.frag.glsl",
                                 "lines.vert.glsl", "lines.frag.glsl"}) {
    const std::string text = render::shaderSource(name);
    EXPECT_EQ(text.rfind("#version 330 core", 0), 0u) << name;
  }
  EXPECT_THROW(render::shaderSource("missing.glsl"), std::runtime_error);
}

TEST(Session, RoundTripsAndFallsBackToRelativePaths) {
  TempDir tmp;
  const fs::path project = tmp.path() / "project";
  fs::create_directories(project / "rig");
  std::ofstream(project / "take.csv") << "frame,marker,x,y,z\n";
  std::ofstream(project / "map.csv") << "marker,vertex\n";
  studio::Session s;
  s.source.demo = false;
  s.source.rig = (project / "rig").string();
  s.source.take = (project / "take.csv").string();
  s.source.map = (project / "map.csv").string();
  s.params.ks = 0.37;
  s.params.kt = 2.5;
  s.params.bp.maxSweeps = 9;
  s.params.bp.damping = 0.25;
  s.camera.yaw = 0.5f;
  s.camera.distance = 42.0f;
  s.camera.target = Eigen::Vector3f(1, 2, 3);
  s.view.mode = ui::ViewMode::Compare;
  s.view.coloring = ui::Coloring{ui::ColoringKind::Weight, "jawOpen"};
  s.view.layers.errors = false;
  s.playback.frame = 77;
  const std::string file = (project / "s.blendmap.json").string();
  studio::saveSessionFile(s, file);
  studio::Session r = studio::loadSessionFile(file);
  EXPECT_EQ(r.source, s.source);
  EXPECT_DOUBLE_EQ(r.params.ks, 0.37);
  EXPECT_DOUBLE_EQ(r.params.kt, 2.5);
  EXPECT_EQ(r.params.bp.maxSweeps, 9);
  EXPECT_DOUBLE_EQ(r.params.bp.damping, 0.25);
  EXPECT_TRUE(r.hasCamera);
  EXPECT_FLOAT_EQ(r.camera.yaw, 0.5f);
  EXPECT_FLOAT_EQ(r.camera.distance, 42.0f);
  EXPECT_FLOAT_EQ(r.camera.target.z(), 3.0f);
  EXPECT_EQ(r.view.mode, ui::ViewMode::Compare);
  EXPECT_EQ(r.view.coloring, s.view.coloring);
  EXPECT_FALSE(r.view.layers.errors);
  EXPECT_EQ(r.playback.frame, 77);
  EXPECT_TRUE(studio::missingFiles(r.source).empty());

  // The whole project folder moves: the relative paths find the files again.
  const fs::path moved = tmp.path() / "moved";
  fs::rename(project, moved);
  studio::Session m = studio::loadSessionFile((moved / "s.blendmap.json").string());
  EXPECT_EQ(fs::path(m.source.take), moved / "take.csv");
  EXPECT_TRUE(studio::missingFiles(m.source).empty());

  // Only the session moves: the files are reported missing, by kind and path.
  fs::rename(moved / "s.blendmap.json", tmp.path() / "alone.json");
  fs::remove_all(moved);
  studio::Session lost = studio::loadSessionFile((tmp.path() / "alone.json").string());
  const auto missing = studio::missingFiles(lost.source);
  ASSERT_EQ(missing.size(), 3u);
  EXPECT_EQ(missing[0].rfind("rig ", 0), 0u);
  EXPECT_NE(missing[1].find("take.csv"), std::string::npos);
}

TEST(Session, MalformedFilesAreErrorsNamingTheFile) {
  TempDir tmp;
  const std::string bad = (tmp.path() / "bad.json").string();
  std::ofstream(bad) << "{\"format\": \"something else\"}";
  try {
    studio::loadSessionFile(bad);
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a blendmap-studio session"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "{\"format\": \"blendmap-studio session\", \"view\": {\"coloring\": \"rainbow\"}}";
  EXPECT_THROW(studio::loadSessionFile(bad), core::Error);
  std::ofstream(bad) << "{ not json";
  EXPECT_THROW(studio::loadSessionFile(bad), core::Error);
  EXPECT_THROW(studio::loadSessionFile((tmp.path() / "absent.json").string()), core::Error);
}

TEST(RecentFiles, MostRecentFirstWithoutDuplicatesAndPersisted) {
  TempDir tmp;
  const std::string file = (tmp.path() / "cfg" / "recent.json").string();
  {
    studio::RecentFiles r(file, 3);
    r.add("/a");
    r.add("/b");
    r.add("/a");
    r.add("/c");
    r.add("/d");
    EXPECT_EQ(r.list(), (std::vector<std::string>{"/d", "/c", "/a"}));
    r.save();
  }
  studio::RecentFiles again(file, 3);
  EXPECT_EQ(again.list(), (std::vector<std::string>{"/d", "/c", "/a"}));
}

TEST(Axis, TicksAreNiceStepsInsideTheRangeAndCoverIt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> mag(-6, 4), off(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const double width = std::pow(10.0, mag(rng)), lo = off(rng) * width * 3, hi = lo + width;
    const std::vector<double> t = ui::niceTicks(lo, hi, 5);
    const double step = ui::niceStep(lo, hi, 5);
    ASSERT_GE(t.size(), 2u) << lo << " " << hi;
    EXPECT_LE(t.size(), 6u);
    const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::fabs(mant - 1) < 1e-6 || std::fabs(mant - 2) < 1e-6 || std::fabs(mant - 5) < 1e-6) << step;
    for (size_t k = 0; k < t.size(); ++k) {
      EXPECT_GE(t[k], lo - 1e-9 * width);
      EXPECT_LE(t[k], hi + 1e-9 * width);
      if (k) {
        EXPECT_NEAR(t[k] - t[k - 1], step, 1e-9 * step);
      }
    }
    EXPECT_LE(t.front() - lo, step * (1 + 1e-9)) << "no gap wider than a step at either end";
    EXPECT_LE(hi - t.back(), step * (1 + 1e-9));
  }
  EXPECT_TRUE(ui::niceTicks(1, 1).empty());
  EXPECT_TRUE(ui::niceTicks(0, NAN).empty());
  const std::vector<double> unit = ui::niceTicks(0, 1, 5);
  ASSERT_EQ(unit.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(unit[k], 0.2 * k, 1e-12);
  EXPECT_EQ(ui::tickLabel(0.4, 0.2), "0.4");
  EXPECT_EQ(ui::tickLabel(0.05, 0.05), "0.05");
  EXPECT_EQ(ui::tickLabel(120, 20), "120");
}

TEST(Axis, FittedRangesHoldTheDataAndEndOnTicks) {
  const std::vector<float> low{0.01f, 0.03f, NAN, 0.12f, 0.07f};
  ui::AxisRange r = ui::fitRange({&low}, true);
  EXPECT_EQ(r.lo, 0.0);
  EXPECT_GE(r.hi, 0.12);
  EXPECT_LE(r.hi, 0.2) << "weights up to 0.12 are not drawn on 0..1 (the lines would hug the bottom)";
  const std::vector<float> wide{-3.5f, 17.2f};
  r = ui::fitRange({&low, &wide});
  EXPECT_LE(r.lo, -3.5);
  EXPECT_GE(r.hi, 17.2);
  const double step = ui::niceStep(r.lo, r.hi);
  EXPECT_NEAR(std::remainder(r.lo, step), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(r.hi, step), 0.0, 1e-9);
  EXPECT_LT(r.hi - r.lo, 2 * (17.2 + 3.5)) << "not much wider than the data";
  const std::vector<float> flat{0.5f, 0.5f}, none{NAN};
  r = ui::fitRange({&flat});
  EXPECT_LT(r.lo, 0.5);
  EXPECT_GT(r.hi, 0.5);
  r = ui::fitRange({&none});
  EXPECT_EQ(r.lo, 0.0);
  EXPECT_EQ(r.hi, 1.0);
}

TEST(Axis, TheFrameRulerMapsFramesToCellCentresAndBack) {
  const ui::FrameAxis a{100.0f, 700.0f, 350};
  for (int f = 0; f < 350; ++f) {
    EXPECT_EQ(a.frameAt(a.x(f)), f);
    EXPECT_GT(a.x(f), 100.0f);
    EXPECT_LT(a.x(f), 800.0f);
  }
  EXPECT_EQ(a.frameAt(0.0f), 0);
  EXPECT_EQ(a.frameAt(5000.0f), 349);
  EXPECT_NEAR(a.x(0) - 100.0f, 800.0f - a.x(349), 1e-3) << "symmetric: the playhead at the cell centre";
}
