// Take files: the long CSV (any column order, missing rows are missing samples, errors name the line) and TRC round
// trips with missing samples.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/formats/take.h"
#include "core/formats/take_io.h"
#include "core/util/error.h"
#include "support/oracles.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

std::string csvError(const std::string& path) {
  return test::errorOf([&] { readTakeCsv(path); });
}

TEST(TakeCsv, HeaderInAnyColumnOrder) {
  test::TempDir dir("csv");
  const std::string path = dir.write("t.csv",
                                     "# fps: 120\n"
                                     "Z, extra ,Marker,y,FRAME,x\n"
                                     "3,ignored,nose,2,10,1\n"
                                     "6,ignored,chin,5,10,4\n"
                                     "9,ignored,nose,8,11,7\n"
                                     "12,ignored,chin,11,11,10\n");
  const Take t = readTakeCsv(path);
  EXPECT_EQ(t.fps, 120.0);
  ASSERT_EQ(t.numFrames(), 2);
  ASSERT_EQ(t.numMarkers(), 2);
  EXPECT_EQ(t.frameNumbers, (std::vector<int>{10, 11}));
  const int nose = t.markerIndex("nose"), chin = t.markerIndex("chin");
  ASSERT_GE(nose, 0);
  ASSERT_GE(chin, 0);
  EXPECT_EQ(t.positions[0].row(nose), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(t.positions[0].row(chin), Eigen::RowVector3d(4, 5, 6));
  EXPECT_EQ(t.positions[1].row(nose), Eigen::RowVector3d(7, 8, 9));
  EXPECT_EQ(t.positions[1].row(chin), Eigen::RowVector3d(10, 11, 12));
  EXPECT_EQ(t.source, path);
}

TEST(TakeCsv, MissingRowsAreMissingSamples) {
  test::TempDir dir("csvmiss");
  const std::string path = dir.write("t.csv",
                                     "frame,marker,x,y,z\n"
                                     "0,a,0,0,0\n0,b,1,1,1\n"
                                     "1,a,0,0,1\n"               // b occluded on frame 1
                                     "\n"                        // blank lines are fine
                                     "3,b,2,2,2\n3,a,0,0,3\n");  // frame 2 has no row at all
  const Take t = readTakeCsv(path);
  ASSERT_EQ(t.numFrames(), 4);
  EXPECT_EQ(t.frameNumbers, (std::vector<int>{0, 1, 2, 3}));
  const int a = t.markerIndex("a"), b = t.markerIndex("b");
  EXPECT_TRUE(t.present(0, a) && t.present(0, b));
  EXPECT_TRUE(t.present(1, a));
  EXPECT_FALSE(t.present(1, b));
  EXPECT_TRUE(std::isnan(t.positions[1](b, 0)) && std::isnan(t.positions[1](b, 2)));
  EXPECT_FALSE(t.present(2, a));
  EXPECT_FALSE(t.present(2, b));
  EXPECT_TRUE(t.present(3, a) && t.present(3, b));
  EXPECT_DOUBLE_EQ(t.missingFraction(), 3.0 / 8.0);
}

TEST(TakeCsv, BadValuesNameTheLine) {
  test::TempDir dir("csvbad");
  const std::string head = "frame,marker,x,y,z\n0,a,0,0,0\n0,b,1,1,1\n";
  struct Case {
    std::string name, row;
  };
  const Case cases[] = {
      {"nan", "1,a,nan,0,0\n"},     {"inf", "1,a,0,-inf,0\n"},     {"empty", "1,a,0,,0\n"},
      {"word", "1,a,0,0,zero\n"},   {"suffix", "1,a,0,0,1.5mm\n"}, {"frame", "x,a,0,0,0\n"},
      {"negframe", "-1,a,0,0,0\n"}, {"short", "1,a,0,0\n"},        {"noname", "1,,0,0,0\n"},
      {"duplicate", "0,a,5,5,5\n"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write(c.name + ".csv", head + c.row + "2,a,0,0,0\n2,b,0,0,0\n");
    const std::string msg = csvError(path);
    EXPECT_NE(msg.find(path + ":4:"), std::string::npos) << c.name << ": " << msg;
  }
}

TEST(TakeCsv, EmptyTakesAreErrors) {
  test::TempDir dir("csvempty");
  for (const std::string& text :
       {std::string(""), std::string("# only a comment\n"), std::string("frame,marker,x,y,z\n"),
        std::string("frame,marker,x,y,z\n\n# nothing\n")}) {
    const std::string path = dir.write("e.csv", text);
    const std::string msg = csvError(path);
    EXPECT_FALSE(msg.empty()) << "'" << text << "' was read";
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  }
  const std::string noZ = dir.write("noz.csv", "frame,marker,x,y\n0,a,0,0\n");
  EXPECT_NE(csvError(noZ).find("'z'"), std::string::npos) << csvError(noZ);
}

TEST(TakeCsv, WriteReadRoundTrip) {
  test::TempDir dir("csvrt");
  Take t;
  t.source = "mem";
  t.fps = 60;
  t.markerNames = {"m0", "m1", "m2"};
  test::Rng rng(4);
  for (int f = 0; f < 5; ++f) {
    Eigen::MatrixXd p(3, 3);
    for (int m = 0; m < 3; ++m)
      for (int k = 0; k < 3; ++k) p(m, k) = std::round(rng.uniform(-50, 50) * 1e6) / 1e6;
    if (f == 2) p.row(1).setConstant(NAN);
    t.frameNumbers.push_back(f + 7);
    t.positions.push_back(p);
  }
  const std::string path = dir.str("rt.csv");
  writeTakeCsv(t, path);
  const Take back = readTakeCsv(path);
  ASSERT_EQ(back.numFrames(), 5);
  EXPECT_EQ(back.frameNumbers, t.frameNumbers);
  EXPECT_EQ(back.markerNames, t.markerNames);
  for (int f = 0; f < 5; ++f)
    for (int m = 0; m < 3; ++m) {
      ASSERT_EQ(back.present(f, m), t.present(f, m));
      if (t.present(f, m)) {
        EXPECT_TRUE(back.positions[f].row(m).isApprox(t.positions[f].row(m), 1e-9));
      }
    }
}

TEST(TakeTrc, RoundTripWithMissingSamples) {
  test::TempDir dir("trc");
  Take t;
  t.source = "mem";
  t.fps = 120;
  t.markerNames = {"forehead", "nose", "chin", "v123"};
  test::Rng rng(8);
  for (int f = 0; f < 6; ++f) {
    Eigen::MatrixXd p(4, 3);
    for (int m = 0; m < 4; ++m)
      for (int k = 0; k < 3; ++k) p(m, k) = std::round(rng.uniform(-500, 500) * 1e6) / 1e6;
    if (f == 1) p.row(0).setConstant(NAN);
    if (f == 3) p.row(2).setConstant(NAN), p.row(3).setConstant(NAN);  // the last marker: trailing empty fields
    t.frameNumbers.push_back(f + 1);
    t.positions.push_back(p);
  }
  const std::string path = dir.str("take.trc");
  writeTakeTrc(t, path);
  const Take back = readTakeTrc(path);
  EXPECT_EQ(back.fps, 120.0);
  EXPECT_EQ(back.markerNames, t.markerNames);
  EXPECT_EQ(back.frameNumbers, t.frameNumbers);
  ASSERT_EQ(back.numFrames(), t.numFrames());
  for (int f = 0; f < t.numFrames(); ++f)
    for (int m = 0; m < t.numMarkers(); ++m) {
      ASSERT_EQ(back.present(f, m), t.present(f, m)) << "frame " << f << " marker " << m;
      if (t.present(f, m)) {
        EXPECT_TRUE(back.positions[f].row(m).isApprox(t.positions[f].row(m), 1e-9));
      }
    }
  // loadTake picks the TRC reader by extension.
  const Take viaLoad = loadTake(path);
  EXPECT_EQ(viaLoad.markerNames, t.markerNames);
}

TEST(TakeTrc, DamagedFilesNameTheLine) {
  test::TempDir dir("trcbad");
  Take t;
  t.source = "mem";
  t.fps = 30;
  t.markerNames = {"a", "b"};
  for (int f = 0; f < 3; ++f) {
    t.frameNumbers.push_back(f + 1);
    t.positions.push_back(Eigen::MatrixXd::Constant(2, 3, f));
  }
  const std::string path = dir.str("ok.trc");
  writeTakeTrc(t, path);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Cut the last data line after marker b's first coordinate: b has 1 of 3 coordinates on line 9 (six header lines
  // as writeTakeTrc lays them out, then frames 1, 2, 3).
  const size_t last = text.rfind('\n', text.size() - 2);
  std::string line = text.substr(last + 1);
  const size_t cut = line.find(
      '\t', line.find('\t', line.find('\t', line.find('\t', line.find('\t', line.find('\t') + 1) + 1) + 1) + 1) + 1);
  const std::string damaged = dir.write("cut.trc", text.substr(0, last + 1) + line.substr(0, cut) + "\n");
  try {
    readTakeTrc(damaged);
    FAIL() << "a truncated TRC row was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(damaged + ":9:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace blendmap::core
