// The Maya ASCII take reader: hand-written scene snippets (wrapped key lists, several markers, connections versus
// the naming convention, gaps, differing key times, static axes, units) with values worked out by hand, malformed
// and truncated files that must fail naming the line, and the real AnimFace scenes from ../shared/data.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/formats/take_formats.h"
#include "core/formats/take_io.h"
#include "core/formats/take_maya.h"
#include "core/util/error.h"
#include "support/maya_scenes.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

using test::TempDir;

using test::errorOf;

const std::string kHeader = test::kMayaSceneHeader;

TEST(TakeMaya, ASetAttrOfANodeWithoutAnAttributeIsIgnored) {
  // Found by fuzz_take_maya: `setAttr "Nose" ...` (a plug without ".attr") threw std::out_of_range.
  TempDir dir("maya-test");
  std::string text = test::twoMarkerMayaScene();
  const std::string end = "// End of hand.ma\n";
  text.insert(text.find(end), "setAttr \"Nose\" 1;\nsetAttr \"Nose_translateX\" -k on;\n");
  MayaTakeInfo info;
  const Take t = readTakeMaya(dir.write("hand.ma", text), {}, info);
  EXPECT_EQ(t.numMarkers(), 2);
  EXPECT_EQ(t.numFrames(), 4);
}

TEST(TakeMaya, TwoMarkersWrappedKeyLists) {
  TempDir dir("maya-test");
  const std::string path = dir.write("hand.ma", test::twoMarkerMayaScene());
  MayaTakeInfo info;
  Take t = readTakeMaya(path, {}, info);
  ASSERT_EQ(t.numMarkers(), 2);
  EXPECT_EQ(t.markerNames[0], "Nose");  // creation order, cameras excluded
  EXPECT_EQ(t.markerNames[1], "Chin");
  ASSERT_EQ(t.numFrames(), 4);
  EXPECT_DOUBLE_EQ(t.fps, 60.0);  // 24 film frames per second / 0.4 per key
  for (int f = 0; f < 4; ++f) EXPECT_EQ(t.frameNumbers[f], f);
  EXPECT_DOUBLE_EQ(info.keyStep, 0.4);
  EXPECT_EQ(info.linearUnit, "centimeter");
  EXPECT_DOUBLE_EQ(info.metresPerUnit, 0.01);
  EXPECT_EQ(info.timeUnit, "film");
  EXPECT_TRUE(info.resampledMarkers.empty());
  EXPECT_DOUBLE_EQ(t.missingFraction(), 0.0);
  const double nose[4][3] = {{1.5, 10, -2}, {1.25, 11, -2}, {1, 12, -2}, {0.75, 13, -0.25}};
  const double chin[4][3] = {{0, 5, 7}, {0.1, 5, 6}, {0.2, 5, 5}, {0.3, 5, 4}};
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(t.positions[f](0, k), nose[f][k]) << "frame " << f << " axis " << k;
      EXPECT_DOUBLE_EQ(t.positions[f](1, k), chin[f][k]) << "frame " << f << " axis " << k;
    }
}

TEST(TakeMaya, LoadTakePicksTheReaderByExtensionOrHeader) {
  TempDir dir("maya-test");
  const std::string ma = dir.write("hand.ma", test::twoMarkerMayaScene());
  const std::string other = dir.write("hand.scene", test::twoMarkerMayaScene());
  EXPECT_EQ(loadTake(ma).numMarkers(), 2);
  EXPECT_EQ(loadTake(other).numMarkers(), 2);
  const TakeReader* r = findTakeReader(other);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->name.rfind("Maya", 0), 0u);
  EXPECT_NE(takeFormatList().find("Maya"), std::string::npos);
}

