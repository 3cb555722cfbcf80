#include "support/c3d_writer.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::test {

namespace {
/// Builds a parameter section.
class C3dParamWriter {
 public:
  explicit C3dParamWriter(const core::C3dCodec& codec) : codec_(codec) {}
  void group(int id, const std::string& name) {
    std::string rest;
    rest += '\0';  // no description
    record(-id, name, rest);
  }
  void int16(int group, const std::string& name, const std::vector<int>& values, bool scalar = true) {
    std::string rest;
    rest += static_cast<char>(2);
    dims(rest, scalar && values.size() == 1 ? std::vector<int>{} : std::vector<int>{static_cast<int>(values.size())});
    for (int v : values) codec_.putI16(rest, v);
    rest += '\0';
    record(group, name, rest);
  }
  void uint16(int group, const std::string& name, unsigned value) {
    std::string rest;
    rest += static_cast<char>(2);
    rest += '\0';
    codec_.putU16(rest, value);
    rest += '\0';
    record(group, name, rest);
  }
  void float32(int group, const std::string& name, const std::vector<double>& values, bool scalar = true) {
    std::string rest;
    rest += static_cast<char>(4);
    dims(rest, scalar && values.size() == 1 ? std::vector<int>{} : std::vector<int>{static_cast<int>(values.size())});
    for (double v : values) codec_.putF32(rest, v);
    rest += '\0';
    record(group, name, rest);
  }
  /// One string (dims [len]).
  void text(int group, const std::string& name, const std::string& value) {
    std::string rest;
    rest += static_cast<char>(-1);
    dims(rest, {static_cast<int>(value.size())});
    rest += value;
    rest += '\0';
    record(group, name, rest);
  }
  /// Strings padded with spaces to a common length (dims [len, n]).
  void texts(int group, const std::string& name, const std::vector<std::string>& values) {
    size_t len = 1;
    for (const auto& v : values) len = std::max(len, v.size());
    std::string rest;
    rest += static_cast<char>(-1);
    dims(rest, {static_cast<int>(len), static_cast<int>(values.size())});
    for (const auto& v : values) rest += v + std::string(len - v.size(), ' ');
    rest += '\0';
    record(group, name, rest);
  }
  /// The section: header, records (the last with offset 0), zero padding to whole blocks.
  std::string finish(int& blocks) {
    if (lastOffset_ != std::string::npos) {
      body_[lastOffset_] = 0;
      body_[lastOffset_ + 1] = 0;
    }
    std::string out;
    out += static_cast<char>(0x01);
    out += static_cast<char>(0x50);
    out += '\0';  // block count, below
    out += '\0';  // processor type, set by the caller
    out += body_;
    out.resize((out.size() + core::kC3dBlock - 1) / core::kC3dBlock * core::kC3dBlock, '\0');
    blocks = static_cast<int>(out.size() / core::kC3dBlock);
    out[2] = static_cast<char>(blocks);
    return out;
  }

 private:
  static void dims(std::string& rest, const std::vector<int>& d) {
    for (int v : d)
      if (v < 0 || v > 255) throw core::Error("a parameter dimension of " + std::to_string(v) + " exceeds C3D's 255");
    rest += static_cast<char>(d.size());
    for (int v : d) rest += static_cast<char>(v);
  }
  void record(int id, const std::string& name, const std::string& rest) {
    body_ += static_cast<char>(name.size());
    body_ += static_cast<char>(static_cast<int8_t>(id));
    body_ += name;
    lastOffset_ = body_.size();
    codec_.putI16(body_, static_cast<int>(rest.size()) + 2);
    body_ += rest;
  }
  const core::C3dCodec& codec_;
  std::string body_;
  size_t lastOffset_ = std::string::npos;
};
}  // namespace

