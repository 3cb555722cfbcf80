#include "core/formats/take_c3d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
constexpr size_t kBlock = 512;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string hexByte(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFFu);
  return buf;
}

std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

std::string trimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
  return s;
}

/// The number encoding of one processor type.
class Codec {
 public:
  explicit Codec(C3dProcessor p) : p_(p) {}
  bool bigEndian() const { return p_ == C3dProcessor::Mips; }

  uint16_t u16(const unsigned char* b) const {
    return bigEndian() ? static_cast<uint16_t>(b[0] << 8 | b[1]) : static_cast<uint16_t>(b[0] | b[1] << 8);
  }
  int16_t i16(const unsigned char* b) const { return static_cast<int16_t>(u16(b)); }
  double f32(const unsigned char* b) const {
    if (p_ == C3dProcessor::Dec) return decodeDecFloat(b);
    uint32_t u = bigEndian() ? (uint32_t{b[0]} << 24 | uint32_t{b[1]} << 16 | uint32_t{b[2]} << 8 | b[3])
                             : (uint32_t{b[3]} << 24 | uint32_t{b[2]} << 16 | uint32_t{b[1]} << 8 | b[0]);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }

  void putU16(std::string& out, unsigned v) const {
    const char lo = static_cast<char>(v & 0xFF), hi = static_cast<char>((v >> 8) & 0xFF);
    if (bigEndian()) {
      out += hi;
      out += lo;
    } else {
      out += lo;
      out += hi;
    }
  }
  void putI16(std::string& out, int v) const { putU16(out, static_cast<uint16_t>(static_cast<int16_t>(v))); }
  void putF32(std::string& out, double value) const {
    const float f = static_cast<float>(value);
    unsigned char b[4];
    if (p_ == C3dProcessor::Dec) {
      if (!encodeDecFloat(f, b)) throw Error("the value " + std::to_string(value) + " is too large for a DEC float");
    } else {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      for (int k = 0; k < 4; ++k) b[bigEndian() ? 3 - k : k] = static_cast<unsigned char>((u >> (8 * k)) & 0xFF);
    }
    out.append(reinterpret_cast<const char*>(b), 4);
  }

 private:
  C3dProcessor p_;
};

struct Param {
  int group = 0;
  std::string name;
  int type = 0;  ///< -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  size_t data = 0;  ///< byte offset in the file
  size_t count() const {
    size_t n = 1;
    for (int d : dims) n *= static_cast<size_t>(d);
    return n;
  }
};