// No connectAttr at all: the <transform>_translateX naming convention assigns the curves. Time unit ntsc (30 fps)
// with one key per frame starting at frame 10: 30 fps, frame numbers 10, 11, 12. Z has no curve and takes the
// transform's static translate. Millimetres are reported.
TEST(TakeMaya, NamingConventionStaticAxisAndUnits) {
  TempDir dir("maya-test");
  const std::string text =
      "//Maya ASCII 2020 scene\n"
      "currentUnit -l millimeter -a degree -t ntsc;\n"
      "createNode transform -n \"dot\";\n"
      "\tsetAttr \".t\" -type \"double3\" 100 200 300 ;\n"
      "createNode animCurveTL -n \"dot_translateX\";\n"
      "\tsetAttr -s 3 \".ktv[0:2]\"  10 1 11 2 12 3;\n"
      "createNode animCurveTL -n \"dot_translateY1\";\n"  // numeric suffix, as Maya names duplicates
      "\tsetAttr -s 3 \".ktv\";\n"
      "\tsetAttr \".ktv[0:2]\"  10 -1 11 -2 12 -3;\n";
  MayaTakeInfo info;
  Take t = readTakeMaya(dir.write("n.ma", text), {}, info);
  ASSERT_EQ(t.numMarkers(), 1);
  EXPECT_EQ(t.markerNames[0], "dot");
  EXPECT_DOUBLE_EQ(t.fps, 30.0);
  ASSERT_EQ(t.numFrames(), 3);
  EXPECT_EQ(t.frameNumbers[0], 10);
  EXPECT_EQ(t.frameNumbers[2], 12);
  EXPECT_EQ(info.linearUnit, "millimeter");
  EXPECT_DOUBLE_EQ(info.metresPerUnit, 0.001);
  EXPECT_DOUBLE_EQ(info.timeUnitFps, 30.0);
  for (int f = 0; f < 3; ++f) {
    EXPECT_DOUBLE_EQ(t.positions[f](0, 0), f + 1.0);
    EXPECT_DOUBLE_EQ(t.positions[f](0, 1), -(f + 1.0));
    EXPECT_DOUBLE_EQ(t.positions[f](0, 2), 300.0);
  }
}

// The connection wins over the name: "A_translateX" drives B.tx, so A is not a marker at all.
TEST(TakeMaya, ConnectionsWinOverNames) {
  TempDir dir("maya-test");
  const std::string text = std::string(kHeader) +
                           "createNode transform -n \"A\";\n"
                           "createNode transform -n \"B\";\n"
                           "createNode animCurveTL -n \"A_translateX\";\n"
                           "\tsetAttr \".ktv[0:1]\" 0 4 1 5;\n"
                           "connectAttr \"A_translateX.output\" \"B.translateX\";\n";
  Take t = readTakeMaya(dir.write("c.ma", text));
  ASSERT_EQ(t.numMarkers(), 1);
  EXPECT_EQ(t.markerNames[0], "B");
  EXPECT_DOUBLE_EQ(t.fps, 24.0);  // one key per film frame
  EXPECT_DOUBLE_EQ(t.positions[1](0, 0), 5.0);
  EXPECT_DOUBLE_EQ(t.positions[1](0, 1), 0.0);
}

// Keys every film frame. Marker "g" has no key at all at frame 2 (a gap): missing there. Marker "r" has X keyed at
// 0,1,2,3 but Y only at 0 and 3 and Z at 0, 1.5, 3: it is resampled by linear interpolation.
//   Y: 0 -> 0, 3 -> 30: frames 1, 2 give 10, 20.   Z: 0 -> 0, 1.5 -> 3, 3 -> 0: frame 1 = 2, frame 2 = 2.
TEST(TakeMaya, GapsAreMissingAndDifferingKeysAreResampled) {
  TempDir dir("maya-test");
  const std::string text = std::string(kHeader) +
                           "createNode transform -n \"g\";\n"
                           "createNode transform -n \"r\";\n"
                           "createNode animCurveTL -n \"g_translateX\";\n"
                           "\tsetAttr \".ktv[0:2]\" 0 1 1 2 3 4;\n"
                           "createNode animCurveTL -n \"g_translateY\";\n"
                           "\tsetAttr \".ktv[0:2]\" 0 1 1 2 3 4;\n"
                           "createNode animCurveTL -n \"g_translateZ\";\n"
                           "\tsetAttr \".ktv[0:2]\" 0 1 1 2 3 4;\n"
                           "createNode animCurveTL -n \"r_translateX\";\n"
                           "\tsetAttr \".ktv[0:3]\" 0 0 1 1 2 2 3 3;\n"
                           "createNode animCurveTL -n \"r_translateY\";\n"
                           "\tsetAttr \".ktv[0:1]\" 0 0 3 30;\n"
                           "createNode animCurveTL -n \"r_translateZ\";\n"
                           "\tsetAttr \".ktv[0:2]\" 0 0 1.5 3 3 0;\n";
  MayaTakeInfo info;
  Take t = readTakeMaya(dir.write("g.ma", text), {}, info);
  ASSERT_EQ(t.numFrames(), 4);
  EXPECT_DOUBLE_EQ(t.fps, 24.0);
  const int g = t.markerIndex("g"), r = t.markerIndex("r");
  EXPECT_TRUE(t.present(0, g));
  EXPECT_TRUE(t.present(1, g));
  EXPECT_FALSE(t.present(2, g));
  EXPECT_TRUE(t.present(3, g));
  EXPECT_DOUBLE_EQ(t.positions[3](g, 2), 4.0);
  ASSERT_EQ(info.resampledMarkers.size(), 1u);
  EXPECT_EQ(info.resampledMarkers[0], "r");
  const double expect[4][3] = {{0, 0, 0}, {1, 10, 2}, {2, 20, 2}, {3, 30, 0}};
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(t.positions[f](r, k), expect[f][k], 1e-12) << f << " " << k;
}