void writeTakeC3d(const core::Take& take, const std::string& path, const C3dWriteOptions& options) {
  take.validate();
  const int nm = take.numMarkers(), nf = take.numFrames();
  const long first = take.frameNumbers[0];
  for (int f = 1; f < nf; ++f)
    if (take.frameNumbers[f] != first + f)
      throw core::Error(path + ": C3D stores consecutive frames, but the take jumps from frame " +
                        std::to_string(take.frameNumbers[f - 1]) + " to " + std::to_string(take.frameNumbers[f]));
  if (first < 0 || first > 65535)
    throw core::Error(path + ": the first frame number " + std::to_string(first) +
                      " does not fit a C3D header (0..65535)");
  if (nm > 65535) throw core::Error(path + ": C3D holds at most 65535 points");
  if (options.analogChannels < 0 || options.analogChannels > 255 ||
      (options.analogChannels > 0 && options.analogSamplesPerFrame < 1))
    throw core::Error(path + ": analog channels must be 0..255 with at least one sample per frame");
  if (options.scale < 0 || !std::isfinite(options.scale))
    throw core::Error(path + ": the C3D scale must be positive (or 0 for automatic)");

  double maxAbs = 0.0;
  for (const auto& P : take.positions)
    for (int m = 0; m < nm; ++m)
      if (!std::isnan(P(m, 0))) maxAbs = std::max(maxAbs, P.row(m).cwiseAbs().maxCoeff());
  double scale = options.scale > 0 ? options.scale : (maxAbs > 0 ? maxAbs / 32000.0 : 1.0);
  scale = static_cast<float>(scale);  // what the file will hold
  const bool integer = options.storage == core::C3dStorage::Integer;
  if (integer && maxAbs / scale > 32767.0)
    throw core::Error(path + ": coordinates up to " + std::to_string(maxAbs) + " do not fit 16-bit integers at scale " +
                      std::to_string(scale) + "; use a larger scale or float storage");
  const core::C3dCodec codec(options.processor);
  const int analogPerFrame = options.analogChannels * (options.analogChannels > 0 ? options.analogSamplesPerFrame : 0);
  const long last = first + nf - 1;

  auto buildParams = [&](int dataStart, int& blocks) {
    C3dParamWriter w(codec);
    w.group(1, "POINT");
    w.uint16(1, "USED", static_cast<unsigned>(nm));
    w.float32(1, "SCALE", {integer ? scale : -scale});
    w.float32(1, "RATE", {take.fps});
    w.uint16(1, "DATA_START", static_cast<unsigned>(dataStart));
    if (nf <= 65535) {
      w.uint16(1, "FRAMES", static_cast<unsigned>(nf));
    } else {
      w.uint16(1, "FRAMES", 65535);
      w.float32(1, "LONG_FRAMES", {static_cast<double>(nf)});
    }
    for (int k = 0; k * 255 < nm; ++k) {
      std::vector<std::string> chunk(take.markerNames.begin() + k * 255,
                                     take.markerNames.begin() + std::min(nm, (k + 1) * 255));
      w.texts(1, k == 0 ? "LABELS" : "LABELS" + std::to_string(k + 1), chunk);
    }
    w.text(1, "UNITS", options.units);
    w.group(2, "ANALOG");
    w.uint16(2, "USED", static_cast<unsigned>(options.analogChannels));
    w.float32(2, "RATE", {options.analogChannels > 0 ? take.fps * options.analogSamplesPerFrame : 0.0});
    w.float32(2, "GEN_SCALE", {1.0});
    if (options.analogChannels > 0) {
      std::vector<std::string> names;
      for (int c = 0; c < options.analogChannels; ++c) names.push_back("A" + std::to_string(c + 1));
      w.texts(2, "LABELS", names);
      w.float32(2, "SCALE", std::vector<double>(options.analogChannels, 1.0), false);
      w.int16(2, "OFFSET", std::vector<int>(options.analogChannels, 0), false);
    }
    if (last > 65535) {
      w.group(3, "TRIAL");
      w.int16(3, "ACTUAL_START_FIELD", {static_cast<int>(first & 0xFFFF), static_cast<int>(first >> 16)}, false);
      w.int16(3, "ACTUAL_END_FIELD", {static_cast<int>(last & 0xFFFF), static_cast<int>(last >> 16)}, false);
    }
    std::string out = w.finish(blocks);
    out[3] = static_cast<char>(static_cast<int>(options.processor));
    return out;
  };

  std::string bytes;
  try {
    int blocks = 0;
    buildParams(0, blocks);
    if (blocks > 255) throw core::Error("the parameter section needs more than 255 blocks (too many markers)");
    const int dataStart = 2 + blocks;
    std::string paramSection = buildParams(dataStart, blocks);

    std::string header;
    header += static_cast<char>(2);
    header += static_cast<char>(0x50);
    codec.putU16(header, static_cast<unsigned>(nm));
    codec.putU16(header, static_cast<unsigned>(analogPerFrame));
    codec.putU16(header, static_cast<unsigned>(first));
    codec.putU16(header, static_cast<unsigned>(std::min<long>(last, 65535)));
    codec.putU16(header, 0);  // maximum interpolation gap
    codec.putF32(header, integer ? scale : -scale);
    codec.putU16(header, static_cast<unsigned>(dataStart));
    codec.putU16(header, static_cast<unsigned>(options.analogChannels > 0 ? options.analogSamplesPerFrame : 0));
    codec.putF32(header, take.fps);
    header.resize(core::kC3dBlock, '\0');

    const size_t word = integer ? 2 : 4;
    const size_t frameBytes = (4 * static_cast<size_t>(nm) + static_cast<size_t>(analogPerFrame)) * word;
    bytes.reserve(header.size() + paramSection.size() + frameBytes * static_cast<size_t>(nf) + core::kC3dBlock);
    bytes += header;
    bytes += paramSection;
    auto put = [&](double v) {
      if (integer) {
        const double r = std::round(v);
        if (r < -32768.0 || r > 32767.0)
          throw core::Error("the value " + std::to_string(v) + " does not fit a 16-bit integer");
        codec.putI16(bytes, static_cast<int>(r));
      } else {
        codec.putF32(bytes, v);
      }
    };
    for (int f = 0; f < nf; ++f) {
      const auto& P = take.positions[f];
      for (int m = 0; m < nm; ++m) {
        if (std::isnan(P(m, 0))) {
          put(0);
          put(0);
          put(0);
          put(-1);
        } else {
          for (int k = 0; k < 3; ++k) put(integer ? P(m, k) / scale : P(m, k));
          put(0);  // residual 0: valid, processed (we do not know the cameras or the residual)
        }
      }
      for (int s = 0; s < (options.analogChannels > 0 ? options.analogSamplesPerFrame : 0); ++s)
        for (int c = 0; c < options.analogChannels; ++c) put(options.analogValue ? options.analogValue(f, s, c) : 0.0);
    }
    bytes.resize((bytes.size() + core::kC3dBlock - 1) / core::kC3dBlock * core::kC3dBlock, '\0');
  } catch (const core::Error& e) {
    throw core::Error(path + ": cannot write C3D: " + e.what());
  }
  core::writeFileAtomic(path, bytes);
}

}  // namespace blendmap::test
