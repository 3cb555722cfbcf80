#pragma once
// The takes of `blendmap batch`: read from a manifest CSV or found by a folder or glob, each with its output name,
// rig, map and retarget options, and the shard of a Slurm job array each belongs to.
//
// Manifest: a CSV with a header row. Columns `take` (required), `map`, `rig`, `truth` (paths, relative to the
// manifest's folder), `name` (the output folder under --out; default the take's file stem), and any other column
// named after a `retarget` option without its dashes (`solver`, `ks`, `holdout`, `refit`, ...): its value is the
// option's value for that row, an empty field leaves it out, a flag takes 1/true/yes or 0/false/no. Empty lines and
// lines starting with # are skipped. Fields are not quoted (a path with a comma needs a rig.json or a symlink).

#include <string>
#include <utility>
#include <vector>

namespace blendmap::app {

/// One retarget option as words: {"--ks", "0.1"}, {"--refit"}.
using OptionWords = std::vector<std::string>;

struct BatchTake {
  std::string name;       ///< output folder name under --out: letters, digits, '_', '-', '.' (not first)
  std::string takePath;   ///< the take file
  std::string mapPath;    ///< marker map CSV ("" : markers named v<index>)
  std::string rigPath;    ///< rig folder, rig.json, .glb or .fbx
  std::string truthPath;  ///< optional truth PC2
  /// Retarget options, one entry per option, in a canonical order (sorted by name), the manifest's columns over
  /// the command line's.
  std::vector<OptionWords> options;
  std::string origin;  ///< "takes.csv line 3" or the file found by --takes, for messages
};

/// What every take gets unless its manifest row says otherwise.
struct BatchDefaults {
  std::string mapPath, rigPath, truthPath;
  std::vector<OptionWords> options;  ///< from the batch command line
};

/// Splits retarget option words ("--ks 0.1 --refit --kt=0.2") into one entry per option; a word that is not an option
/// and follows none throws UsageError.
std::vector<OptionWords> groupOptionWords(const std::vector<std::string>& words);
/// `base` with the options of `over` replacing those of the same name (and added), sorted by name.
std::vector<OptionWords> mergeOptions(std::vector<OptionWords> base, const std::vector<OptionWords>& over);
/// The options as a flat list of words.
std::vector<std::string> flatten(const std::vector<OptionWords>& options);

/// Reads a manifest (format above). Throws core::Error naming the file and line (unknown column, missing take,
/// a take without a rig).
std::vector<BatchTake> readManifest(const std::string& path, const BatchDefaults& defaults);
/// Takes from a folder (every take file in it: .csv, .trc, .ma, .c3d) or a glob on file names ("dir/*.csv"),
/// sorted by path. Throws core::Error when nothing matches.
std::vector<BatchTake> findTakes(const std::string& pattern, const BatchDefaults& defaults);

/// Checks names (valid, unique) and that every take has a rig; throws core::Error naming the takes at fault.
void checkTakes(const std::vector<BatchTake>& takes);

/// "I/N" -> {I, N}; throws UsageError unless 0 <= I < N.
std::pair<int, int> parseShard(const std::string& text);
/// The takes of shard `index` of `count`: sorted by name, every count-th from `index` (each take in exactly one
/// shard, the same one on every machine for the same list).
std::vector<BatchTake> shardTakes(std::vector<BatchTake> takes, int index, int count);

}  // namespace blendmap::app