// A marker only keyed late starts with missing samples; frame numbers follow the key times.
TEST(TakeMaya, MarkersWithDifferentRangesLeaveMissingSamples) {
  TempDir dir("maya-test");
  const std::string text = std::string(kHeader) +
                           "createNode transform -n \"early\";\n"
                           "createNode transform -n \"late\";\n"
                           "createNode animCurveTL -n \"early_translateX\";\n"
                           "\tsetAttr \".ktv[0:2]\" 2 1 3 1 4 1;\n"
                           "createNode animCurveTL -n \"late_translateX\";\n"
                           "\tsetAttr \".ktv[0:1]\" 4 9 5 9;\n";
  Take t = readTakeMaya(dir.write("r.ma", text));
  ASSERT_EQ(t.numFrames(), 4);
  EXPECT_EQ(t.frameNumbers[0], 2);
  EXPECT_EQ(t.frameNumbers[3], 5);
  EXPECT_FALSE(t.present(0, 1));
  EXPECT_TRUE(t.present(2, 1));
  EXPECT_FALSE(t.present(3, 0));
  EXPECT_DOUBLE_EQ(t.missingFraction(), 3.0 / 8.0);
}

// --- Malformed files: each names the file and the line.

std::string cutAfter(const std::string& text, const std::string& needle) {
  const size_t k = text.find(needle);
  EXPECT_NE(k, std::string::npos) << needle;
  return text.substr(0, k + needle.size());
}

