// The real blendmap-studio window, rendered by Mesa under `xvfb-run -a`, asserted on pixels: the screenshot is not
// blank, markers are drawn where the app says they project, BP's pose-set colouring shows fewer distinct colours over
// the face than the baseline's on the (noisy) embedded default, and the failure modes exit cleanly with a message.
// Skips only when xvfb-run is missing (scripts/install-deps.sh installs it, so CI always runs these).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <stb_image.h>

#include "core/util/json.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string output;
};

Result run(const std::string& command) {
  Result r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool haveXvfb() {
  return std::string(BLENDMAP_XVFB_RUN).find("NOTFOUND") == std::string::npos && fs::exists(BLENDMAP_XVFB_RUN);
}

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> px;  // RGB
  const unsigned char* at(int x, int y) const { return &px[(static_cast<size_t>(y) * w + x) * 3]; }
};

Image loadPng(const std::string& path) {
  Image img;
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), &img.w, &img.h, &n, 3);
  if (data) {
    img.px.assign(data, data + static_cast<size_t>(img.w) * img.h * 3);
    stbi_image_free(data);
  }
  return img;
}

class StudioGui : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps.sh installs it)";
    dir_ = fs::temp_directory_path() / ("blendmap-studio-gui-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_, ec);
  }
  /// Runs the studio under xvfb-run with a screenshot; returns the exit code and output.
  Result shoot(const std::string& name, const std::string& args) {
    const std::string png = (dir_ / name).string();
    return run(std::string(BLENDMAP_XVFB_RUN) + " -a -s '-screen 0 1920x1080x24' " + BLENDMAP_STUDIO +
               " --screenshot " + png + " --size 1280x800 --timeout 300 --config-dir " + (dir_ / "cfg").string() + " " +
               args);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

blendmap::core::Json sidecar(const std::string& png) {
  return blendmap::core::Json::parseFile(png + ".json");
}

/// Distinct colours inside a rectangle that cover at least `minPixels` pixels, excluding `ignore`.
int distinctColours(const Image& img, const blendmap::core::Json& rect, int minPixels,
                    const std::set<std::tuple<int, int, int>>& ignore) {
  const auto& r = rect.asArray();
  const int x0 = static_cast<int>(r[0].asNumber()), y0 = static_cast<int>(r[1].asNumber());
  const int w = static_cast<int>(r[2].asNumber()), h = static_cast<int>(r[3].asNumber());
  std::map<std::tuple<int, int, int>, int> count;
  for (int y = y0; y < y0 + h && y < img.h; ++y)
    for (int x = x0; x < x0 + w && x < img.w; ++x) {
      const unsigned char* p = img.at(x, y);
      count[{p[0], p[1], p[2]}]++;
    }
  int n = 0;
  for (const auto& [c, k] : count)
    if (k >= minPixels && !ignore.count(c)) ++n;
  return n;
}

}  // namespace

TEST_F(StudioGui, ScreenshotOfTheEmbeddedDefaultIsNotBlank) {
  const Result r = shoot("default.png", "--frame 200");
  ASSERT_EQ(r.code, 0) << r.output;
  const Image img = loadPng(path("default.png"));
  ASSERT_EQ(img.w, 1280);
  ASSERT_EQ(img.h, 800);
  std::set<std::tuple<int, int, int>> colours;
  double sum = 0, sq = 0;
  for (int y = 0; y < img.h; y += 2)
    for (int x = 0; x < img.w; x += 2) {
      const unsigned char* p = img.at(x, y);
      colours.insert({p[0], p[1], p[2]});
      const double l = 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
      sum += l;
      sq += l * l;
    }
  const double n = (img.w / 2.0) * (img.h / 2.0);
  const double sd = std::sqrt(sq / n - (sum / n) * (sum / n));
  EXPECT_GT(colours.size(), 200u) << "a face, panels and text, not a flat fill";
  EXPECT_GT(sd, 15.0);
  // The viewport itself holds the shaded face: many more colours than its flat background.
  const auto info = sidecar(path("default.png"));
  const auto& view = info.find("views")->asArray().at(0);
  EXPECT_GT(distinctColours(img, *view.find("rect"), 1, {}), 500);
  EXPECT_NE(info.stringOr("gl", "").find("OpenGL"), std::string::npos);
}

