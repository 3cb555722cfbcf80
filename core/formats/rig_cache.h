#pragma once
// A binary cache of parsed rigs, so that the second load of a rig of many OBJs (ICT-FaceKit: 58 files, ~5 s to
// parse) is a read of one file.
//
// The cache is a folder of files `rig-<key>.bin`, one per rig content: the key is a ContentHash (util/content_hash.h)
// of the cache format version and of every file the rig is loaded from (rigSourceFiles: names relative to the rig and
// contents), so editing, adding or removing a pose gives a new key and the old entry is never used again. A cache
// file holds a header (magic "BLMRIG\r\n", format version, the key, the payload's size and hash) and the rig's
// neutral name, pose names, neutral, deltas (doubles, bit for bit), faces, mesh defects and welded vertex count, in
// the machine's byte order (an entry from a machine of the other order fails the version check and is rebuilt).
// Reading it checks all of these and the rig's consistency (Rig::validate); a file that is truncated, has another
// magic or version, another key or a payload that does not hash to its header is not trusted: the rig is parsed
// from its files and the entry rewritten (atomically, util/atomic_file.h). A cache that cannot be written (a
// read-only folder) only costs the speed-up. A .gltf (whose buffers may live in other files) bypasses the cache.

#include <string>

#include "core/formats/rig.h"
#include "core/formats/rig_io.h"

namespace blendmap::core {

struct RigCacheOptions {
  /// Cache folder (created when needed). Empty: no cache, loadRigCached is loadRig.
  std::string dir;
  /// The rig's rigContentKey when the caller has computed it already (a batch hashes its inputs), so the files are
  /// not hashed twice; empty: computed here.
  std::string key;
};

/// What loadRigCached did, for messages and tests.
struct RigCacheStatus {
  enum class Outcome { Disabled, Hit, Miss, Rebuilt };
  Outcome outcome = Outcome::Disabled;
  std::string file;      ///< the cache entry's path (empty when disabled)
  std::string reason;    ///< why an entry was rebuilt ("truncated", "wrong magic", ...), empty otherwise
  bool written = false;  ///< a new entry was written
};

/// The default cache folder: $BLENDMAP_CACHE_DIR, else $XDG_CACHE_HOME/blendmap, else $HOME/.cache/blendmap, else ""
/// (no cache). BLENDMAP_CACHE_DIR set to "" or "off" disables the cache.
std::string defaultRigCacheDir();

/// Loads `path` as loadRig does, through the cache in `cache.dir`. The result equals loadRig(path) (same names,
/// same doubles, same faces, `source` = path). Errors of the rig itself are loadRig's; cache problems never fail.
Rig loadRigCached(const std::string& path, const RigLoadOptions& options, const RigCacheOptions& cache,
                  RigCacheStatus* status = nullptr);

/// The cache key of the rig at `path` (hex), hashing its files; what names the cache entry. Throws as loadRig.
std::string rigContentKey(const std::string& path);

}  // namespace blendmap::core