TEST(TakeMaya, TruncatedInsideAKeyListNamesTheLine) {
  TempDir dir("maya-test");
  // Cut in the middle of Nose_translateY's second .ktv statement (which starts on line 27 of the scene).
  const std::string text = cutAfter(test::twoMarkerMayaScene(), ".ktv[2:3]\" 0.8 12\n");
  const std::string path = dir.write("cut.ma", text);
  int line = 1;
  for (char c : text.substr(0, text.find("setAttr \".ktv[2:3]\""))) line += c == '\n';
  const std::string msg = errorOf([&] { readTakeMaya(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(TakeMaya, TruncatedBetweenStatementsIsCaughtByTheKeyCount) {
  TempDir dir("maya-test");
  // The file ends right after Nose_translateY's first half of keys: 2 of the 4 declared keys.
  const std::string text = cutAfter(test::twoMarkerMayaScene(), "0 10 0.4 11;\n");
  const std::string path = dir.write("cut.ma", text);
  int line = 1;
  const size_t decl = text.find("setAttr -s 4", text.find("Nose_translateY"));
  for (char c : text.substr(0, decl)) line += c == '\n';
  const std::string msg = errorOf([&] { readTakeMaya(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("declares 4 keys but 2"), std::string::npos) << msg;
}

TEST(TakeMaya, TruncatedInsideAStringNamesTheLine) {
  TempDir dir("maya-test");
  const std::string text = cutAfter(test::twoMarkerMayaScene(), "\"// a; script;");
  const std::string path = dir.write("cut.ma", text);
  int line = 1;
  for (char c : text.substr(0, text.rfind('"'))) line += c == '\n';
  const std::string msg = errorOf([&] { readTakeMaya(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(line) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not closed"), std::string::npos) << msg;
}

struct BadCase {
  const char* what;
  std::string body;  // appended to kHeader (5 lines)
  int line;          // expected line, 0 for "no line"
  const char* needle;
};

TEST(TakeMaya, MalformedScenesFailWithFileAndLine) {
  TempDir dir("maya-test");
  const std::string curve = "createNode transform -n \"m\";\ncreateNode animCurveTL -n \"m_translateX\";\n";  // 6, 7
  const std::vector<BadCase> cases = {
      {"bad number", curve + "\tsetAttr \".ktv[0:1]\" 0 1\n 1 x2;\n", 9, "'x2' is not a number"},
      {"odd pair count", curve + "\tsetAttr \".ktv[0:1]\" 0 1 1;\n", 8, "needs 4 numbers"},
      {"too many values", curve + "\tsetAttr \".ktv[0:0]\" 0 1 1 2;\n", 8, "needs 2 numbers"},
      {"bad index", curve + "\tsetAttr \".ktv[3:1]\" 0 1;\n", 8, "malformed key index"},
      {"times not increasing", curve + "\tsetAttr \".ktv[0:2]\" 0 1 2 1 1 1;\n", 7, "must increase"},
      {"missing key", curve + "\tsetAttr \".ktv[1:1]\" 0 1;\n", 7, "key 0 is never given"},
      {"more keys than declared", curve + "\tsetAttr -s 1 \".ktv[0:1]\" 0 1 1 1;\n", 8, "declares 1 keys but 2"},
      {"unknown time unit", "currentUnit -t fortnight;\n" + curve, 6, "unknown time unit 'fortnight'"},
      {"two curves on one axis",
       curve + "\tsetAttr \".ktv[0:0]\" 0 1;\ncreateNode animCurveTL -n \"other\";\n\tsetAttr \".ktv[0:0]\" 0 1;\n"
               "connectAttr \"m_translateX.o\" \"m.tx\";\nconnectAttr \"other.o\" \"m.tx\";\n",
       12, "two curves drive 'm.tx'"},
      {"no markers", "createNode transform -n \"m\";\n", 0, "no animated marker"},
  };
  for (const auto& c : cases) {
    const std::string path = dir.write("bad.ma", std::string(kHeader) + c.body);
    const std::string msg = errorOf([&] { readTakeMaya(path); });
    ASSERT_FALSE(msg.empty()) << c.what << ": no error";
    const std::string where = c.line > 0 ? path + ":" + std::to_string(c.line) + ":" : path + ":";
    EXPECT_EQ(msg.rfind(where, 0), 0u) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.needle), std::string::npos) << c.what << ": " << msg;
  }
}

TEST(TakeMaya, NotMayaAsciiOrEmpty) {
  TempDir dir("maya-test");
  const std::string binary = dir.write("scene.ma", std::string("FOR4\0\0\0\x20Maya", 12));
  const std::string msg = errorOf([&] { readTakeMaya(binary); });
  EXPECT_EQ(msg.rfind(binary + ":1:", 0), 0u) << msg;
  EXPECT_NE(msg.find("Maya ASCII"), std::string::npos) << msg;
  const std::string empty = dir.write("empty.ma", "");
  EXPECT_EQ(errorOf([&] { readTakeMaya(empty); }).rfind(empty + ":1:", 0), 0u);
  EXPECT_NE(errorOf([&] { readTakeMaya(dir.str("absent.ma")); }).find("not found"), std::string::npos);
}

TEST(TakeMaya, TimeAndLinearUnitTables) {
  double v = 0;
  EXPECT_TRUE(mayaTimeUnitFps("game", v) && v == 15);
  EXPECT_TRUE(mayaTimeUnitFps("film", v) && v == 24);
  EXPECT_TRUE(mayaTimeUnitFps("pal", v) && v == 25);
  EXPECT_TRUE(mayaTimeUnitFps("ntsc", v) && v == 30);
  EXPECT_TRUE(mayaTimeUnitFps("show", v) && v == 48);
  EXPECT_TRUE(mayaTimeUnitFps("palf", v) && v == 50);
  EXPECT_TRUE(mayaTimeUnitFps("ntscf", v) && v == 60);
  EXPECT_TRUE(mayaTimeUnitFps("120fps", v) && v == 120);
  EXPECT_TRUE(mayaTimeUnitFps("29.97fps", v) && std::abs(v - 30000.0 / 1001.0) < 1e-12);
  EXPECT_TRUE(mayaTimeUnitFps("sec", v) && v == 1);
  EXPECT_TRUE(mayaTimeUnitFps("millisec", v) && v == 1000);
  EXPECT_FALSE(mayaTimeUnitFps("fps", v));
  EXPECT_FALSE(mayaTimeUnitFps("-3fps", v));
  EXPECT_TRUE(mayaLinearUnitMetres("cm", v) && v == 0.01);
  EXPECT_TRUE(mayaLinearUnitMetres("inch", v) && v == 0.0254);
  EXPECT_FALSE(mayaLinearUnitMetres("furlong", v));
}

// --- The real AnimFace scenes (third-party data, read in place from ../shared/data).

void checkAnimFace(const std::string& file, int frames) {
  const std::string data = test::sharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent; skipping the AnimFace check of " << file;
  const std::string path = data + "/animface/" + file;
  const auto t0 = std::chrono::steady_clock::now();
  MayaTakeInfo info;
  Take t = readTakeMaya(path, {}, info);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ info ] %s: %d markers x %d frames read in %.1f ms\n", file.c_str(), t.numMarkers(), t.numFrames(), ms);
  EXPECT_LT(ms, 5000.0);
  EXPECT_EQ(t.numMarkers(), 41);
  EXPECT_EQ(t.numFrames(), frames);
  EXPECT_DOUBLE_EQ(t.fps, 60.0);
  EXPECT_EQ(t.frameNumbers.front(), 0);
  EXPECT_EQ(t.frameNumbers.back(), frames - 1);
  EXPECT_EQ(t.missingFraction(), 0.0);
  EXPECT_EQ(info.linearUnit, "centimeter");
  EXPECT_EQ(info.timeUnit, "film");
  EXPECT_NEAR(info.keyStep, 0.4, 1e-9);
  EXPECT_TRUE(info.resampledMarkers.empty());
  for (const char* name :
       {"ForeHead_L", "ForeHead_M", "ForeHead_R", "Eyebrow_Center", "Leyebrow_Inside", "Mouth_Lend", "Chin_R2"})
    EXPECT_GE(t.markerIndex(name), 0) << name;
  // Plausible centimetres for a face: every marker within a head-sized box of the markers' centroid, and the face
  // a few centimetres to a few decimetres across.
  for (int f = 0; f < t.numFrames(); f += 50) {
    const Eigen::MatrixXd& P = t.positions[f];
    const Eigen::RowVector3d c = P.colwise().mean();
    const double radius = (P.rowwise() - c).rowwise().norm().maxCoeff();
    EXPECT_GT(radius, 3.0) << "frame " << f;
    EXPECT_LT(radius, 20.0) << "frame " << f;
    EXPECT_TRUE(P.allFinite());
  }
}

TEST(TakeMaya, AnimFaceJaw) {
  checkAnimFace("JawMoCap.ma", 1590);
  if (HasFatalFailure() || IsSkipped()) return;
  // The README: the forehead markers keep their mutual distances within ~0.3 mm in the Jaw take. That holds for the
  // spread (standard deviation) of each distance; the full min..max range is larger (about 1.3 mm for L-R).
  Take t = readTakeMaya(test::sharedDataDir() + "/animface/JawMoCap.ma");
  const int ids[3] = {t.markerIndex("ForeHead_L"), t.markerIndex("ForeHead_M"), t.markerIndex("ForeHead_R")};
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      double sum = 0, sum2 = 0, lo = 1e9, hi = 0;
      for (const auto& P : t.positions) {
        const double d = (P.row(ids[a]) - P.row(ids[b])).norm();
        sum += d, sum2 += d * d, lo = std::min(lo, d), hi = std::max(hi, d);
      }
      const double n = t.numFrames(), mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
      EXPECT_LT(sd, 0.03) << "forehead pair " << a << b << ": " << mean << " cm, sd " << sd;
      EXPECT_LT(hi - lo, 0.2) << "forehead pair " << a << b << ": " << lo << " .. " << hi << " cm";
    }
}

TEST(TakeMaya, AnimFaceEyebrows) {
  checkAnimFace("EyebrowsMoCap.ma", 902);
}

TEST(TakeMaya, AnimFaceThroughLoadTake) {
  const std::string data = test::sharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent; skipping the AnimFace loadTake check";
  Take t = loadTake(data + "/animface/EyebrowsMoCap.ma");
  EXPECT_EQ(t.numMarkers(), 41);
  EXPECT_EQ(t.numFrames(), 902);
}

}  // namespace
}  // namespace blendmap::core
