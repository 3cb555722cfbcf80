#include "core/util/content_hash.h"

#include <cstring>
#include <fstream>
#include <vector>

#include "core/util/error.h"

namespace blendmap::core {

namespace {
constexpr uint64_t kPrime1 = 0x9E3779B185EBCA87ull;
constexpr uint64_t kPrime2 = 0xC2B2AE3D27D4EB4Full;
constexpr uint64_t kPrime3 = 0x165667B19E3779F9ull;

uint64_t rotl(uint64_t x, int r) {
  return (x << r) | (x >> (64 - r));
}
uint64_t load64(const unsigned char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];  // little-endian whatever the machine
  return v;
}
uint64_t round(uint64_t acc, uint64_t input) {
  return rotl(acc + input * kPrime2, 31) * kPrime1;
}
uint64_t avalanche(uint64_t h) {
  h ^= h >> 33;
  h *= kPrime2;
  h ^= h >> 29;
  h *= kPrime3;
  h ^= h >> 32;
  return h;
}
}  // namespace

void ContentHash::block(const unsigned char* p) {
  for (int i = 0; i < 4; ++i) lanes_[i] = round(lanes_[i], load64(p + 8 * i));
}

void ContentHash::add(const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  total_ += bytes;
  if (buffered_) {
    const size_t take = std::min(bytes, sizeof(buffer_) - buffered_);
    std::memcpy(buffer_ + buffered_, p, take);
    buffered_ += take, p += take, bytes -= take;
    if (buffered_ < sizeof(buffer_)) return;
    block(buffer_);
    buffered_ = 0;
  }
  for (; bytes >= 32; p += 32, bytes -= 32) block(p);
  std::memcpy(buffer_, p, bytes);
  buffered_ = bytes;
}

void ContentHash::addField(std::string_view text) {
  unsigned char len[8];
  uint64_t n = text.size();
  for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>(n >> (8 * i));
  add(len, 8);
  add(text);
}

void ContentHash::addFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot be read (to hash its contents)");
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize got = in.gcount();
    if (got > 0) add(buf.data(), static_cast<size_t>(got));
  }
  if (in.bad()) throw Error(path + ": read error while hashing its contents");
}

uint64_t ContentHash::value() const {
  uint64_t h = rotl(lanes_[0], 1) + rotl(lanes_[1], 7) + rotl(lanes_[2], 12) + rotl(lanes_[3], 18);
  for (uint64_t lane : lanes_) h = (h ^ round(0, lane)) * kPrime1 + kPrime3;
  h += total_;
  size_t i = 0;
  for (; i + 8 <= buffered_; i += 8) h = rotl(h ^ round(0, load64(buffer_ + i)), 27) * kPrime1 + kPrime3;
  for (; i < buffered_; ++i) h = rotl(h ^ (buffer_[i] * kPrime3), 11) * kPrime1;
  return avalanche(h);
}

std::string ContentHash::hex() const {
  return hashHex(value());
}

uint64_t hashBytes(std::string_view text) {
  ContentHash h;
  h.add(text);
  return h.value();
}

std::string hashHex(uint64_t h) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[i] = digits[h & 15];
  return s;
}

}  // namespace blendmap::core
