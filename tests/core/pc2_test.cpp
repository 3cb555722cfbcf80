// PC2 point caches: the header's byte layout checked by hand, write/read round trips, truncated and damaged files.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/formats/pc2.h"
#include "core/util/error.h"
#include "support/oracles.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

std::vector<Eigen::MatrixXd> randomFrames(int samples, int points, uint32_t seed) {
  test::Rng rng(seed);
  std::vector<Eigen::MatrixXd> frames;
  for (int s = 0; s < samples; ++s) {
    Eigen::MatrixXd m(points, 3);
    for (int v = 0; v < points; ++v)
      for (int k = 0; k < 3; ++k) m(v, k) = rng.uniform(-100.0, 100.0);
    frames.push_back(m);
  }
  return frames;
}

std::string writeToString(const std::vector<Eigen::MatrixXd>& frames, float start, float rate) {
  std::ostringstream out(std::ios::binary);
  Pc2Header h;
  h.points = static_cast<int32_t>(frames.front().rows());
  h.samples = static_cast<int32_t>(frames.size());
  h.startFrame = start;
  h.sampleRate = rate;
  Pc2Writer w(out, h);
  for (const auto& f : frames) w.write(f);
  EXPECT_EQ(w.written(), h.samples);
  return out.str();
}

void saveBytes(const std::string& path, const std::string& bytes) {
  std::ofstream o(path, std::ios::binary);
  o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
T readAt(const std::string& bytes, size_t offset) {
  // Little-endian decoding done by hand, independent of the host's byte order.
  uint32_t u = 0;
  for (int k = 3; k >= 0; --k) u = (u << 8) | static_cast<unsigned char>(bytes[offset + k]);
  T v;
  std::memcpy(&v, &u, 4);
  return v;
}

std::string errorOf(const std::string& path) {
  return test::errorOf([&] { readPc2(path); });
}

TEST(Pc2, HeaderBytesByHand) {
  const auto frames = randomFrames(3, 5, 1);
  const std::string bytes = writeToString(frames, 12.0f, 0.5f);
  ASSERT_EQ(bytes.size(), 32u + 3u * 5u * 12u);
  EXPECT_EQ(std::memcmp(bytes.data(), "POINTCACHE2\0", 12), 0);
  EXPECT_EQ(bytes[11], '\0');
  EXPECT_EQ(readAt<int32_t>(bytes, 12), 1);    // version
  EXPECT_EQ(readAt<int32_t>(bytes, 16), 5);    // points
  EXPECT_EQ(readAt<float>(bytes, 20), 12.0f);  // start frame
  EXPECT_EQ(readAt<float>(bytes, 24), 0.5f);   // sample rate
  EXPECT_EQ(readAt<int32_t>(bytes, 28), 3);    // samples
  // Body: sample-major, point-major, x y z as float32.
  for (int s = 0; s < 3; ++s)
    for (int v = 0; v < 5; ++v)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(readAt<float>(bytes, 32 + 4 * (3 * (5 * s + v) + k)), static_cast<float>(frames[s](v, k)));
}

TEST(Pc2, RoundTrip) {
  test::TempDir dir("pc2");
  for (int points : {1, 7, 300}) {
    const auto frames = randomFrames(4, points, static_cast<uint32_t>(points));
    const std::string path = dir.str("cache" + std::to_string(points) + ".pc2");
    saveBytes(path, writeToString(frames, -3.0f, 1.0f));
    Pc2Header h;
    const auto back = readPc2(path, &h);
    EXPECT_EQ(h.points, points);
    EXPECT_EQ(h.samples, 4);
    EXPECT_EQ(h.startFrame, -3.0f);
    EXPECT_EQ(h.sampleRate, 1.0f);
    ASSERT_EQ(back.size(), frames.size());
    for (size_t s = 0; s < frames.size(); ++s)
      for (int v = 0; v < points; ++v)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(back[s](v, k), static_cast<double>(static_cast<float>(frames[s](v, k))));
    const Pc2Header only = readPc2Header(path);
    EXPECT_EQ(only.points, points);
    EXPECT_EQ(only.samples, 4);
  }
  // Zero samples is a valid (empty) cache.
  {
    std::ostringstream out(std::ios::binary);
    Pc2Header h;
    h.points = 2;
    h.samples = 0;
    Pc2Writer w(out, h);
    const std::string path = dir.str("empty.pc2");
    saveBytes(path, out.str());
    EXPECT_TRUE(readPc2(path).empty());
  }
}

TEST(Pc2, WriterRefusesWrongFrames) {
  std::ostringstream out(std::ios::binary);
  Pc2Header h;
  h.points = 3;
  h.samples = 1;
  Pc2Writer w(out, h);
  EXPECT_THROW(w.write(Eigen::MatrixXd::Zero(4, 3)), Error);
  w.write(Eigen::MatrixXd::Zero(3, 3));
  EXPECT_THROW(w.write(Eigen::MatrixXd::Zero(3, 3)), Error);  // more frames than announced
}

TEST(Pc2, TruncatedAndDamagedFilesAreErrors) {
  test::TempDir dir("pc2bad");
  const std::string good = writeToString(randomFrames(2, 4, 3), 0.0f, 1.0f);
  for (size_t cut :
       {size_t(0), size_t(5), size_t(12), size_t(20), size_t(31), size_t(32), size_t(33), good.size() - 1}) {
    const std::string path = dir.str("cut" + std::to_string(cut) + ".pc2");
    saveBytes(path, good.substr(0, cut));
    const std::string msg = errorOf(path);
    EXPECT_FALSE(msg.empty()) << "a file cut to " << cut << " bytes was read";
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  }
  std::string badMagic = good;
  badMagic[3] = 'X';
  saveBytes(dir.str("magic.pc2"), badMagic);
  EXPECT_NE(errorOf(dir.str("magic.pc2")).find("magic"), std::string::npos);
  std::string badVersion = good;
  badVersion[12] = 2;
  saveBytes(dir.str("version.pc2"), badVersion);
  EXPECT_NE(errorOf(dir.str("version.pc2")).find("version"), std::string::npos);
  std::string negative = good;
  negative[19] = '\x80';  // points < 0
  saveBytes(dir.str("negative.pc2"), negative);
  EXPECT_FALSE(errorOf(dir.str("negative.pc2")).empty());
  std::string huge = good;  // a header promising 2^31 - 1 samples must be refused, not allocated
  huge[28] = '\xff', huge[29] = '\xff', huge[30] = '\xff', huge[31] = '\x7f';
  saveBytes(dir.str("huge.pc2"), huge);
  EXPECT_NE(errorOf(dir.str("huge.pc2")).find("truncated"), std::string::npos) << errorOf(dir.str("huge.pc2"));
  EXPECT_NE(errorOf(dir.str("absent.pc2")).find("absent.pc2"), std::string::npos);
}

}  // namespace
}  // namespace blendmap::core