TEST_F(StudioGui, MarkersAreDrawnWhereTheyProject) {
  auto whiteNear = [](const Image& img, double x, double y) {
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const int px = static_cast<int>(x) + dx, py = static_cast<int>(y) + dy;
        if (px < 0 || py < 0 || px >= img.w || py >= img.h) continue;
        const unsigned char* p = img.at(px, py);
        if (p[0] >= 235 && p[1] >= 235 && p[2] >= 235) return true;
      }
    return false;
  };
  const Result on = shoot("markers.png", "--frame 120 --unlit --hide errors,reconstructed,metrics");
  ASSERT_EQ(on.code, 0) << on.output;
  const Result off = shoot("nomarkers.png", "--frame 120 --unlit --hide markers,metrics");
  ASSERT_EQ(off.code, 0) << off.output;
  const Image withMarkers = loadPng(path("markers.png")), without = loadPng(path("nomarkers.png"));
  const blendmap::core::Json info = sidecar(path("markers.png"));
  const auto& markers = *info.find("views")->asArray().at(0).find("markers");
  ASSERT_GT(markers.size(), 30u) << "most of the 48 markers face the front camera";
  int hits = 0, falseHits = 0;
  for (const auto& m : markers.asArray()) {
    const double x = m.asArray()[0].asNumber(), y = m.asArray()[1].asNumber();
    hits += whiteNear(withMarkers, x, y);
    falseHits += whiteNear(without, x, y);
  }
  EXPECT_GE(hits, static_cast<int>(0.9 * markers.size())) << hits << " of " << markers.size() << " markers found";
  EXPECT_LE(falseHits, static_cast<int>(0.1 * markers.size())) << "with markers hidden the spots are not white";
}

TEST_F(StudioGui, CompareViewShowsFewerPoseSetColoursForBpThanForTheBaseline) {
  const Result r = shoot("compare.png", "--view compare --coloring poseset --unlit --hide markers,metrics --frame 400");
  ASSERT_EQ(r.code, 0) << r.output;
  const Image img = loadPng(path("compare.png"));
  const auto info = sidecar(path("compare.png"));
  const auto& views = info.find("views")->asArray();
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].stringOr("solver", ""), "bp");
  EXPECT_EQ(views[1].stringOr("solver", ""), "independent");
  // Unlit categorical colouring: every face pixel is exactly a palette colour. Skin grey and the background are
  // not pose sets; small specks (edge pixels, a set owning a few vertices) are not counted.
  const std::set<std::tuple<int, int, int>> ignore{{189, 184, 179}, {41, 43, 51}};
  const int bp = distinctColours(img, *views[0].find("rect"), 40, ignore);
  const int base = distinctColours(img, *views[1].find("rect"), 40, ignore);
  EXPECT_GE(bp, 1);
  EXPECT_LT(bp, base) << "BP " << bp << " pose-set colours, baseline " << base;
  // The colours counted are the legend's: each view's legend names its sets.
  EXPECT_LT(views[0].find("legend")->size(), views[1].find("legend")->size());
}

TEST_F(StudioGui, MapModeHighlightsTheSelectedMarkerAndTheCorrection) {
  // Re-map one marker of the embedded default (M036, beside the mouth) to a face vertex 1 cm away,
  // select it, and look for the overlay's colours where the app says they project.
  const Result r = shoot("map.png", "--frame 0 --unlit --hide errors,metrics --select-marker M036 --remap M036:1637");
  ASSERT_EQ(r.code, 0) << r.output;
  const Image img = loadPng(path("map.png"));
  const auto info = sidecar(path("map.png"));
  const auto* map = info.find("views")->asArray().at(0).find("map");
  ASSERT_NE(map, nullptr) << "the sidecar describes the map overlay";
  EXPECT_EQ(map->stringOr("selected", ""), "M036");
  EXPECT_EQ(map->stringOr("edited", ""), "M036");
  auto near = [&](const char* key, int r0, int g0, int b0, int radius) {
    const auto* p = map->find(key);
    if (!p) return false;
    const int x = static_cast<int>(p->asArray()[0].asNumber()), y = static_cast<int>(p->asArray()[1].asNumber());
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        if (x + dx < 0 || y + dy < 0 || x + dx >= img.w || y + dy >= img.h) continue;
        const unsigned char* c = img.at(x + dx, y + dy);
        if (std::abs(c[0] - r0) < 12 && std::abs(c[1] - g0) < 12 && std::abs(c[2] - b0) < 12) return true;
      }
    return false;
  };
  EXPECT_TRUE(near("selected_target", 255, 217, 26, 9)) << "a yellow halo around the selected marker";
  EXPECT_TRUE(near("old_vertex", 255, 82, 46, 3)) << "a red disc on the old vertex";
  EXPECT_TRUE(near("new_vertex", 51, 255, 89, 3)) << "a green disc on the new vertex";
}