class Params {
 public:
  Params(const std::string& path, const std::string& bytes, const Codec& codec, size_t start)
      : path_(path), bytes_(bytes), codec_(codec) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
    const size_t size = bytes.size();
    auto truncated = [&](const std::string& what) {
      return Error(path + ": the parameter section is cut short (" + what + " at byte " + std::to_string(start) +
                   " runs past the end of the file); is the file truncated?");
    };
    size_t p = start + 4;
    for (int guard = 0; guard < 100000; ++guard) {
      if (p + 2 > size) throw truncated("a parameter record");
      const int nameLen = std::abs(static_cast<int>(static_cast<int8_t>(b[p])));
      const int id = static_cast<int8_t>(b[p + 1]);
      if (nameLen == 0 || id == 0) return;
      const size_t offPos = p + 2 + static_cast<size_t>(nameLen);
      if (offPos + 2 > size) throw truncated("a parameter name");
      std::string name = upper(std::string(bytes, p + 2, static_cast<size_t>(nameLen)));
      const int offset = codec.i16(b + offPos);
      if (id < 0) {
        groups_[-id] = name;
      } else {
        size_t q = offPos + 2;
        if (q + 2 > size) throw truncated("parameter " + name);
        Param prm;
        prm.group = id;
        prm.name = name;
        prm.type = static_cast<int8_t>(b[q]);
        const int nd = b[q + 1];
        q += 2;
        if (prm.type != -1 && prm.type != 1 && prm.type != 2 && prm.type != 4)
          throw Error(path + ": parameter " + name + " has element size " + std::to_string(prm.type) +
                      " (expected -1, 1, 2 or 4): the parameter section is corrupt");
        if (q + static_cast<size_t>(nd) > size) throw truncated("parameter " + name);
        for (int d = 0; d < nd; ++d) prm.dims.push_back(b[q + static_cast<size_t>(d)]);
        q += static_cast<size_t>(nd);
        prm.data = q;
        if (q + prm.count() * static_cast<size_t>(std::abs(prm.type)) > size) throw truncated("parameter " + name);
        params_.push_back(std::move(prm));
      }
      if (offset == 0) return;
      if (offset < 2)
        throw Error(path + ": the parameter record " + name + " points backwards (offset " + std::to_string(offset) +
                    "): the parameter section is corrupt");
      p = offPos + static_cast<size_t>(offset);
    }
    throw Error(path + ": too many parameter records: the parameter section is corrupt");
  }

  const Param* find(const std::string& group, const std::string& name) const {
    for (const auto& p : params_) {
      if (p.name != name) continue;
      auto g = groups_.find(p.group);
      if (g != groups_.end() && g->second == group) return &p;
    }
    return nullptr;
  }

  /// Element i as a number; int16 read as unsigned when `asUnsigned`.
  double number(const Param& p, size_t i, bool asUnsigned = false) const {
    if (i >= p.count() || p.type == -1)
      throw Error(path_ + ": parameter " + groupName(p) + ":" + p.name + " is not a number (or has too few values)");
    const auto* b = reinterpret_cast<const unsigned char*>(bytes_.data()) + p.data;
    switch (p.type) {
      case 1:
        return b[i];
      case 2:
        return asUnsigned ? codec_.u16(b + 2 * i) : codec_.i16(b + 2 * i);
      default:
        return codec_.f32(b + 4 * i);
    }
  }
  /// A character parameter as strings: dims [len] is one string, [len, n] is n strings; trailing spaces trimmed.
  std::vector<std::string> strings(const Param& p) const {
    std::vector<std::string> out;
    if (p.type != -1) return out;
    const size_t len = p.dims.empty() ? 1 : static_cast<size_t>(p.dims[0]);
    const size_t n = len == 0 ? 0 : p.count() / len;
    for (size_t k = 0; k < n; ++k) out.push_back(trimRight(bytes_.substr(p.data + k * len, len)));
    return out;
  }
  std::string groupName(const Param& p) const {
    auto g = groups_.find(p.group);
    return g == groups_.end() ? "?" : g->second;
  }

 private:
  const std::string& path_;
  const std::string& bytes_;
  const Codec& codec_;
  std::unordered_map<int, std::string> groups_;
  std::vector<Param> params_;
};

/// Builds a parameter section.
class ParamWriter {
 public:
  explicit ParamWriter(const Codec& codec) : codec_(codec) {}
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
    out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
    blocks = static_cast<int>(out.size() / kBlock);
    out[2] = static_cast<char>(blocks);
    return out;
  }

 private:
  static void dims(std::string& rest, const std::vector<int>& d) {
    for (int v : d)
      if (v < 0 || v > 255) throw Error("a parameter dimension of " + std::to_string(v) + " exceeds C3D's 255");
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
  const Codec& codec_;
  std::string body_;
  size_t lastOffset_ = std::string::npos;
};
}  // namespace

