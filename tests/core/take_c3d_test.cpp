// The C3D take reader (and the tests' C3D writer, tests/support/c3d_writer.h). Byte-level fixtures built here by hand,
// byte by byte, with the decoded values worked out by hand in the comments (Intel integer storage with analog samples,
// DEC/VAX float storage, MIPS big-endian float storage); round trips through our writer for every storage x processor
// combination with missing samples and analog channels; and the errors for damaged files.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/formats/take_c3d.h"
#include "core/formats/take_formats.h"
#include "core/formats/take_io.h"
#include "core/util/error.h"
#include "support/c3d_writer.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {
using blendmap::test::slurp;

using test::C3dWriteOptions;
using test::TempDir;
using test::writeTakeC3d;

/// Bytes written one by one.
class Bytes {
 public:
  Bytes& u8(std::initializer_list<int> values) {
    for (int v : values) s_ += static_cast<char>(v);
    return *this;
  }
  Bytes& text(const std::string& t) {
    s_ += t;
    return *this;
  }
  Bytes& zeros(size_t n) {
    s_.append(n, '\0');
    return *this;
  }
  Bytes& padTo(size_t size) {
    s_.resize(size, '\0');
    return *this;
  }
  const std::string& str() const { return s_; }

 private:
  std::string s_;
};