TEST_F(StudioGui, NoDisplayGivesAClearMessageNotACrash) {
  const Result r =
      run(std::string("env -u DISPLAY -u WAYLAND_DISPLAY ") + BLENDMAP_STUDIO + " --screenshot " + path("none.png"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("no display available"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("blendmap"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("none.png")));
}

TEST_F(StudioGui, MissingFilesAndMovedSessionsExitWithAMessage) {
  Result r = shoot("missing.png", "--rig /nonexistent/rig --take /nonexistent/take.csv");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/rig"), std::string::npos) << r.output;
  const std::string session = path("moved.json");
  std::ofstream(session) << R"({"format": "blendmap-studio session", "version": 1,
    "document": {"demo": false, "rig": "/nonexistent/ict", "take": "/nonexistent/take.csv"}})";
  r = shoot("moved.png", "--session " + session);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("not there"), std::string::npos) << r.output;
  r = run(std::string(BLENDMAP_STUDIO) + " --coloring rainbow");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("poseset"), std::string::npos) << r.output;
}

TEST_F(StudioGui, ASetHasTheSameColourInTwoRunsAndBothPanesAndIsOnScreenInIt) {
  std::map<std::string, std::vector<int>> colourOf;
  for (const char* name : {"run1.png", "run2.png"}) {
    const Result r = shoot(name, "--view compare --coloring poseset --unlit --hide markers,metrics --frame 300");
    ASSERT_EQ(r.code, 0) << r.output;
    const Image img = loadPng(path(name));
    const auto info = sidecar(path(name));
    const auto& views = info.find("views")->asArray();
    ASSERT_EQ(views.size(), 2u);
    for (const auto& v : views) {
      const auto& rect = v.find("rect")->asArray();
      std::set<std::tuple<int, int, int>> onScreen;
      for (int y = int(rect[1].asNumber()); y < int(rect[1].asNumber() + rect[3].asNumber()); ++y)
        for (int x = int(rect[0].asNumber()); x < int(rect[0].asNumber() + rect[2].asNumber()); ++x) {
          const unsigned char* p = img.at(x, y);
          onScreen.insert({p[0], p[1], p[2]});
        }
      for (const auto& e : v.find("legend")->asArray()) {
        const std::string poses = e.stringOr("poses", "");
        std::vector<int> c;
        for (const auto& x : e.find("color")->asArray()) c.push_back(static_cast<int>(x.asNumber()));
        auto [it, fresh] = colourOf.emplace(poses, c);
        EXPECT_EQ(it->second, c) << poses << " in " << name << " (" << v.stringOr("solver", "") << ")";
        if (e.find("coverage")->asNumber() > 0.02) {
          EXPECT_TRUE(onScreen.count({c[0], c[1], c[2]})) << poses << ": its legend colour is drawn on the face";
        }
      }
    }
  }
  // Distinct sets on screen together have distinct colours.
  std::set<std::vector<int>> colours;
  for (const auto& [poses, c] : colourOf) colours.insert(c);
  EXPECT_EQ(colours.size(), colourOf.size());
}

TEST_F(StudioGui, FlipsColouringHasAKeyThatCountsTheFlips) {
  const Result r = shoot("flips.png", "--view compare --coloring flips --frame 300");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto info = sidecar(path("flips.png"));
  const auto& views = info.find("views")->asArray();
  ASSERT_EQ(views.size(), 2u);
  for (const auto& v : views) {
    const auto& key = v.find("key")->asArray();
    ASSERT_EQ(key.size(), 3u) << "changed, kept, skin";
    EXPECT_EQ(static_cast<int>(key[0].find("features")->asNumber()),
              static_cast<int>(v.find("frame_flips")->asNumber()));
    EXPECT_GT(key[0].find("features")->asNumber() + key[1].find("features")->asNumber(), 0);
  }
}