double decodeDecFloat(const unsigned char b[4]) {
  // VAX F: the first 16-bit word (little-endian) holds sign, 8 exponent bits and the top 7 fraction bits, the
  // second word the low 16 fraction bits; value = 0.1f (binary) x 2^(exponent - 128) = 1.f x 2^(exponent - 129).
  const uint32_t hiWord = uint32_t{b[0]} | uint32_t{b[1]} << 8;
  const uint32_t loWord = uint32_t{b[2]} | uint32_t{b[3]} << 8;
  const uint32_t v = hiWord << 16 | loWord;
  const bool negative = (v >> 31) != 0;
  const int exponent = static_cast<int>((v >> 23) & 0xFF);
  const uint32_t fraction = v & 0x7FFFFF;
  if (exponent == 0) return negative ? kNaN : 0.0;  // sign set with exponent 0 is VAX's "reserved operand"
  const double magnitude = std::ldexp(1.0 + static_cast<double>(fraction) / 8388608.0, exponent - 129);
  return negative ? -magnitude : magnitude;
}

bool encodeDecFloat(float value, unsigned char b[4]) {
  std::memset(b, 0, 4);
  if (!std::isfinite(value)) return false;
  if (value == 0.0f) return true;
  int e;
  const double m = std::frexp(std::abs(static_cast<double>(value)), &e);  // |value| = m 2^e, m in [0.5, 1)
  const int exponent = e + 128;
  if (exponent > 255) return false;
  if (exponent < 1) return true;                               // below VAX F's range: zero
  const auto mant = static_cast<uint32_t>(std::ldexp(m, 24));  // 24 significant bits, the top one implicit
  const uint32_t v = (value < 0 ? 1u << 31 : 0u) | static_cast<uint32_t>(exponent) << 23 | (mant & 0x7FFFFF);
  const uint32_t hiWord = v >> 16, loWord = v & 0xFFFF;
  b[0] = static_cast<unsigned char>(hiWord & 0xFF);
  b[1] = static_cast<unsigned char>(hiWord >> 8);
  b[2] = static_cast<unsigned char>(loWord & 0xFF);
  b[3] = static_cast<unsigned char>(loWord >> 8);
  return true;
}

Take readTakeC3d(const std::string& path, const TakeLoadOptions& options) {
  C3dInfo info;
  return readTakeC3d(path, options, info);
}

