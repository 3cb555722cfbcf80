#pragma once
// A 64-bit content hash for cache keys and "has this input changed" checks (the rig cache, batch resume).
//
// Not cryptographic: it detects changed files, it does not resist an adversary who crafts collisions. The value is
// stable across runs, platforms and versions of blendmap (little-endian words, fixed constants), so hashes recorded
// in files (report.json's batch.input_hash, the rig cache's key) stay comparable. About 4 GB/s on one core.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace blendmap::core {

/// Incremental hash: feed bytes in any pieces, read value() at any time. Feeding "ab" then "c" gives the same value
/// as feeding "abc"; every piece is also length-delimited by the caller when order matters (addField).
class ContentHash {
 public:
  /// Adds raw bytes.
  void add(const void* data, size_t bytes);
  void add(std::string_view text) { add(text.data(), text.size()); }
  /// Adds a field: its length, then its bytes, so ("ab", "c") and ("a", "bc") hash differently.
  void addField(std::string_view text);
  /// Adds the bytes of a file, read in blocks; throws Error naming the path when it cannot be read.
  void addFile(const std::string& path);
  /// The hash of everything added so far.
  uint64_t value() const;
  /// value() as 16 lower-case hex digits.
  std::string hex() const;

 private:
  void block(const unsigned char* p);
  uint64_t lanes_[4] = {0x9E3779B97F4A7C15ull, 0xC2B2AE3D27D4EB4Full, 0x165667B19E3779F9ull, 0x27D4EB2F165667C5ull};
  unsigned char buffer_[32] = {};
  size_t buffered_ = 0;
  uint64_t total_ = 0;
};

/// The hash of one string (a ContentHash fed `text`).
uint64_t hashBytes(std::string_view text);
/// 16 lower-case hex digits.
std::string hashHex(uint64_t h);

}  // namespace blendmap::core
