#include "core/formats/rig_cache.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/util/atomic_file.h"
#include "core/util/content_hash.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace fs = std::filesystem;

namespace blendmap::core {

namespace {

constexpr char kMagic[8] = {'B', 'L', 'M', 'R', 'I', 'G', '\r', '\n'};
constexpr uint32_t kVersion = 1;
constexpr size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8 + 8;

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void bytes(const void* p, size_t n) { out.append(static_cast<const char*>(p), n); }
  void text(const std::string& s) {
    pod<uint64_t>(s.size());
    out += s;
  }
  std::string out;
};

/// Reads what Writer wrote from a file, hashing every byte it reads; every read is bounds-checked against the
/// payload's size and throws a plain std::runtime_error (never shown to the user: it only means "rebuild"). Reading
/// straight into the rig's matrices (no copy of the whole entry) keeps a warm load to one pass over its bytes.
class Reader {
 public:
  Reader(std::FILE* f, uint64_t bytes) : f_(f), left_(bytes) {}
  template <class T>
  T pod() {
    T v;
    bytes(&v, sizeof(T));
    return v;
  }
  void bytes(void* dst, size_t n) {
    if (n > left_) throw std::runtime_error("truncated");
    if (n && std::fread(dst, 1, n, f_) != n) throw std::runtime_error("truncated");
    hash_.add(dst, n);
    left_ -= n;
  }
  std::string text() {
    const uint64_t n = pod<uint64_t>();
    if (n > left_) throw std::runtime_error("truncated");
    std::string s(n, '\0');
    bytes(s.data(), n);
    return s;
  }
  /// A count of items of `itemBytes` each that must still fit in the remaining bytes.
  uint64_t count(size_t itemBytes) {
    const uint64_t n = pod<uint64_t>();
    if (itemBytes && n > left_ / itemBytes) throw std::runtime_error("truncated");
    return n;
  }
  bool atEnd() const { return left_ == 0; }
  /// Reads (and hashes) whatever is left, so that the payload's hash can be checked after a failed parse.
  void drain() {
    char buf[1 << 16];
    while (left_) {
      const size_t n = std::fread(buf, 1, std::min<uint64_t>(left_, sizeof buf), f_);
      if (n == 0) return;
      hash_.add(buf, n);
      left_ -= n;
    }
  }
  uint64_t hash() const { return hash_.value(); }

 private:
  std::FILE* f_;
  uint64_t left_;
  ContentHash hash_;
};

std::string payloadOf(const Rig& rig) {
  Writer w;
  w.text(rig.neutralName);
  w.pod<uint64_t>(rig.poseNames.size());
  for (const auto& n : rig.poseNames) w.text(n);
  w.pod<uint64_t>(static_cast<uint64_t>(rig.neutral.rows()));
  w.bytes(rig.neutral.data(), sizeof(double) * rig.neutral.size());
  for (const auto& d : rig.deltas) w.bytes(d.data(), sizeof(double) * d.size());
  w.pod<uint64_t>(rig.faceOffsets.size());
  w.bytes(rig.faceOffsets.data(), sizeof(int) * rig.faceOffsets.size());
  w.pod<uint64_t>(rig.faceIndices.size());
  w.bytes(rig.faceIndices.data(), sizeof(int) * rig.faceIndices.size());
  w.pod<int32_t>(rig.meshDefects.refusedFaces);
  w.pod<int32_t>(rig.meshDefects.degenerateFaces);
  w.pod<int32_t>(rig.weldedVertices);
  return std::move(w.out);
}

Rig rigOfPayload(Reader& r) {
  Rig rig;
  rig.neutralName = r.text();
  const uint64_t poses = r.count(8);
  for (uint64_t i = 0; i < poses; ++i) rig.poseNames.push_back(r.text());
  const uint64_t rows = r.count(3 * sizeof(double) * (poses + 1));
  rig.neutral.resize(static_cast<Eigen::Index>(rows), 3);
  r.bytes(rig.neutral.data(), sizeof(double) * rig.neutral.size());
  rig.deltas.resize(poses);
  for (auto& d : rig.deltas) {
    d.resize(static_cast<Eigen::Index>(rows), 3);
    r.bytes(d.data(), sizeof(double) * d.size());
  }
  rig.faceOffsets.resize(r.count(sizeof(int)));
  r.bytes(rig.faceOffsets.data(), sizeof(int) * rig.faceOffsets.size());
  rig.faceIndices.resize(r.count(sizeof(int)));
  r.bytes(rig.faceIndices.data(), sizeof(int) * rig.faceIndices.size());
  rig.meshDefects.refusedFaces = r.pod<int32_t>();
  rig.meshDefects.degenerateFaces = r.pod<int32_t>();
  rig.weldedVertices = r.pod<int32_t>();
  if (!r.atEnd()) throw std::runtime_error("trailing bytes");
  return rig;
}

/// Closes a FILE* when it goes.
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

/// The rig in a cache entry, or false with the reason it cannot be trusted.
bool readEntry(const std::string& file, uint64_t key, Rig& rig, std::string& reason) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(file.c_str(), "rb"));
  if (!f || std::fseek(f.get(), 0, SEEK_END) != 0) {
    reason = "unreadable";
    return false;
  }
  const long fileSize = std::ftell(f.get());
  std::rewind(f.get());
  unsigned char header[kHeaderBytes];
  if (fileSize < static_cast<long>(kHeaderBytes) || std::fread(header, 1, kHeaderBytes, f.get()) != kHeaderBytes) {
    reason = "truncated header";
    return false;
  }
  auto field = [&](size_t offset, auto v) {
    std::memcpy(&v, header + offset, sizeof v);
    return v;
  };
  if (std::memcmp(header, kMagic, 8) != 0) {
    reason = "wrong magic";
    return false;
  }
  if (field(8, uint32_t{}) != kVersion) {
    reason = "another format version";
    return false;
  }
  if (field(16, uint64_t{}) != key) {
    reason = "key mismatch";
    return false;
  }
  const uint64_t size = field(24, uint64_t{}), hash = field(32, uint64_t{});
  const uint64_t actual = static_cast<uint64_t>(fileSize) - kHeaderBytes;
  if (size != actual) {
    reason = size > actual ? "truncated" : "trailing bytes";
    return false;
  }
  Reader r(f.get(), size);
  std::string parseError;
  try {
    rig = rigOfPayload(r);
  } catch (const std::exception& e) {
    parseError = e.what();
    r.drain();
  }
  if (r.hash() != hash) {
    reason = "payload hash mismatch";
    return false;
  }
  try {
    if (!parseError.empty()) throw std::runtime_error(parseError);
    rig.validate(file);
  } catch (const std::exception& e) {
    reason = std::string("inconsistent: ") + e.what();
    return false;
  }
  return true;
}

