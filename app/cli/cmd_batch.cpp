// blendmap batch: many takes in one process, resumable, shardable over a Slurm job array (issue 15).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "app/batch/batch_summary.h"
#include "app/batch/batch_takes.h"
#include "app/cli/commands.h"
#include "app/cli/progress.h"
#include "app/cli/rig_cache_options.h"
#include "app/cli/solve_options.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/formats/rig_cache.h"
#include "core/pipeline/pipeline.h"
#include "core/util/atomic_file.h"
#include "core/util/content_hash.h"
#include "core/util/error.h"

namespace fs = std::filesystem;

namespace blendmap::app {

namespace {

using Clock = std::chrono::steady_clock;

const std::set<std::string> kValued = {"manifest", "takes", "map",   "rig",      "truth",
                                       "out",      "shard", "merge", "rig-cache"};
const std::set<std::string> kFlags = {"force", "quiet", "no-rig-cache", "help"};

/// Splits the command line into batch's own arguments and the retarget options every take gets.
void splitArgs(const std::vector<std::string>& args, std::vector<std::string>& own, std::vector<std::string>& rest) {
  bool inRetarget = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h") {
      own.push_back(a);
      inRetarget = false;
      continue;
    }
    if (a.rfind("--", 0) == 0) {
      const std::string name = a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
      if (kValued.count(name)) {
        own.push_back(a);
        if (a.find('=') == std::string::npos && i + 1 < args.size()) own.push_back(args[++i]);
        inRetarget = false;
      } else if (kFlags.count(name)) {
        own.push_back(a);
        inRetarget = false;
      } else {
        rest.push_back(a);
        inRetarget = true;
      }
    } else if (inRetarget) {
      rest.push_back(a);
    } else {
      own.push_back(a);  // reported by the parser as unexpected
    }
  }
}

/// The retarget job of `words` (what `blendmap retarget` would make of them); throws UsageError.
core::RetargetJob jobOf(const std::vector<std::string>& words) {
  return retargetJobOf(words, "blendmap batch");
}

void hashFile(core::ContentHash& h, const std::string& path, const char* what) {
  h.addField(path.empty() ? "none" : "file");
  if (path.empty()) return;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw core::Error(path + ": " + what + " not found (or not a file)");
  h.addField(std::to_string(fs::file_size(path, ec)));
  h.addFile(path);
}

/// What decides a take's outputs: its files' contents, the rig's (content key), the options that change results,
/// the tool's version.
std::string inputHash(const BatchTake& t, const std::string& rigKey) {
  core::ContentHash h;
  h.addField("blendmap batch input 1; blendmap 0.1.0");
  hashFile(h, t.takePath, "take");
  hashFile(h, t.mapPath, "marker map");
  hashFile(h, t.truthPath, "truth PC2");
  h.addField(rigKey);
  for (const OptionWords& o : t.options) {
    // Threads and limits do not change a result (threaded BP and unaries are bitwise the serial ones), so a Slurm
    // task's --threads does not make a local rerun redo its takes.
    const std::string name = o.front().substr(0, o.front().find('='));
    if (name == "--threads" || name == "--max-memory" || name == "--max-frames") continue;
    for (const std::string& w : o) h.addField(w);
    if (o.front() == "--preset" && o.size() > 1) hashFile(h, o[1], "preset");
  }
  return h.hex();
}

/// report.json of a finished take with this input hash, or null (missing, another hash, an output file missing).
core::Json upToDate(const std::string& dir, const std::string& hash) {
  std::error_code ec;
  for (const char* f : {"labels.csv", "curves.csv", "mesh.pc2", "report.json"})
    if (!fs::is_regular_file(fs::path(dir) / f, ec)) return {};
  try {
    core::Json report = core::Json::parseFile(dir + "/report.json");
    const core::Json* b = report.isObject() ? report.find("batch") : nullptr;
    const core::Json* h = b && b->isObject() ? b->find("input_hash") : nullptr;
    if (h && h->isString() && h->asString() == hash) return report;
  } catch (const std::exception&) {
  }
  return {};
}

int merge(const std::string& dir, bool quiet) {
  const std::vector<BatchRow> rows = mergeShards(dir);
  writeSummary(dir, rows);
  int failed = 0;
  for (const BatchRow& r : rows) failed += r.status == "failed";
  if (!quiet)
    std::cout << "blendmap batch: merged " << rows.size() << " takes into " << dir << "/summary.csv and summary.md ("
              << failed << " failed)\n";
  if (failed) std::cerr << "blendmap batch: " << failed << " of " << rows.size() << " takes failed (see summary.csv)\n";
  return failed ? 1 : 0;
}

std::string fmtSeconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", s);
  return b;
}

std::string cacheOutcome(const core::RigCacheStatus& s) {
  using O = core::RigCacheStatus::Outcome;
  switch (s.outcome) {
    case O::Disabled:
      return "no rig cache";
    case O::Hit:
      return "from the rig cache";
    case O::Miss:
      return s.written ? "parsed, cached" : "parsed; the cache could not be written";
    case O::Rebuilt:
      return "parsed; the cache entry was rebuilt: " + s.reason;
  }
  return "";
}

}  // namespace

