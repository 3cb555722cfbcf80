#include "core/formats/take_c3d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "core/formats/c3d_codec.h"
#include "core/formats/c3d_params.h"
#include "core/util/checked.h"
#include "core/util/error.h"
#include "core/util/limits.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string hexByte(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFFu);
  return buf;
}
}  // namespace

Take readTakeC3d(const std::string& path, const TakeLoadOptions& options) {
  C3dInfo info;
  return readTakeC3d(path, options, info);
}

Take readTakeC3d(const std::string& path, const TakeLoadOptions& options, C3dInfo& info) {
  info = C3dInfo{};
  const std::string bytes = readTextFile(path, "take");
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t size = bytes.size();
  if (size < kC3dBlock)
    throw Error(path + ": too short for a C3D file (" + std::to_string(size) +
                " bytes; the header alone is 512); is the file truncated?");
  if (b[1] != 0x50)
    throw Error(path + ": not a C3D file: its second byte is " + hexByte(b[1]) + ", a C3D header has 0x50 there");
  const unsigned paramBlock = b[0];
  if (paramBlock < 2)
    throw Error(path + ": the header points to parameter block " + std::to_string(paramBlock) +
                " (must be 2 or more): the file is corrupt");
  const size_t paramStart = (paramBlock - 1) * kC3dBlock;
  if (paramStart + 4 > size)
    throw Error(path + ": the parameter section (block " + std::to_string(paramBlock) +
                ") lies beyond the end of the file; is the file truncated?");
  const unsigned proc = b[paramStart + 3];
  if (proc < 84 || proc > 86)
    throw Error(path + ": unknown processor type " + std::to_string(proc) +
                " in the parameter section (expected 84 Intel, 85 DEC or 86 MIPS)");
  info.processor = static_cast<C3dProcessor>(proc);
  const C3dCodec codec(info.processor);
  const C3dParams params(path, bytes, codec, paramStart);
  auto numberOr = [&](const char* group, const char* name, double fallback, bool asUnsigned = false) {
    return params.numberOr(group, name, fallback, asUnsigned);
  };
  // Counts may be stored as floats: each must be a whole number in range before it becomes an integer.
  constexpr int64_t kMaxInt = std::numeric_limits<int>::max();
  auto count = [&](double v, const char* name, int64_t lo, int64_t hi) {
    return checkedWholeNumber(v, lo, hi, path + ": " + name);
  };
  const unsigned headerPoints = codec.u16(b + 2), headerAnalog = codec.u16(b + 4);
  const unsigned headerFirst = codec.u16(b + 6), headerLast = codec.u16(b + 8);
  const double headerScale = codec.f32(b + 12);
  const unsigned headerDataStart = codec.u16(b + 16), headerSamples = codec.u16(b + 18);
  const double headerRate = codec.f32(b + 20);

  const int64_t points = count(numberOr("POINT", "USED", headerPoints, true), "POINT:USED", 0, kMaxInt);
  const double scale = numberOr("POINT", "SCALE", headerScale);
  double rate = numberOr("POINT", "RATE", headerRate);
  int64_t dataStart = count(numberOr("POINT", "DATA_START", 0, true), "POINT:DATA_START", 0, kMaxInt);
  if (dataStart <= 0) dataStart = headerDataStart;
  info.scale = scale;
  if (const C3dParam* u = params.find("POINT", "UNITS")) {
    auto s = params.strings(*u);
    if (!s.empty()) info.units = s[0];
  }
  if (points <= 0) throw Error(path + ": the file has no 3-D points (POINT:USED is 0)");
  if (!(scale != 0.0) || !std::isfinite(scale))
    throw Error(path + ": POINT:SCALE is " + std::to_string(scale) +
                "; it must be positive (integer data) or negative (float data)");
  info.storage = scale < 0 ? C3dStorage::Float : C3dStorage::Integer;

  // Frame count: POINT:FRAMES, with the long-take conventions when it says 65535; else the header range.
  int64_t frames = 0;
  int64_t firstFrame = headerFirst;
  if (const C3dParam* p = params.find("POINT", "FRAMES"); p && p->count > 0 && p->type != -1) {
    frames = count(params.number(*p, 0, true), "POINT:FRAMES", 0, kMaxInt);
    if (frames == 65535) {
      const C3dParam* s = params.find("TRIAL", "ACTUAL_START_FIELD");
      const C3dParam* e = params.find("TRIAL", "ACTUAL_END_FIELD");
      if (const C3dParam* l = params.find("POINT", "LONG_FRAMES"); l && l->count > 0 && l->type != -1) {
        frames = count(params.number(*l, 0, true), "POINT:LONG_FRAMES", 0, kMaxInt);
      } else if (s && e && s->count >= 2 && e->count >= 2 && s->type == 2 && e->type == 2) {
        // Two unsigned 16-bit words each: exact in a double, at most 2^32 - 1.
        const auto start = static_cast<int64_t>(params.number(*s, 0, true) + 65536.0 * params.number(*s, 1, true));
        const auto end = static_cast<int64_t>(params.number(*e, 0, true) + 65536.0 * params.number(*e, 1, true));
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
  checkFrameLimit(frames, options.limits, path, "its " + std::to_string(frames) + " frames");

  // Analog samples interleaved after each frame's points.
  int64_t analogValues = 0;
  if (const C3dParam* used = params.find("ANALOG", "USED"); used && used->count > 0 && used->type != -1) {
    info.analogChannels = static_cast<int>(count(params.number(*used, 0, true), "ANALOG:USED", 0, kMaxInt));
    if (info.analogChannels > 0) {
      const double analogRate = numberOr("ANALOG", "RATE", 0.0);
      if (analogRate > 0.0 && rate > 0.0) {
        const double ratio = analogRate / rate;
        const long spf = std::isfinite(ratio) && ratio < 1e9 ? std::lround(ratio) : 0;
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
    analogValues = static_cast<int64_t>(checkedMul(static_cast<size_t>(info.analogChannels),
                                                   static_cast<size_t>(info.analogSamplesPerFrame),
                                                   path + ": ANALOG:USED x analog samples per frame"));
  } else {
    analogValues = headerAnalog;
    info.analogSamplesPerFrame = static_cast<int>(headerSamples);
    info.analogChannels = headerSamples > 0 ? static_cast<int>(headerAnalog / headerSamples) : 0;
  }

  if (!(rate > 0.0) || !std::isfinite(rate)) rate = options.fps;
  if (!(rate > 0.0) || !std::isfinite(rate) || rate > 1e6)
    throw Error(path + ": the file gives no usable frame rate; give a positive --fps");

  const size_t word = info.storage == C3dStorage::Float ? 4 : 2;
  // Sizes in 64 bits, each step checked: a wrapped frame size once divided by zero.
  const std::string sizeWhat = path + ": the frame size (POINT:USED and the analog values)";
  const size_t frameBytes = checkedMul(
      checkedAdd(checkedMul(4, static_cast<size_t>(points), sizeWhat), static_cast<size_t>(analogValues), sizeWhat),
      word, sizeWhat);
  if (dataStart < 2)
    throw Error(path + ": POINT:DATA_START is " + std::to_string(dataStart) +
                " (must be 2 or more): the file is corrupt");
  const size_t dataOffset = checkedMul(static_cast<size_t>(dataStart - 1), kC3dBlock, path + ": POINT:DATA_START");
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
    const C3dParam* p = params.find("POINT", k == 1 ? "LABELS" : "LABELS" + std::to_string(k));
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
  checkMemoryLimit(takeBytes(nf, nm), options.limits, path,
                   "the take (" + std::to_string(nf) + " frames x " + std::to_string(nm) + " points)");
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
      for (double v : {x, y, z})
        if (!coordinateInRange(v))
          throw Error(path + ": frame " + std::to_string(firstFrame + f) + ", marker '" + labels[m] +
                      "': " + coordinateRangeMessage(v));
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

}  // namespace blendmap::core