uint64_t contentKey(const std::string& path) {
  ContentHash h;
  h.addField("blendmap rig cache");
  h.addField(std::to_string(kVersion));
  std::error_code ec;
  const fs::path base = fs::is_directory(path, ec) ? fs::path(path) : fs::path(path).parent_path();
  for (const std::string& f : rigSourceFiles(path)) {
    // Names matter (pose names are file stems), the folder's own place does not (a moved rig keeps its entry).
    h.addField(fs::path(f).lexically_normal().lexically_relative(base.lexically_normal()).generic_string());
    h.addField(std::to_string(fs::file_size(f, ec)));
    h.addFile(f);
  }
  return h.value();
}

}  // namespace

std::string defaultRigCacheDir() {
  if (const char* d = std::getenv("BLENDMAP_CACHE_DIR")) {
    const std::string s = d;
    return s == "off" ? std::string() : s;
  }
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/blendmap";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/blendmap";
  return {};
}

std::string rigContentKey(const std::string& path) {
  return hashHex(contentKey(path));
}

Rig loadRigCached(const std::string& path, const RigLoadOptions& options, const RigCacheOptions& cache,
                  RigCacheStatus* status) {
  RigCacheStatus local;
  RigCacheStatus& st = status ? *status : local;
  st = RigCacheStatus{};
  std::error_code ec;
  const bool gltfText = fileExtension(path) == "gltf" && !fs::is_directory(path, ec);
  if (cache.dir.empty() || gltfText) return loadRig(path, options);
  const uint64_t key = cache.key.size() == 16 ? std::stoull(cache.key, nullptr, 16) : contentKey(path);
  st.file = (fs::path(cache.dir) / ("rig-" + hashHex(key) + ".bin")).string();
  if (fs::exists(st.file, ec)) {
    // The entry holds the rig's arrays as they are in memory: its size is the memory the rig takes.
    checkMemoryLimit(static_cast<double>(fs::file_size(st.file, ec)), options.limits, path, "the cached rig");
    Rig rig;
    if (readEntry(st.file, key, rig, st.reason)) {
      rig.source = path;
      st.outcome = RigCacheStatus::Outcome::Hit;
      if (options.progress && !options.progress(1, 1)) throw Cancelled();
      return rig;
    }
    st.outcome = RigCacheStatus::Outcome::Rebuilt;
  } else {
    st.outcome = RigCacheStatus::Outcome::Miss;
  }
  Rig rig = loadRig(path, options);
  try {
    fs::create_directories(cache.dir, ec);
    const std::string payload = payloadOf(rig);
    Writer header;
    header.bytes(kMagic, 8);
    header.pod<uint32_t>(kVersion);
    header.pod<uint32_t>(0);
    header.pod<uint64_t>(key);
    header.pod<uint64_t>(payload.size());
    header.pod<uint64_t>(hashBytes(payload));
    writeFileAtomic(st.file, [&](std::ostream& o) {
      o.write(header.out.data(), static_cast<std::streamsize>(header.out.size()));
      o.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    });
    st.written = true;
  } catch (const std::exception&) {
    // A cache that cannot be written costs the speed-up only.
  }
  return rig;
}

}  // namespace blendmap::core