Take readTakeC3d(const std::string& path, const TakeLoadOptions& options, C3dInfo& info) {
  info = C3dInfo{};
  const std::string bytes = readTextFile(path, "take");
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t size = bytes.size();
  if (size < kBlock)
    throw Error(path + ": too short for a C3D file (" + std::to_string(size) +
                " bytes; the header alone is 512); is the file truncated?");
  if (b[1] != 0x50)
    throw Error(path + ": not a C3D file: its second byte is " + hexByte(b[1]) + ", a C3D header has 0x50 there");
  const unsigned paramBlock = b[0];
  if (paramBlock < 2)
    throw Error(path + ": the header points to parameter block " + std::to_string(paramBlock) +
                " (must be 2 or more): the file is corrupt");
  const size_t paramStart = (paramBlock - 1) * kBlock;
  if (paramStart + 4 > size)
    throw Error(path + ": the parameter section (block " + std::to_string(paramBlock) +
                ") lies beyond the end of the file; is the file truncated?");
  const unsigned proc = b[paramStart + 3];
  if (proc < 84 || proc > 86)
    throw Error(path + ": unknown processor type " + std::to_string(proc) +
                " in the parameter section (expected 84 Intel, 85 DEC or 86 MIPS)");
  info.processor = static_cast<C3dProcessor>(proc);
  const Codec codec(info.processor);
  const Params params(path, bytes, codec, paramStart);

  auto numberOr = [&](const char* group, const char* name, double fallback, bool asUnsigned = false) {
    const Param* p = params.find(group, name);
    return p && p->count() > 0 && p->type != -1 ? params.number(*p, 0, asUnsigned) : fallback;
  };
  const unsigned headerPoints = codec.u16(b + 2), headerAnalog = codec.u16(b + 4);
  const unsigned headerFirst = codec.u16(b + 6), headerLast = codec.u16(b + 8);
  const double headerScale = codec.f32(b + 12);
  const unsigned headerDataStart = codec.u16(b + 16), headerSamples = codec.u16(b + 18);
  const double headerRate = codec.f32(b + 20);

  const long points = std::lround(numberOr("POINT", "USED", headerPoints, true));
  const double scale = numberOr("POINT", "SCALE", headerScale);
  double rate = numberOr("POINT", "RATE", headerRate);
  long dataStart = std::lround(numberOr("POINT", "DATA_START", 0, true));
  if (dataStart <= 0) dataStart = headerDataStart;
  info.scale = scale;
  if (const Param* u = params.find("POINT", "UNITS")) {
    auto s = params.strings(*u);
    if (!s.empty()) info.units = s[0];
  }
  if (points <= 0) throw Error(path + ": the file has no 3-D points (POINT:USED is 0)");
  if (!(scale != 0.0) || !std::isfinite(scale))
    throw Error(path + ": POINT:SCALE is " + std::to_string(scale) +
                "; it must be positive (integer data) or negative (float data)");
  info.storage = scale < 0 ? C3dStorage::Float : C3dStorage::Integer;

  // Frame count: POINT:FRAMES, with the long-take conventions when it says 65535; else the header range.
  long frames = 0;
  long firstFrame = headerFirst;
  if (const Param* p = params.find("POINT", "FRAMES"); p && p->count() > 0 && p->type != -1) {
    frames = std::lround(params.number(*p, 0, true));
    if (frames == 65535) {
      const Param* s = params.find("TRIAL", "ACTUAL_START_FIELD");
      const Param* e = params.find("TRIAL", "ACTUAL_END_FIELD");
      if (const Param* l = params.find("POINT", "LONG_FRAMES"); l && l->count() > 0 && l->type != -1) {
        frames = std::lround(params.number(*l, 0, true));
      } else if (s && e && s->count() >= 2 && e->count() >= 2 && s->type == 2 && e->type == 2) {
        const long start = std::lround(params.number(*s, 0, true) + 65536.0 * params.number(*s, 1, true));
        const long end = std::lround(params.number(*e, 0, true) + 65536.0 * params.number(*e, 1, true));
        if (end >= start) {
          frames = end - start + 1;
          firstFrame = start;
        }
      }
    }
  } else if (headerLast >= headerFirst) {
    frames = static_cast<long>(headerLast) - static_cast<long>(headerFirst) + 1;
  }
  if (frames <= 0) throw Error(path + ": the file has no frames (POINT:FRAMES is 0)");
  if (frames > 50'000'000) throw Error(path + ": the frame count " + std::to_string(frames) + " is not plausible");

  // Analog samples interleaved after each frame's points.
  long analogValues = 0;
  if (const Param* used = params.find("ANALOG", "USED"); used && used->count() > 0 && used->type != -1) {
    info.analogChannels = static_cast<int>(std::lround(params.number(*used, 0, true)));
    if (info.analogChannels > 0) {
      const double analogRate = numberOr("ANALOG", "RATE", 0.0);
      if (analogRate > 0.0 && rate > 0.0) {
        const double ratio = analogRate / rate;
        const long spf = std::lround(ratio);
        if (spf < 1 || std::abs(ratio - static_cast<double>(spf)) > 1e-3 * ratio)
          throw Error(path + ": ANALOG:RATE (" + std::to_string(analogRate) +
                      ") is not a whole multiple of POINT:RATE (" + std::to_string(rate) +
                      "); cannot tell how many analog samples each frame holds");
        info.analogSamplesPerFrame = static_cast<int>(spf);
      } else if (headerSamples > 0) {
        info.analogSamplesPerFrame = static_cast<int>(headerSamples);
      } else {
        throw Error(path + ": ANALOG:USED is " + std::to_string(info.analogChannels) +
                    " but neither ANALOG:RATE nor the header says how many analog samples each frame holds");
      }
    }
    analogValues = static_cast<long>(info.analogChannels) * info.analogSamplesPerFrame;
  } else {
    analogValues = headerAnalog;
    info.analogSamplesPerFrame = static_cast<int>(headerSamples);
    info.analogChannels = headerSamples > 0 ? static_cast<int>(headerAnalog / headerSamples) : 0;
  }

  if (!(rate > 0.0) || !std::isfinite(rate)) rate = options.fps;
  if (!(rate > 0.0) || !std::isfinite(rate) || rate > 1e6)
    throw Error(path + ": the file gives no usable frame rate; give a positive --fps");

  const size_t word = info.storage == C3dStorage::Float ? 4 : 2;
  const size_t frameBytes = (4 * static_cast<size_t>(points) + static_cast<size_t>(analogValues)) * word;
  if (dataStart < 2)
    throw Error(path + ": POINT:DATA_START is " + std::to_string(dataStart) +
                " (must be 2 or more): the file is corrupt");
  const size_t dataOffset = static_cast<size_t>(dataStart - 1) * kBlock;
  const size_t available = dataOffset <= size ? (size - dataOffset) / frameBytes : 0;
  if (available < static_cast<size_t>(frames))
    throw Error(path + ": the data section is cut short: " + std::to_string(frames) + " frames of " +
                std::to_string(frameBytes) + " bytes should start at block " + std::to_string(dataStart) +
                ", but the file holds only " + std::to_string(available) + " complete frames; is the file truncated?");
  if (firstFrame + frames > std::numeric_limits<int>::max())
    throw Error(path + ": the frame numbers run past " + std::to_string(std::numeric_limits<int>::max()));

  // Labels: POINT:LABELS, then LABELS2, LABELS3, ... (255 names each at most).
  std::vector<std::string> labels;
  for (int k = 1; static_cast<long>(labels.size()) < points; ++k) {
    const Param* p = params.find("POINT", k == 1 ? "LABELS" : "LABELS" + std::to_string(k));
    if (!p) break;
    for (auto& s : params.strings(*p)) labels.push_back(std::move(s));
  }
  labels.resize(static_cast<size_t>(points));
  std::unordered_map<std::string, int> seen;
  for (size_t m = 0; m < labels.size(); ++m) {
    if (labels[m].empty()) labels[m] = "point" + std::to_string(m + 1);
    if (seen[labels[m]]++ > 0) labels[m] += "#" + std::to_string(m + 1);
  }

  // The samples.
  const int nm = static_cast<int>(points);
  const int nf = static_cast<int>(frames);
  std::vector<Eigen::MatrixXd> positions(nf, Eigen::MatrixXd::Constant(nm, 3, kNaN));
  std::vector<char> anySample(nm, 0);
  for (int f = 0; f < nf; ++f) {
    const unsigned char* fr = b + dataOffset + static_cast<size_t>(f) * frameBytes;
    Eigen::MatrixXd& P = positions[f];
    for (int m = 0; m < nm; ++m) {
      const unsigned char* s = fr + static_cast<size_t>(m) * 4 * word;
      double x, y, z;
      bool valid;
      if (word == 4) {
        x = codec.f32(s);
        y = codec.f32(s + 4);
        z = codec.f32(s + 8);
        valid = codec.f32(s + 12) >= 0.0 && std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      } else {
        x = codec.i16(s) * scale;
        y = codec.i16(s + 2) * scale;
        z = codec.i16(s + 4) * scale;
        valid = codec.i16(s + 6) >= 0;
      }
      if (!valid) continue;
      P(m, 0) = x;
      P(m, 1) = y;
      P(m, 2) = z;
      anySample[m] = 1;
    }
  }

  Take take;
  take.source = path;
  take.fps = rate;
  std::vector<int> keep;
  for (int m = 0; m < nm; ++m) {
    if (anySample[m]) {
      keep.push_back(m);
      take.markerNames.push_back(labels[m]);
    } else {
      info.droppedMarkers.push_back(labels[m]);
    }
  }
  if (keep.empty()) throw Error(path + ": no point has a valid sample in any frame");
  take.frameNumbers.resize(nf);
  for (int f = 0; f < nf; ++f) take.frameNumbers[f] = static_cast<int>(firstFrame) + f;
  if (static_cast<int>(keep.size()) == nm) {
    take.positions = std::move(positions);
  } else {
    take.positions.reserve(nf);
    for (int f = 0; f < nf; ++f) {
      Eigen::MatrixXd P(static_cast<Eigen::Index>(keep.size()), 3);
      for (size_t k = 0; k < keep.size(); ++k) P.row(static_cast<Eigen::Index>(k)) = positions[f].row(keep[k]);
      take.positions.push_back(std::move(P));
    }
  }
  take.validate();
  return take;
}