std::string writeFile(const TempDir& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir.str(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

using test::errorOf;

// Intel (84): little-endian 16-bit words, IEEE floats. Integer storage, scale 0.5, 2 points, frames 10 and 11,
// 1 analog channel at 200 Hz against 100 Hz points: 2 analog samples follow each frame's points.
std::string intelIntegerFixture() {
  Bytes b;
  b.u8({0x02, 0x50});              // parameters start in block 2; the C3D key byte
  b.u8({0x02, 0x00});              // word 2: 2 points
  b.u8({0x02, 0x00});              // word 3: 2 analog values per frame
  b.u8({0x0A, 0x00});              // word 4: first frame 10
  b.u8({0x0B, 0x00});              // word 5: last frame 11
  b.u8({0x00, 0x00});              // word 6: maximum interpolation gap
  b.u8({0x00, 0x00, 0x00, 0x3F});  // words 7-8: scale 0.5 (IEEE 0x3F000000)
  b.u8({0x03, 0x00});              // word 9: data in block 3
  b.u8({0x02, 0x00});              // word 10: 2 analog samples per frame
  b.u8({0x00, 0x00, 0xC8, 0x42});  // words 11-12: 100 Hz (IEEE 0x42C80000)
  b.padTo(512);
  b.u8({0x01, 0x50, 0x01, 0x54});  // parameter header: two ignored bytes, 1 block, processor 83 + 1 = Intel
  // Group record: name length, -group id, name, offset to the next record (2 + rest), description length.
  b.u8({0x05, 0xFF}).text("POINT").u8({0x03, 0x00, 0x00});
  // Parameter records: name length, group id, name, offset, type, dimension count, dimensions, data, description.
  b.u8({0x04, 0x01}).text("USED").u8({0x07, 0x00, 0x02, 0x00, 0x02, 0x00, 0x00});               // int16 2
  b.u8({0x05, 0x01}).text("SCALE").u8({0x09, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x3F, 0x00});  // float 0.5
  b.u8({0x04, 0x01}).text("RATE").u8({0x09, 0x00, 0x04, 0x00, 0x00, 0x00, 0xC8, 0x42, 0x00});   // float 100
  b.u8({0x0A, 0x01}).text("DATA_START").u8({0x07, 0x00, 0x02, 0x00, 0x03, 0x00, 0x00});         // int16 3
  b.u8({0x06, 0x01}).text("FRAMES").u8({0x07, 0x00, 0x02, 0x00, 0x02, 0x00, 0x00});             // int16 2
  // char [6, 2]: "LEFT  " and "RIGHT " (trailing spaces to trim); 1 + 1 + 2 + 12 + 1 = 17 bytes after the offset.
  b.u8({0x06, 0x01}).text("LABELS").u8({0x13, 0x00, 0xFF, 0x02, 0x06, 0x02}).text("LEFT  RIGHT ").u8({0x00});
  b.u8({0x05, 0x01}).text("UNITS").u8({0x08, 0x00, 0xFF, 0x01, 0x02}).text("mm").u8({0x00});  // char [2]
  // ANALOG parameters come before their group's record: groups may appear in any order.
  b.u8({0x04, 0x02}).text("USED").u8({0x07, 0x00, 0x02, 0x00, 0x01, 0x00, 0x00});              // 1 channel
  b.u8({0x04, 0x02}).text("RATE").u8({0x09, 0x00, 0x04, 0x00, 0x00, 0x00, 0x48, 0x43, 0x00});  // 200 Hz
  b.u8({0x06, 0xFE}).text("ANALOG").u8({0x00, 0x00, 0x00});  // group 2, offset 0: the last record
  b.padTo(1024);
  // Frame 10: LEFT counts (10, -20, 30) x 0.5 = (5, -10, 15), fourth word 0x0102 (camera 1, residual 2): valid.
  b.u8({0x0A, 0x00, 0xEC, 0xFF, 0x1E, 0x00, 0x02, 0x01});
  b.u8({0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF});  // RIGHT: fourth word -1, missing
  b.u8({0x34, 0x12, 0xFF, 0xFF});                          // two analog samples, skipped
  // Frame 11: LEFT (-1, 2, 32767) x 0.5 = (-0.5, 1, 16383.5); RIGHT (-32768, 0, 7) x 0.5 = (-16384, 0, 3.5).
  b.u8({0xFF, 0xFF, 0x02, 0x00, 0xFF, 0x7F, 0x00, 0x00});
  b.u8({0x00, 0x80, 0x00, 0x00, 0x07, 0x00, 0x05, 0x00});
  b.u8({0xFF, 0x7F, 0x00, 0x80});
  return b.str();
}

// DEC (85): little-endian integers, VAX F floats. A VAX F float is two little-endian 16-bit words, the first
// holding sign, 8-bit exponent (bias 128) and the top 7 fraction bits, value 0.1f x 2^(e - 128):
//   1.5   = 0.75 x 2^1   -> e 129, fraction .1    -> 0x40C0 0x0000 -> C0 40 00 00
//   -0.25 = 0.5 x 2^-1   -> e 127, sign           -> 0xBF80 0x0000 -> 80 BF 00 00
//   100   = 0.78125 x 2^7 -> e 135, fraction .1001 -> 0x43C8 0x0000 -> C8 43 00 00
//   60    = 0.9375 x 2^6 -> e 134, fraction .111  -> 0x4370 0x0000 -> 70 43 00 00
//   -1    = 0.5 x 2^1    -> e 129, sign           -> 0xC080 0x0000 -> 80 C0 00 00
//   1     = 0.5 x 2^1    -> e 129                 -> 0x4080 0x0000 -> 80 40 00 00
//   C0 40 01 00 -> words 0x40C0 0x0001: 1.5 plus the lowest fraction bit, 1.5 + 2^-23 (tests the word order).
// Float storage (scale -1), 3 points, frames 1 and 2, no analog group (the header says 0 analog values).
std::string decFloatFixture() {
  Bytes b;
  b.u8({0x02, 0x50});
  b.u8({0x03, 0x00});  // 3 points
  b.u8({0x00, 0x00});  // no analog
  b.u8({0x01, 0x00});  // first frame 1
  b.u8({0x02, 0x00});  // last frame 2
  b.u8({0x00, 0x00});
  b.u8({0x80, 0xC0, 0x00, 0x00});  // scale -1.0: float storage
  b.u8({0x03, 0x00});              // data in block 3
  b.u8({0x00, 0x00});
  b.u8({0x70, 0x43, 0x00, 0x00});  // 60 Hz
  b.padTo(512);
  b.u8({0x01, 0x50, 0x01, 0x55});  // processor 83 + 2 = DEC
  b.u8({0x05, 0xFF}).text("POINT").u8({0x03, 0x00, 0x00});
  b.u8({0xFC, 0x01}).text("USED").u8({0x07, 0x00, 0x02, 0x00, 0x03, 0x00, 0x00});  // name length -4: locked
  b.u8({0x05, 0x01}).text("SCALE").u8({0x09, 0x00, 0x04, 0x00, 0x80, 0xC0, 0x00, 0x00, 0x00});
  b.u8({0x04, 0x01}).text("RATE").u8({0x09, 0x00, 0x04, 0x00, 0x70, 0x43, 0x00, 0x00, 0x00});
  b.u8({0x0A, 0x01}).text("DATA_START").u8({0x07, 0x00, 0x02, 0x00, 0x03, 0x00, 0x00});
  b.u8({0x06, 0x01}).text("FRAMES").u8({0x07, 0x00, 0x02, 0x00, 0x02, 0x00, 0x00});
  // char [4, 3]; this record's offset is not 0: the zero byte after it (name length 0) ends the section.
  b.u8({0x06, 0x01}).text("LABELS").u8({0x13, 0x00, 0xFF, 0x02, 0x04, 0x03}).text("P1  P2  GONE").u8({0x00});
  b.padTo(1024);
  // Frame 1: P1 (1.5, -0.25, 100) residual 0; P2 (1.5 + 2^-23, 0, -1) residual 0; GONE residual -1.
  b.u8({0xC0, 0x40, 0x00, 0x00, 0x80, 0xBF, 0x00, 0x00, 0xC8, 0x43, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
  b.u8({0xC0, 0x40, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0xC0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
  b.zeros(12).u8({0x80, 0xC0, 0x00, 0x00});
  // Frame 2: P1 residual -1; P2 (60, 1.5, -0.25) residual 1.0; GONE residual -1.
  b.zeros(12).u8({0x80, 0xC0, 0x00, 0x00});
  b.u8({0x70, 0x43, 0x00, 0x00, 0xC0, 0x40, 0x00, 0x00, 0x80, 0xBF, 0x00, 0x00, 0x80, 0x40, 0x00, 0x00});
  b.zeros(12).u8({0x80, 0xC0, 0x00, 0x00});
  return b.str();
}

// MIPS (86): big-endian words and IEEE floats. 1 point "TIP", 1 frame, float storage:
//   2 = 0x40000000, -3.5 = 0xC0600000, 0.15625 = 0x3E200000, 60 = 0x42700000, -1 = 0xBF800000.
std::string mipsFloatFixture() {
  Bytes b;
  b.u8({0x02, 0x50, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00});  // 1 point, frames 1..1
  b.u8({0xBF, 0x80, 0x00, 0x00, 0x00, 0x03, 0x00, 0x00, 0x42, 0x70, 0x00, 0x00});  // scale -1, block 3, 60 Hz
  b.padTo(512);
  b.u8({0x01, 0x50, 0x01, 0x56});
  b.u8({0x05, 0xFF}).text("POINT").u8({0x00, 0x03, 0x00});  // offsets are big-endian too
  b.u8({0x04, 0x01}).text("USED").u8({0x00, 0x07, 0x02, 0x00, 0x00, 0x01, 0x00});
  b.u8({0x05, 0x01}).text("SCALE").u8({0x00, 0x09, 0x04, 0x00, 0xBF, 0x80, 0x00, 0x00, 0x00});
  b.u8({0x04, 0x01}).text("RATE").u8({0x00, 0x09, 0x04, 0x00, 0x42, 0x70, 0x00, 0x00, 0x00});
  b.u8({0x0A, 0x01}).text("DATA_START").u8({0x00, 0x07, 0x02, 0x00, 0x00, 0x03, 0x00});
  b.u8({0x06, 0x01}).text("FRAMES").u8({0x00, 0x07, 0x02, 0x00, 0x00, 0x01, 0x00});
  b.u8({0x06, 0x01}).text("LABELS").u8({0x00, 0x00, 0xFF, 0x02, 0x03, 0x01}).text("TIP").u8({0x00});
  b.padTo(1024);
  b.u8({0x40, 0x00, 0x00, 0x00, 0xC0, 0x60, 0x00, 0x00, 0x3E, 0x20, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
  return b.str();
}

TEST(TakeC3d, IntelIntegerFixtureByHand) {
  TempDir dir("c3d-test");
  C3dInfo info;
  Take t = readTakeC3d(writeFile(dir, "int.c3d", intelIntegerFixture()), {}, info);
  EXPECT_EQ(info.processor, C3dProcessor::Intel);
  EXPECT_EQ(info.storage, C3dStorage::Integer);
  EXPECT_DOUBLE_EQ(info.scale, 0.5);
  EXPECT_EQ(info.units, "mm");
  EXPECT_EQ(info.analogChannels, 1);
  EXPECT_EQ(info.analogSamplesPerFrame, 2);
  EXPECT_TRUE(info.droppedMarkers.empty());
  ASSERT_EQ(t.numMarkers(), 2);
  EXPECT_EQ(t.markerNames[0], "LEFT");
  EXPECT_EQ(t.markerNames[1], "RIGHT");
  ASSERT_EQ(t.numFrames(), 2);
  EXPECT_EQ(t.frameNumbers[0], 10);
  EXPECT_EQ(t.frameNumbers[1], 11);
  EXPECT_DOUBLE_EQ(t.fps, 100.0);
  EXPECT_EQ(t.positions[0].row(0), Eigen::RowVector3d(5, -10, 15));
  EXPECT_FALSE(t.present(0, 1));
  EXPECT_EQ(t.positions[1].row(0), Eigen::RowVector3d(-0.5, 1, 16383.5));
  EXPECT_EQ(t.positions[1].row(1), Eigen::RowVector3d(-16384, 0, 3.5));
}

TEST(TakeC3d, DecFloatFixtureByHand) {
  TempDir dir("c3d-test");
  C3dInfo info;
  Take t = readTakeC3d(writeFile(dir, "dec.c3d", decFloatFixture()), {}, info);
  EXPECT_EQ(info.processor, C3dProcessor::Dec);
  EXPECT_EQ(info.storage, C3dStorage::Float);
  EXPECT_DOUBLE_EQ(info.scale, -1.0);
  EXPECT_EQ(info.units, "");
  EXPECT_EQ(info.analogChannels, 0);
  ASSERT_EQ(info.droppedMarkers.size(), 1u);  // GONE has no valid sample
  EXPECT_EQ(info.droppedMarkers[0], "GONE");
  ASSERT_EQ(t.numMarkers(), 2);
  EXPECT_EQ(t.markerNames[0], "P1");
  EXPECT_EQ(t.markerNames[1], "P2");
  EXPECT_DOUBLE_EQ(t.fps, 60.0);
  ASSERT_EQ(t.numFrames(), 2);
  EXPECT_EQ(t.frameNumbers[0], 1);
  EXPECT_EQ(t.positions[0].row(0), Eigen::RowVector3d(1.5, -0.25, 100));
  EXPECT_EQ(t.positions[0].row(1), Eigen::RowVector3d(1.5 + std::ldexp(1.0, -23), 0, -1));
  EXPECT_FALSE(t.present(1, 0));
  EXPECT_EQ(t.positions[1].row(1), Eigen::RowVector3d(60, 1.5, -0.25));
}

TEST(TakeC3d, MipsFloatFixtureByHand) {
  TempDir dir("c3d-test");
  C3dInfo info;
  Take t = readTakeC3d(writeFile(dir, "mips.c3d", mipsFloatFixture()), {}, info);
  EXPECT_EQ(info.processor, C3dProcessor::Mips);
  ASSERT_EQ(t.numMarkers(), 1);
  EXPECT_EQ(t.markerNames[0], "TIP");
  EXPECT_DOUBLE_EQ(t.fps, 60.0);
  ASSERT_EQ(t.numFrames(), 1);
  EXPECT_EQ(t.positions[0].row(0), Eigen::RowVector3d(2, -3.5, 0.15625));
}

TEST(TakeC3d, DecFloatConversion) {
  const unsigned char one[4] = {0x80, 0x40, 0x00, 0x00}, zero[4] = {0, 0, 0, 0}, reserved[4] = {0x00, 0x80, 0, 0};
  const unsigned char tiny[4] = {0x80, 0x00, 0x00, 0x00};  // exponent 1, fraction 0: 0.5 x 2^-127 = 2^-128
  EXPECT_EQ(decodeDecFloat(one), 1.0);
  EXPECT_EQ(decodeDecFloat(zero), 0.0);
  EXPECT_TRUE(std::isnan(decodeDecFloat(reserved)));
  EXPECT_EQ(decodeDecFloat(tiny), std::ldexp(1.0, -128));
  unsigned char b[4];
  ASSERT_TRUE(encodeDecFloat(100.0f, b));
  EXPECT_EQ(b[0], 0xC8);
  EXPECT_EQ(b[1], 0x43);
  EXPECT_EQ(b[2], 0x00);
  EXPECT_EQ(b[3], 0x00);
  ASSERT_TRUE(encodeDecFloat(1.5f + std::ldexp(1.0f, -23), b));
  EXPECT_EQ(b[0], 0xC0);
  EXPECT_EQ(b[1], 0x40);
  EXPECT_EQ(b[2], 0x01);
  EXPECT_EQ(b[3], 0x00);
  // Every float in VAX F's range survives encode + decode exactly.
  for (float f : {1.0f, -1.0f, 3.14159274f, -1234.5678f, 1e-30f, 6.5e37f, 0.1f, -7.0e-3f}) {
    ASSERT_TRUE(encodeDecFloat(f, b)) << f;
    EXPECT_EQ(decodeDecFloat(b), static_cast<double>(f)) << f;
  }
  EXPECT_FALSE(encodeDecFloat(3e38f, b));  // above 2^127: beyond VAX F
  ASSERT_TRUE(encodeDecFloat(1e-39f, b));  // below 2^-128: zero
  EXPECT_EQ(decodeDecFloat(b), 0.0);
}

TEST(TakeC3d, LoadTakeRecognisesC3dByExtensionAndByContent) {
  TempDir dir("c3d-test");
  EXPECT_EQ(loadTake(writeFile(dir, "a.c3d", intelIntegerFixture())).numMarkers(), 2);
  const std::string bin = writeFile(dir, "capture.bin", decFloatFixture());
  const TakeReader* r = findTakeReader(bin);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->name, "C3D");
  EXPECT_EQ(loadTake(bin).numMarkers(), 2);
  EXPECT_NE(takeFormatList().find("C3D"), std::string::npos);
}

// --- Damaged files.

TEST(TakeC3d, DamagedFilesNameTheProblem) {
  TempDir dir("c3d-test");
  std::string badKey = intelIntegerFixture();
  badKey[1] = 0x51;
  std::string badProc = intelIntegerFixture();
  badProc[512 + 3] = 87;
  std::string badBlock = intelIntegerFixture();
  badBlock[0] = 0x09;
  struct Case {
    const char* name;
    std::string bytes;
    const char* needle;
  };
  const std::vector<Case> cases = {
      {"key.c3d", badKey, "second byte is 0x51"},
      {"proc.c3d", badProc, "unknown processor type 87"},
      {"short.c3d", intelIntegerFixture().substr(0, 100), "too short"},
      {"params.c3d", intelIntegerFixture().substr(0, 512 + 40), "parameter section is cut short"},
      {"block.c3d", badBlock, "beyond the end of the file"},
      {"data.c3d", intelIntegerFixture().substr(0, 1024 + 30), "holds only 1 complete frames"},
      {"nodata.c3d", intelIntegerFixture().substr(0, 1000), "holds only 0 complete frames"},
  };
  for (const auto& c : cases) {
    const std::string path = writeFile(dir, c.name, c.bytes);
    const std::string msg = errorOf([&] { readTakeC3d(path); });
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.needle), std::string::npos) << c.name << ": " << msg;
  }
}

// --- Round trips through our writer.

Take sampleTake() {
  Take t;
  t.source = "sample";
  t.fps = 120.0;
  t.markerNames = {"a", "b", "c d", "a_rather_long_marker_name"};
  for (int f = 0; f < 6; ++f) {
    t.frameNumbers.push_back(7 + f);
    Eigen::MatrixXd P(4, 3);
    for (int m = 0; m < 4; ++m)
      for (int k = 0; k < 3; ++k) P(m, k) = (m + 1) * 123.456 * std::sin(0.7 * f + k + m) + 0.01 * f - 10.0 * k;
    t.positions.push_back(P);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  t.positions[1].row(0).setConstant(nan);
  t.positions[3].row(2).setConstant(nan);
  for (int f = 0; f < 3; ++f) t.positions[f].row(3).setConstant(nan);
  return t;
}

TEST(TakeC3d, RoundTripEveryStorageAndProcessor) {
  TempDir dir("c3d-test");
  const Take take = sampleTake();
  for (C3dStorage storage : {C3dStorage::Integer, C3dStorage::Float})
    for (C3dProcessor proc : {C3dProcessor::Intel, C3dProcessor::Dec, C3dProcessor::Mips}) {
      const bool integer = storage == C3dStorage::Integer;
      SCOPED_TRACE(std::string(integer ? "integer" : "float") + " processor " + std::to_string(int(proc)));
      C3dWriteOptions o;
      o.storage = storage;
      o.processor = proc;
      o.scale = integer ? 0.05 : 0.0;
      o.units = "cm";
      o.analogChannels = 3;
      o.analogSamplesPerFrame = 4;
      o.analogValue = [](int f, int s, int c) { return 1000.0 * c + 10.0 * s + f - 500.0; };
      const std::string path = dir.str("rt.c3d");
      writeTakeC3d(take, path, o);
      C3dInfo info;
      Take back = readTakeC3d(path, {}, info);
      EXPECT_EQ(info.processor, proc);
      EXPECT_EQ(info.storage, storage);
      EXPECT_EQ(info.units, "cm");
      EXPECT_EQ(info.analogChannels, 3);
      EXPECT_EQ(info.analogSamplesPerFrame, 4);
      EXPECT_EQ(info.scale > 0, integer);
      EXPECT_EQ(back.markerNames, take.markerNames);
      EXPECT_EQ(back.frameNumbers, take.frameNumbers);
      EXPECT_DOUBLE_EQ(back.fps, 120.0);
      ASSERT_EQ(back.numFrames(), take.numFrames());
      const double scale = std::abs(info.scale);
      for (int f = 0; f < take.numFrames(); ++f)
        for (int m = 0; m < take.numMarkers(); ++m) {
          ASSERT_EQ(back.present(f, m), take.present(f, m)) << "frame " << f << " marker " << m;
          if (!take.present(f, m)) continue;
          for (int k = 0; k < 3; ++k) {
            const double want = take.positions[f](m, k), got = back.positions[f](m, k);
            const double tol = integer ? 0.5 * scale + 1e-9 : 1e-6 * std::max(1.0, std::abs(want));
            EXPECT_NEAR(got, want, tol) << "frame " << f << " marker " << m << " axis " << k;
          }
        }
      // The file holds the analog samples the reader skipped: header + parameters + 6 frames of
      // (4 points x 4 + 3 channels x 4 samples) words, padded to whole blocks.
      const std::string bytes = slurp(path);
      const size_t word = integer ? 2 : 4;
      EXPECT_EQ(bytes.size() % 512, 0u);
      const size_t dataStart = (static_cast<unsigned char>(bytes[16 + (proc == C3dProcessor::Mips ? 1 : 0)]) - 1) * 512;
      EXPECT_GE(bytes.size(), dataStart + 6 * (16 + 12) * word);
      EXPECT_LT(bytes.size(), dataStart + 6 * (16 + 12) * word + 512);
    }
}

// The writer's own bytes for the header, checked by hand: 4 points; 120 Hz = 1.875 x 2^6 = IEEE 0x42F00000
// (VAX: exponent + 2 = 0x43F00000, stored as the words 0x43F0 0x0000).
TEST(TakeC3d, WriterHeaderBytesPerProcessor) {
  TempDir dir("c3d-test");
  const Take take = sampleTake();
  struct Case {
    C3dProcessor proc;
    unsigned char points[2];
    unsigned char rate[4];
  };
  const Case cases[] = {{C3dProcessor::Intel, {0x04, 0x00}, {0x00, 0x00, 0xF0, 0x42}},
                        {C3dProcessor::Dec, {0x04, 0x00}, {0xF0, 0x43, 0x00, 0x00}},
                        {C3dProcessor::Mips, {0x00, 0x04}, {0x42, 0xF0, 0x00, 0x00}}};
  for (const auto& c : cases) {
    C3dWriteOptions o;
    o.processor = c.proc;
    const std::string path = dir.str("h.c3d");
    writeTakeC3d(take, path, o);
    const std::string bytes = slurp(path);
    ASSERT_GE(bytes.size(), 1024u);
    auto at = [&](size_t i) { return static_cast<unsigned char>(bytes[i]); };
    EXPECT_EQ(at(0), 0x02);
    EXPECT_EQ(at(1), 0x50);
    EXPECT_EQ(at(2), c.points[0]);
    EXPECT_EQ(at(3), c.points[1]);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(at(20 + k), c.rate[k]) << "rate byte " << k;
    EXPECT_EQ(at(512 + 3), static_cast<unsigned char>(c.proc));
  }
}

// The writer's data bytes, checked by hand: one point (1.5, -2, 3) in one frame.
//   Intel integer, scale 0.5: counts (3, -4, 6), fourth word 0    -> 03 00 FC FF 06 00 00 00
//   MIPS integer, scale 0.5:  the same counts big-endian           -> 00 03 FF FC 00 06 00 00
//   DEC float: 1.5 -> C0 40 00 00, -2 = 0.5 x 2^2 (e 130, sign) -> 0xC100 -> 00 C1 00 00, 3 = 0.75 x 2^2 -> 0x4140
//   -> 40 41 00 00, residual 0 -> 00 00 00 00
TEST(TakeC3d, WriterDataBytesByHand) {
  TempDir dir("c3d-test");
  Take t;
  t.source = "one";
  t.fps = 30;
  t.markerNames = {"pt"};
  t.frameNumbers = {1};
  t.positions = {(Eigen::MatrixXd(1, 3) << 1.5, -2, 3).finished()};
  struct Case {
    C3dStorage storage;
    C3dProcessor proc;
    std::vector<int> bytes;
  };
  const Case cases[] = {
      {C3dStorage::Integer, C3dProcessor::Intel, {0x03, 0x00, 0xFC, 0xFF, 0x06, 0x00, 0x00, 0x00}},
      {C3dStorage::Integer, C3dProcessor::Mips, {0x00, 0x03, 0xFF, 0xFC, 0x00, 0x06, 0x00, 0x00}},
      {C3dStorage::Float,
       C3dProcessor::Dec,
       {0xC0, 0x40, 0x00, 0x00, 0x00, 0xC1, 0x00, 0x00, 0x40, 0x41, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
  };
  for (const auto& c : cases) {
    C3dWriteOptions o;
    o.storage = c.storage;
    o.processor = c.proc;
    o.scale = 0.5;
    const std::string path = dir.str("one.c3d");
    writeTakeC3d(t, path, o);
    const std::string bytes = slurp(path);
    const unsigned block = static_cast<unsigned char>(bytes[c.proc == C3dProcessor::Mips ? 17 : 16]);
    const size_t start = (block - 1) * 512;
    ASSERT_GE(bytes.size(), start + c.bytes.size());
    for (size_t k = 0; k < c.bytes.size(); ++k)
      EXPECT_EQ(static_cast<unsigned char>(bytes[start + k]), c.bytes[k])
          << "processor " << int(c.proc) << " byte " << k;
  }
}

TEST(TakeC3d, MoreThan255MarkersUseLabels2) {
  TempDir dir("c3d-test");
  Take t;
  t.source = "many";
  t.fps = 50;
  for (int m = 0; m < 300; ++m) t.markerNames.push_back("m" + std::to_string(m));
  t.frameNumbers = {1, 2};
  t.positions.assign(2, Eigen::MatrixXd::Ones(300, 3));
  t.positions[1](299, 2) = 2.0;
  const std::string path = dir.str("many.c3d");
  writeTakeC3d(t, path);
  Take back = readTakeC3d(path);
  EXPECT_EQ(back.markerNames, t.markerNames);
  EXPECT_EQ(back.positions[1](299, 2), 2.0);
}

TEST(TakeC3d, LongTakesBeyond65535Frames) {
  TempDir dir("c3d-test");
  Take t;
  t.source = "long";
  t.fps = 240;
  t.markerNames = {"p"};
  const int n = 70000;
  for (int f = 0; f < n; ++f) {
    t.frameNumbers.push_back(1 + f);
    t.positions.push_back(Eigen::MatrixXd::Constant(1, 3, f % 1000));
  }
  C3dWriteOptions o;
  o.storage = C3dStorage::Integer;
  o.scale = 1.0;
  const std::string path = dir.str("long.c3d");
  writeTakeC3d(t, path, o);
  Take back = readTakeC3d(path);
  ASSERT_EQ(back.numFrames(), n);
  EXPECT_EQ(back.frameNumbers.back(), n);
  EXPECT_EQ(back.positions[n - 1](0, 0), (n - 1) % 1000);
}

TEST(TakeC3d, DuplicateAndEmptyLabelsBecomeUnique) {
  TempDir dir("c3d-test");
  std::string bytes = intelIntegerFixture();
  const size_t k = bytes.find("LEFT  RIGHT ");
  ASSERT_NE(k, std::string::npos);
  bytes.replace(k, 12, "LEFT  LEFT  ");
  EXPECT_EQ(readTakeC3d(writeFile(dir, "dup.c3d", bytes)).markerNames, (std::vector<std::string>{"LEFT", "LEFT#2"}));
  bytes.replace(k, 12, "      X     ");
  EXPECT_EQ(readTakeC3d(writeFile(dir, "empty.c3d", bytes)).markerNames, (std::vector<std::string>{"point1", "X"}));
}

TEST(TakeC3d, WriterRefusesWhatC3dCannotHold) {
  TempDir dir("c3d-test");
  Take t = sampleTake();
  C3dWriteOptions o;
  o.storage = C3dStorage::Integer;
  o.scale = 0.001;  // about 500 units / 0.001 = 500000 counts: beyond int16
  EXPECT_NE(errorOf([&] { writeTakeC3d(t, dir.str("x.c3d"), o); }).find("do not fit 16-bit integers"),
            std::string::npos);
  t.frameNumbers[3] += 5;
  EXPECT_NE(errorOf([&] { writeTakeC3d(t, dir.str("x.c3d")); }).find("consecutive frames"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.str("x.c3d")));
}

}  // namespace
}  // namespace blendmap::core