TEST_F(StudioGui, TheFrameSlidersGrabIsOverThePlayheadAndTheFinishedBarIsNotAmber) {
  const Result r = shoot("timeline.png", "--frame 420");
  ASSERT_EQ(r.code, 0) << r.output;
  const Image img = loadPng(path("timeline.png"));
  auto is = [&](int x, int y, int R, int G, int B) {
    const unsigned char* p = img.at(x, y);
    return std::abs(p[0] - R) <= 2 && std::abs(p[1] - G) <= 2 && std::abs(p[2] - B) <= 2;
  };
  // The solve-state strip: rows mostly solved green with a white playhead; the slider's grab (ImGui's dark-style
  // SliderGrab blue) in the rows above it.
  int stripY = -1, playheadX = -1;
  for (int y = img.h - 1; y > img.h / 2 && stripY < 0; --y) {
    int green = 0, white = -1;
    for (int x = 0; x < img.w / 2; ++x) {
      green += is(x, y, 60, 170, 90);
      if (is(x, y, 255, 255, 255)) white = x;
    }
    if (green > img.w / 4 && white >= 0) stripY = y, playheadX = white;
  }
  ASSERT_GE(stripY, 0) << "no solve-state strip found";
  int grabX0 = -1, grabX1 = -1;
  for (int y = stripY - 8; y > stripY - 60 && grabX0 < 0; --y)
    for (int x = 0; x < img.w / 2; ++x)
      if (is(x, y, 61, 133, 224)) {
        if (grabX0 < 0) grabX0 = x;
        grabX1 = x;
      }
  ASSERT_GE(grabX0, 0) << "no slider grab found above the strip";
  EXPECT_NEAR(0.5 * (grabX0 + grabX1), playheadX - 0.5, 2.0)
      << "grab " << grabX0 << ".." << grabX1 << ", playhead " << playheadX;
  // Everything is solved: no amber ("in progress") anywhere in the timeline.
  int amber = 0;
  for (int y = stripY - 60; y < img.h; ++y)
    for (int x = 0; x < img.w / 2; ++x) amber += is(x, y, 235, 175, 40) || is(x, y, 230, 179, 0);
  EXPECT_EQ(amber, 0);
}

TEST_F(StudioGui, MetricsNeverCoverTheFace) {
  for (const char* size : {"1280x720", "1600x900", "1920x1080"}) {
    const std::string name = std::string("metrics-") + size + ".png";
    const Result r = run(std::string(BLENDMAP_XVFB_RUN) + " -a -s '-screen 0 1920x1080x24' " + BLENDMAP_STUDIO +
                         " --screenshot " + path(name) + " --size " + size + " --timeout 300 --config-dir " +
                         (dir_ / "cfg").string() + " --view compare --frame 300");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto info = sidecar(path(name));
    const auto& views = info.find("views")->asArray();
    ASSERT_EQ(views.size(), 2u) << size;
    for (const auto& v : views) {
      ASSERT_TRUE(v.find("metrics") && v.find("face_box")) << size;
      const auto& m = v.find("metrics")->asArray();
      const auto& f = v.find("face_box")->asArray();
      const double mx = m[0].asNumber(), my = m[1].asNumber(), mw = m[2].asNumber(), mh = m[3].asNumber();
      const double fx = f[0].asNumber(), fy = f[1].asNumber(), fw = f[2].asNumber(), fh = f[3].asNumber();
      EXPECT_GT(mh, 0) << size;
      EXPECT_GT(fw * fh, 1000) << size << ": the face is on screen";
      const bool apart = mx + mw <= fx || fx + fw <= mx || my + mh <= fy || fy + fh <= my;
      EXPECT_TRUE(apart) << size << " " << v.stringOr("solver", "") << ": metrics [" << mx << "," << my << " " << mw
                         << "x" << mh << "] over the face [" << fx << "," << fy << " " << fw << "x" << fh << "]";
    }
  }
}