void writeTakeC3d(const Take& take, const std::string& path, const C3dWriteOptions& options) {
  take.validate();
  const int nm = take.numMarkers(), nf = take.numFrames();
  const long first = take.frameNumbers[0];
  for (int f = 1; f < nf; ++f)
    if (take.frameNumbers[f] != first + f)
      throw Error(path + ": C3D stores consecutive frames, but the take jumps from frame " +
                  std::to_string(take.frameNumbers[f - 1]) + " to " + std::to_string(take.frameNumbers[f]));
  if (first < 0 || first > 65535)
    throw Error(path + ": the first frame number " + std::to_string(first) + " does not fit a C3D header (0..65535)");
  if (nm > 65535) throw Error(path + ": C3D holds at most 65535 points");
  if (options.analogChannels < 0 || options.analogChannels > 255 ||
      (options.analogChannels > 0 && options.analogSamplesPerFrame < 1))
    throw Error(path + ": analog channels must be 0..255 with at least one sample per frame");
  if (options.scale < 0 || !std::isfinite(options.scale))
    throw Error(path + ": the C3D scale must be positive (or 0 for automatic)");

  double maxAbs = 0.0;
  for (const auto& P : take.positions)
    for (int m = 0; m < nm; ++m)
      if (!std::isnan(P(m, 0))) maxAbs = std::max(maxAbs, P.row(m).cwiseAbs().maxCoeff());
  double scale = options.scale > 0 ? options.scale : (maxAbs > 0 ? maxAbs / 32000.0 : 1.0);
  scale = static_cast<float>(scale);  // what the file will hold
  const bool integer = options.storage == C3dStorage::Integer;
  if (integer && maxAbs / scale > 32767.0)
    throw Error(path + ": coordinates up to " + std::to_string(maxAbs) + " do not fit 16-bit integers at scale " +
                std::to_string(scale) + "; use a larger scale or float storage");
  const Codec codec(options.processor);
  const int analogPerFrame = options.analogChannels * (options.analogChannels > 0 ? options.analogSamplesPerFrame : 0);
  const long last = first + nf - 1;

  auto buildParams = [&](int dataStart, int& blocks) {
    ParamWriter w(codec);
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
    if (blocks > 255) throw Error("the parameter section needs more than 255 blocks (too many markers)");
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
    header.resize(kBlock, '\0');

    const size_t word = integer ? 2 : 4;
    const size_t frameBytes = (4 * static_cast<size_t>(nm) + static_cast<size_t>(analogPerFrame)) * word;
    bytes.reserve(header.size() + paramSection.size() + frameBytes * static_cast<size_t>(nf) + kBlock);
    bytes += header;
    bytes += paramSection;
    auto put = [&](double v) {
      if (integer) {
        const double r = std::round(v);
        if (r < -32768.0 || r > 32767.0)
          throw Error("the value " + std::to_string(v) + " does not fit a 16-bit integer");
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
    bytes.resize((bytes.size() + kBlock - 1) / kBlock * kBlock, '\0');
  } catch (const Error& e) {
    throw Error(path + ": cannot write C3D: " + e.what());
  }
  writeFileAtomic(path, bytes);
}

}  // namespace blendmap::core
