#pragma once
// The number encodings of C3D files (C3D User Guide, c3d.org): the processor type in the parameter section fixes
// how every 16-bit word and every float of the file is stored:
//   84 Intel  little-endian integers, IEEE floats;
//   85 DEC    little-endian integers, VAX F floats (word-swapped, exponent bias 128 with a 0.1f mantissa, i.e. a
//             quarter of the same bits read as IEEE);
//   86 MIPS   big-endian integers (SGI), IEEE floats.
// C3dCodec reads and writes single values; the reader (take_c3d.h), the parameter section (c3d_params.h) and the
// test suite's writer all go through it, so one encoding table serves them all.

#include <cstddef>
#include <cstdint>
#include <string>

namespace blendmap::core {

/// C3D files are sequences of 512-byte blocks.
inline constexpr size_t kC3dBlock = 512;

enum class C3dProcessor { Intel = 84, Dec = 85, Mips = 86 };
enum class C3dStorage { Integer, Float };

class C3dCodec {
 public:
  explicit C3dCodec(C3dProcessor p) : p_(p) {}
  C3dProcessor processor() const { return p_; }
  bool bigEndian() const { return p_ == C3dProcessor::Mips; }

  uint16_t u16(const unsigned char* b) const;
  int16_t i16(const unsigned char* b) const { return static_cast<int16_t>(u16(b)); }
  /// A stored float as a double (DEC: VAX F; a VAX "reserved operand" decodes to NaN).
  double f32(const unsigned char* b) const;

  void putU16(std::string& out, unsigned v) const;
  void putI16(std::string& out, int v) const { putU16(out, static_cast<uint16_t>(static_cast<int16_t>(v))); }
  /// Appends a float; throws Error when the value does not fit a DEC float.
  void putF32(std::string& out, double value) const;

 private:
  C3dProcessor p_;
};

/// DEC (VAX F) float conversion on the four bytes as stored in the file; exposed for tests.
double decodeDecFloat(const unsigned char bytes[4]);
/// Encodes a float into VAX F bytes; zero and values too small for VAX F become 0; false when too large.
bool encodeDecFloat(float value, unsigned char bytes[4]);

}  // namespace blendmap::core