int runBatch(const std::vector<std::string>& args) {
  using namespace options;
  CLI::App a(
      "Retargets many takes: one row of a manifest CSV (or one file of a folder or glob) per take, each into its own\n"
      "folder under --out (labels.csv, curves.csv, mesh.pc2, report.json, as `blendmap retarget`), then summary.csv\n"
      "and summary.md. Every retarget option given here applies to every take; a manifest column named after an\n"
      "option (solver, ks, holdout, ...) sets it per take. A rig is loaded once for all its takes (and cached, see\n"
      "--rig-cache). A take that fails is recorded in the summary and the others go on (exit status 1). A take whose\n"
      "outputs exist with the same input hash (its files' contents and options; report.json's batch.input_hash) is\n"
      "skipped unless --force. --shard I/N runs every N-th take (a Slurm array task); --merge DIR writes the summary\n"
      "of all shards (scripts/slurm/batch.sbatch; README: Many takes).",
      "blendmap batch");
  setSynopsis(a,
              "blendmap batch --manifest takes.csv --out <dir> [--rig <rig>] [--map <map.csv>] [retarget options]\n"
              "                      [--force] [--shard I/N] [--quiet]\n"
              "       blendmap batch --takes 'dir/*.csv' --rig <rig> [--map <map.csv>] --out <dir> ...\n"
              "       blendmap batch --merge <dir>");
  std::string manifest, takesPattern, outDir, shard, mergeDir;
  BatchDefaults defaults;
  bool force = false, quiet = false;
  add(a,
      TextOption{"manifest", "CSV",
                 "one row per take: columns take (required), map, rig, truth, name, and retarget options (ks, "
                 "solver, ...); paths relative to the manifest"},
      manifest);
  add(a, TextOption{"takes", "PATTERN", "instead of --manifest: a folder of takes or a glob ('dir/*.csv')"},
      takesPattern);
  add(a, TextOption{"rig", "PATH", "rig of every take without a rig column"}, defaults.rigPath);
  add(a, TextOption{"map", "PATH", "marker map of every take without a map column"}, defaults.mapPath);
  add(a, TextOption{"truth", "PATH", "truth PC2 of every take without a truth column"}, defaults.truthPath);
  add(a, TextOption{"out", "DIR", "output folder: one folder per take (its name), summary.csv, summary.md"}, outDir);
  add(a, FlagOption{"force", "solve every take, also those whose outputs are up to date"}, force);
  add(a,
      TextOption{"shard", "I/N",
                 "run only shard I of N (0-based; takes sorted by name, every N-th); its rows go to "
                 "<out>/.batch/, the summary is --merge's"},
      shard);
  add(a, TextOption{"merge", "DIR", "write DIR/summary.csv and summary.md from the shards' results, and stop"},
      mergeDir);
  add(a, FlagOption{"quiet", "print nothing but errors (no progress either)"}, quiet);
  RigCacheValues cache;
  declareRigCacheOptions(a, cache);
  a.footer("Any `blendmap retarget` option (see `blendmap retarget --help`) is passed on to every take.");

  std::vector<std::string> own, retargetWords;
  splitArgs(args, own, retargetWords);
  if (!parseCommandLine(a, own)) return 0;
  if (!mergeDir.empty()) {
    if (!manifest.empty() || !takesPattern.empty() || !shard.empty())
      throw UsageError("blendmap batch: --merge only reads the shards' results; drop --manifest, --takes and --shard");
    return merge(mergeDir, quiet);
  }
  require(a, "out");
  if (manifest.empty() == takesPattern.empty())
    throw UsageError("blendmap batch: give either --manifest takes.csv or --takes 'dir/*.csv'; " +
                     std::string("see `blendmap batch --help`"));
  defaults.options = groupOptionWords(retargetWords);
  jobOf(flatten(defaults.options));  // a typo in the options fails now, naming the option
  std::vector<BatchTake> takes =
      !manifest.empty() ? readManifest(manifest, defaults) : findTakes(takesPattern, defaults);
  checkTakes(takes);
  for (const BatchTake& t : takes) {
    try {
      jobOf(flatten(t.options));
    } catch (const UsageError& e) {
      throw UsageError(t.origin + ": " + e.what());
    }
  }
  int shardIndex = 0, shardCount = 1;
  if (!shard.empty()) std::tie(shardIndex, shardCount) = parseShard(shard);
  takes = shardTakes(std::move(takes), shardIndex, shardCount);
  // Takes sharing a rig run together: one load each, and only one rig in memory at a time.
  std::stable_sort(takes.begin(), takes.end(),
                   [](const BatchTake& x, const BatchTake& y) { return x.rigPath < y.rigPath; });
  core::prepareOutputFolder(outDir);

  const core::RigCacheOptions rigCache = cache.options();
  std::map<std::string, std::string> rigKeys, rigErrors;
  std::string loadedRigPath;
  std::shared_ptr<const core::Rig> loadedRig;
  std::vector<BatchRow> rows;
  ProgressReporter progress("batch", "takes", quiet);
  const int total = static_cast<int>(takes.size());
  int failed = 0;
  for (int k = 0; k < total; ++k) {
    const BatchTake& t = takes[k];
    BatchRow row;
    row.name = t.name;
    row.take = t.takePath;
    const auto t0 = Clock::now();
    auto report = [&](double fraction, const std::string& stage) {
      return progress.update(k + fraction, total, t.name + " " + stage);
    };
    try {
      report(0.0, "hashing inputs");
      if (rigErrors.count(t.rigPath)) throw core::Error(rigErrors[t.rigPath]);
      if (!rigKeys.count(t.rigPath)) {
        try {
          rigKeys[t.rigPath] = core::rigContentKey(t.rigPath);
        } catch (const core::Error& e) {
          rigErrors[t.rigPath] = e.what();
          throw;
        }
      }
      const std::string hash = inputHash(t, rigKeys[t.rigPath]);
      const std::string dir = (fs::path(outDir) / t.name).string();
      core::Json done = force ? core::Json() : upToDate(dir, hash);
      if (done.isObject()) {
        row.status = "skipped";
        row.report = reportSummary(done);
      } else {
        core::RetargetJob job = jobOf(flatten(t.options));
        if (loadedRigPath != t.rigPath) {
          loadedRig.reset();  // the previous rig's takes are done
          report(0.0, "loading rig");
          core::RigLoadOptions rigOptions;
          rigOptions.limits = job.limits;
          core::RigCacheOptions keyed = rigCache;
          keyed.key = rigKeys[t.rigPath];  // hashed already for the input hash
          core::RigCacheStatus cacheStatus;
          const auto tRig = Clock::now();
          try {
            loadedRig =
                std::make_shared<const core::Rig>(core::loadRigCached(t.rigPath, rigOptions, keyed, &cacheStatus));
            if (!quiet) {
              progress.clear();
              std::cout << "batch: loaded rig " << t.rigPath << " in "
                        << fmtSeconds(std::chrono::duration<double>(Clock::now() - tRig).count()) << " ("
                        << cacheOutcome(cacheStatus) << ")" << std::endl;
            }
          } catch (const core::Error& e) {
            rigErrors[t.rigPath] = e.what();
            throw;
          }
          loadedRigPath = t.rigPath;
        }
        job.rigPath = t.rigPath;
        job.rig = loadedRig;
        job.takePath = t.takePath;
        job.mapPath = t.mapPath;
        job.truthPath = t.truthPath;
        job.outDir = dir;
        core::Json batch = core::Json::object();
        batch.set("name", t.name);
        batch.set("input_hash", hash);
        core::Json words = core::Json::array();
        for (const std::string& w : flatten(t.options)) words.push(w);
        batch.set("options", words);
        job.reportExtra = core::Json::object();
        job.reportExtra.set("batch", batch);
        job.progress = report;
        core::RetargetResult r = core::runRetargetJob(job);
        row.status = "done";
        row.report = reportSummary(r.report);
      }
    } catch (const core::Cancelled&) {
      throw;
    } catch (const std::bad_alloc&) {
      row.status = "failed";
      row.error = "out of memory (is the take or rig unexpectedly large?)";
    } catch (const std::exception& e) {
      row.status = "failed";
      row.error = e.what();
    }
    row.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    failed += row.status == "failed";
    progress.update(k + 1, total, t.name + " " + row.status);
    if (!quiet) {
      progress.clear();
      std::cout << "batch [" << k + 1 << "/" << total << "] " << t.name << ": " << row.status;
      if (row.status == "failed")
        std::cout << ": " << row.error;
      else if (const core::Json* f = row.report.find("frames"))
        std::cout << " (" << static_cast<long long>(f->asNumber()) << " frames, " << fmtSeconds(row.seconds) << ")";
      std::cout << std::endl;
    }
    rows.push_back(std::move(row));
  }
  progress.finish("finished " + std::to_string(total) + " takes");
  if (!shard.empty()) {
    std::error_code ec;
    fs::create_directories(fs::path(outDir) / ".batch", ec);
    const std::string f = shardFile(outDir, shardIndex, shardCount);
    core::writeFileAtomic(f, rowsJson(rows).dump());
    if (!quiet) std::cout << "blendmap batch: shard " << shard << " wrote " << f << "\n";
  } else {
    writeSummary(outDir, rows);
    if (!quiet) std::cout << "blendmap batch: wrote " << outDir << "/summary.csv and summary.md\n";
  }
  if (failed) std::cerr << "blendmap batch: " << failed << " of " << total << " takes failed (see the summary)\n";
  return failed ? 1 : 0;
}

}  // namespace blendmap::app
