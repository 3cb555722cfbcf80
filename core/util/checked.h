#pragma once
// Overflow-checked size arithmetic and range-checked double -> integer conversions.
//
// Sizes and counts read from files (a C3D point count stored as a float, a PC2 header's points x samples) must never
// wrap or hit undefined behaviour: a product that overflows, or a value outside the target integer's range, is an
// Error naming what it was, so the reader can say which file and field is wrong instead of allocating a wrapped
// size or dividing by zero.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/util/error.h"

namespace blendmap::core {

/// a * b, or false when the product does not fit a size_t.
inline bool multiplyFits(size_t a, size_t b, size_t& out) {
  return !__builtin_mul_overflow(a, b, &out);
}

/// a * b; throws Error("<what> overflows ...") when the product does not fit a size_t.
inline size_t checkedMul(size_t a, size_t b, const std::string& what) {
  size_t out;
  if (!multiplyFits(a, b, out))
    throw Error(what + ": " + std::to_string(a) + " x " + std::to_string(b) + " overflows a 64-bit size");
  return out;
}

/// a + b; throws Error when the sum does not fit a size_t.
inline size_t checkedAdd(size_t a, size_t b, const std::string& what) {
  size_t out;
  if (__builtin_add_overflow(a, b, &out))
    throw Error(what + ": " + std::to_string(a) + " + " + std::to_string(b) + " overflows a 64-bit size");
  return out;
}

/// `v` as an integer when it is finite, whole (within 1e-6, for counts stored as floats) and in [lo, hi].
inline bool wholeNumberIn(double v, int64_t lo, int64_t hi, int64_t& out) {
  if (!std::isfinite(v)) return false;
  const double r = std::round(v);
  if (std::abs(v - r) > 1e-6 * std::max(1.0, std::abs(r))) return false;
  // The range test on doubles comes first: converting an out-of-range double is undefined behaviour (and 2^63,
  // what INT64_MAX becomes as a double, is out of range).
  if (!(r >= static_cast<double>(lo) && r <= static_cast<double>(hi) && std::abs(r) < 9.2e18)) return false;
  out = static_cast<int64_t>(r);
  return out >= lo && out <= hi;
}

/// Same, throwing Error("<what> is <v>; expected a whole number from lo to hi").
inline int64_t checkedWholeNumber(double v, int64_t lo, int64_t hi, const std::string& what) {
  int64_t out;
  if (!wholeNumberIn(v, lo, hi, out)) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    throw Error(what + " is " + buf + "; expected a whole number from " + std::to_string(lo) + " to " +
                std::to_string(hi));
  }
  return out;
}

}  // namespace blendmap::core
