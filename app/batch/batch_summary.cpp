#include "app/batch/batch_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fs = std::filesystem;

namespace blendmap::app {

namespace {

std::string number(const core::Json* v, const char* format = "%.6g") {
  if (!v || !v->isNumber()) return "";
  const double x = v->asNumber();
  if (!std::isfinite(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

const core::Json* metric(const BatchRow& r, const char* name) {
  const core::Json* m = r.report.isObject() ? r.report.find("metrics") : nullptr;
  return m ? m->find(name) : nullptr;
}

std::vector<std::string> cells(const BatchRow& r) {
  const bool ok = r.report.isObject();
  const core::Json* timings = ok ? r.report.find("timings") : nullptr;
  const core::Json* total = timings ? timings->find("total_ms") : nullptr;
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.2f", r.seconds);
  std::string retargetSeconds;
  if (total && total->isNumber()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", total->asNumber() / 1000.0);
    retargetSeconds = b;
  }
  return {r.name,
          r.status,
          ok ? number(r.report.find("frames"), "%.0f") : "",
          ok ? r.report.stringOr("solver", "") : "",
          number(metric(r, "marker_rms")),
          number(metric(r, "heldout_marker_rms")),
          number(metric(r, "label_flips")),
          number(metric(r, "poses_per_frame")),
          retargetSeconds,
          seconds,
          r.take,
          r.error};
}

const std::vector<std::string> kColumns = {
    "name",        "status",          "frames",           "solver",  "marker_rms", "heldout_marker_rms",
    "label_flips", "poses_per_frame", "retarget_seconds", "seconds", "take",       "error"};

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c == '\n' || c == '\r' ? ' ' : c;
  }
  return q + "\"";
}

std::string mdField(const std::string& s) {
  std::string q;
  for (char c : s) {
    if (c == '|')
      q += "\\|";
    else
      q += c == '\n' || c == '\r' ? ' ' : c;
  }
  return q;
}

void sortRows(std::vector<BatchRow>& rows) {
  std::sort(rows.begin(), rows.end(), [](const BatchRow& a, const BatchRow& b) { return a.name < b.name; });
}

}  // namespace

core::Json reportSummary(const core::Json& report) {
  core::Json out = core::Json::object();
  if (!report.isObject()) return out;
  for (const char* key : {"frames", "solver", "metrics", "timings", "batch"})
    if (const core::Json* v = report.find(key)) out.set(key, *v);
  return out;
}

std::string summaryCsv(std::vector<BatchRow> rows) {
  sortRows(rows);
  std::string out;
  for (size_t c = 0; c < kColumns.size(); ++c) out += (c ? "," : "") + kColumns[c];
  out += "\n";
  for (const BatchRow& r : rows) {
    const auto v = cells(r);
    for (size_t c = 0; c < v.size(); ++c) out += (c ? "," : "") + csvField(v[c]);
    out += "\n";
  }
  return out;
}

std::string summaryMarkdown(std::vector<BatchRow> rows) {
  sortRows(rows);
  int done = 0, skipped = 0, failed = 0;
  for (const BatchRow& r : rows) (r.status == "done" ? done : r.status == "skipped" ? skipped : failed)++;
  std::string out = "# blendmap batch\n\n" + std::to_string(rows.size()) + " takes: " + std::to_string(done) +
                    " solved, " + std::to_string(skipped) + " up to date (skipped), " + std::to_string(failed) +
                    " failed.\n\n|";
  for (const auto& c : kColumns) out += " " + c + " |";
  out += "\n|";
  for (size_t c = 0; c < kColumns.size(); ++c) out += "---|";
  out += "\n";
  for (const BatchRow& r : rows) {
    out += "|";
    for (const auto& v : cells(r)) out += " " + mdField(v) + " |";
    out += "\n";
  }
  return out;
}

void writeSummary(const std::string& outDir, const std::vector<BatchRow>& rows) {
  core::writeFileAtomic(outDir + "/summary.csv", summaryCsv(rows));
  core::writeFileAtomic(outDir + "/summary.md", summaryMarkdown(rows));
}

core::Json rowsJson(const std::vector<BatchRow>& rows) {
  core::Json a = core::Json::array();
  for (const BatchRow& r : rows) {
    core::Json j = core::Json::object();
    j.set("name", r.name);
    j.set("take", r.take);
    j.set("status", r.status);
    j.set("error", r.error);
    j.set("seconds", r.seconds);
    j.set("report", r.report);
    a.push(j);
  }
  return a;
}

std::vector<BatchRow> rowsFromJson(const core::Json& j, const std::string& source) {
  std::vector<BatchRow> rows;
  for (const core::Json& e : j.asArray(source)) {
    BatchRow r;
    r.name = e.stringOr("name", "");
    r.take = e.stringOr("take", "");
    r.status = e.stringOr("status", "failed");
    r.error = e.stringOr("error", "");
    r.seconds = e.numberOr("seconds", 0.0);
    if (const core::Json* rep = e.find("report")) r.report = *rep;
    if (r.name.empty()) throw core::Error(source + ": a row without a name");
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string shardFile(const std::string& outDir, int index, int count) {
  return outDir + "/.batch/shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".json";
}

std::vector<BatchRow> mergeShards(const std::string& outDir) {
  const fs::path dir = fs::path(outDir) / ".batch";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw core::Error(outDir + ": no shard results (" + dir.string() +
                      " is missing); run `blendmap batch ... --shard I/N --out " + outDir + "` first");
  const std::regex name(R"(shard-(\d+)-of-(\d+)\.json)");
  std::map<int, std::set<int>> found;  // N -> shards present
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string f = e.path().filename().string();
    if (std::regex_match(f, m, name)) found[std::stoi(m[2])].insert(std::stoi(m[1]));
  }
  if (found.empty()) throw core::Error(dir.string() + ": no shard-I-of-N.json files");
  if (found.size() > 1)
    throw core::Error(dir.string() + ": shard files of runs with different N (" + std::to_string(found.begin()->first) +
                      " and " + std::to_string(std::next(found.begin())->first) +
                      "); remove the stale ones and merge again");
  const int n = found.begin()->first;
  std::string missing;
  for (int i = 0; i < n; ++i)
    if (!found.begin()->second.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw core::Error(outDir + ": shards " + missing + " of " + std::to_string(n) +
                      " have not finished (no results); rerun them (sbatch --array=" + missing +
                      " ...) and merge again");
  std::vector<BatchRow> rows;
  std::map<std::string, int> owner;
  for (int i = 0; i < n; ++i) {
    const std::string f = shardFile(outDir, i, n);
    for (BatchRow& r : rowsFromJson(core::Json::parseFile(f), f)) {
      if (auto [it, fresh] = owner.emplace(r.name, i); !fresh)
        throw core::Error(f + ": take '" + r.name + "' is also in shard " + std::to_string(it->second) +
                          " (were the shards run over different take lists?)");
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

}  // namespace blendmap::app
