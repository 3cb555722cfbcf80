#include "core/formats/pc2.h"

#include <cstring>
#include <fstream>
#include <limits>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
const char kMagic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};

template <typename T>
void put(std::ostream& o, T v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);  // x86-64 and ARM64 are little-endian, as PC2 is
}

Pc2Header parseHeader(std::istream& in, const std::string& path) {
  char magic[12];
  int32_t version;
  Pc2Header h;
  in.read(magic, 12);
  if (!in || std::memcmp(magic, kMagic, 12) != 0) throw Error(path + ": not a PC2 point cache (bad magic)");
  in.read(reinterpret_cast<char*>(&version), 4);
  in.read(reinterpret_cast<char*>(&h.points), 4);
  in.read(reinterpret_cast<char*>(&h.startFrame), 4);
  in.read(reinterpret_cast<char*>(&h.sampleRate), 4);
  in.read(reinterpret_cast<char*>(&h.samples), 4);
  if (!in) throw Error(path + ": the PC2 header is cut short");
  if (version != 1) throw Error(path + ": PC2 version " + std::to_string(version) + " is not supported (expected 1)");
  if (h.points <= 0 || h.samples < 0) throw Error(path + ": the PC2 header has an invalid point or sample count");
  return h;
}
}  // namespace

Pc2Writer::Pc2Writer(std::ostream& out, const Pc2Header& header) : out_(out), header_(header) {
  out_.write(kMagic, 12);
  put<int32_t>(out_, 1);
  put<int32_t>(out_, header.points);
  put<float>(out_, header.startFrame);
  put<float>(out_, header.sampleRate);
  put<int32_t>(out_, header.samples);
  buffer_.resize(static_cast<size_t>(header.points) * 3);
}

void Pc2Writer::write(const Eigen::MatrixXd& points) {
  if (points.rows() != header_.points || points.cols() != 3)
    throw Error("internal: PC2 frame has " + std::to_string(points.rows()) + " points, expected " +
                std::to_string(header_.points));
  if (written_ >= header_.samples) throw Error("internal: more PC2 frames than announced");
  for (int v = 0; v < header_.points; ++v)
    for (int k = 0; k < 3; ++k) buffer_[3 * v + k] = static_cast<float>(points(v, k));
  out_.write(reinterpret_cast<const char*>(buffer_.data()), static_cast<std::streamsize>(buffer_.size() * 4));
  ++written_;
}

Pc2Header readPc2Header(const std::string& path) {
  requireRegularFile(path, "point cache");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the point cache (check the path)");
  return parseHeader(in, path);
}

std::vector<Eigen::MatrixXd> readPc2(const std::string& path, Pc2Header* headerOut, const ReadLimits& limits) {
  requireRegularFile(path, "point cache");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the point cache (check the path)");
  Pc2Header h = parseHeader(in, path);
  in.seekg(0, std::ios::end);
  const auto size = static_cast<unsigned long long>(in.tellg());
  // points x samples x 12 in unsigned 128-bit arithmetic: 2^31 x 2^31 x 12 overflows 64 bits and once wrapped
  // to a negative size that passed the check.
  const unsigned __int128 expected =
      32 + static_cast<unsigned __int128>(h.samples) * static_cast<unsigned __int128>(h.points) * 12u;
  if (size < expected) {
    const std::string promised = expected > std::numeric_limits<unsigned long long>::max()
                                     ? std::string("more than 2^64")
                                     : std::to_string(static_cast<unsigned long long>(expected));
    throw Error(path + ": the point cache is truncated (" + std::to_string(size) + " bytes, the header's " +
                std::to_string(h.points) + " points x " + std::to_string(h.samples) + " samples promise " + promised +
                ")");
  }
  if (h.samples == 0) {
    // Nothing to read, and nothing to allocate: a header may name a billion points over no samples (found by
    // fuzz_pc2: the one-frame read buffer alone asked for 14 GB).
    if (headerOut) *headerOut = h;
    return {};
  }
  // The frames, and the one-frame read buffer (12 bytes per point).
  checkMemoryLimit(
      static_cast<double>(h.samples) * (24.0 * h.points + 64.0) + 12.0 * h.points, limits, path,
      "the point cache (" + std::to_string(h.samples) + " samples x " + std::to_string(h.points) + " points)");
  in.seekg(32);
  std::vector<Eigen::MatrixXd> frames(h.samples, Eigen::MatrixXd(h.points, 3));
  std::vector<float> buf(static_cast<size_t>(h.points) * 3);
  for (int s = 0; s < h.samples; ++s) {
    in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size() * 4));
    for (int v = 0; v < h.points; ++v)
      for (int k = 0; k < 3; ++k) {
        const float x = buf[3 * static_cast<size_t>(v) + k];
        if (!coordinateInRange(x))
          throw Error(path + ": sample " + std::to_string(s) + ", point " + std::to_string(v) + ": " +
                      coordinateRangeMessage(x));
        frames[s](v, k) = x;
      }
  }
  if (headerOut) *headerOut = h;
  return frames;
}

}  // namespace blendmap::core
