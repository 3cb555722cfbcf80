#include "core/formats/c3d_codec.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "core/util/error.h"

namespace blendmap::core {

uint16_t C3dCodec::u16(const unsigned char* b) const {
  return bigEndian() ? static_cast<uint16_t>(b[0] << 8 | b[1]) : static_cast<uint16_t>(b[0] | b[1] << 8);
}

double C3dCodec::f32(const unsigned char* b) const {
  if (p_ == C3dProcessor::Dec) return decodeDecFloat(b);
  uint32_t u = bigEndian() ? (uint32_t{b[0]} << 24 | uint32_t{b[1]} << 16 | uint32_t{b[2]} << 8 | b[3])
                           : (uint32_t{b[3]} << 24 | uint32_t{b[2]} << 16 | uint32_t{b[1]} << 8 | b[0]);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

void C3dCodec::putU16(std::string& out, unsigned v) const {
  const char lo = static_cast<char>(v & 0xFF), hi = static_cast<char>((v >> 8) & 0xFF);
  if (bigEndian()) {
    out += hi;
    out += lo;
  } else {
    out += lo;
    out += hi;
  }
}

void C3dCodec::putF32(std::string& out, double value) const {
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

double decodeDecFloat(const unsigned char b[4]) {
  // VAX F: the first 16-bit word (little-endian) holds sign, 8 exponent bits and the top 7 fraction bits, the
  // second word the low 16 fraction bits; value = 0.1f (binary) x 2^(exponent - 128) = 1.f x 2^(exponent - 129).
  const uint32_t hiWord = uint32_t{b[0]} | uint32_t{b[1]} << 8;
  const uint32_t loWord = uint32_t{b[2]} | uint32_t{b[3]} << 8;
  const uint32_t v = hiWord << 16 | loWord;
  const bool negative = (v >> 31) != 0;
  const int exponent = static_cast<int>((v >> 23) & 0xFF);
  const uint32_t fraction = v & 0x7FFFFF;
  if (exponent == 0)  // sign set with exponent 0 is VAX's "reserved operand"
    return negative ? std::numeric_limits<double>::quiet_NaN() : 0.0;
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

}  // namespace blendmap::core
