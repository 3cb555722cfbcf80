#include "app/batch/batch_takes.h"

#include <fnmatch.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "app/cli/solve_options.h"
#include "app/options/command_line.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace fs = std::filesystem;

namespace blendmap::app {

namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string optionName(const std::string& word) {
  const std::string s = word.substr(2);
  return s.substr(0, s.find('='));
}

/// The retarget options a manifest column may name, and whether each is a flag.
const std::map<std::string, bool>& retargetOptions() {
  static const std::map<std::string, bool> names = [] {
    CLI::App a;
    SolveOptionValues values;
    declareSolveOptions(a, values);
    std::map<std::string, bool> out;
    for (const CLI::Option* o : a.get_options()) {
      const std::string n = o->get_name(false, true);
      if (n.rfind("--", 0) == 0) out[n.substr(2)] = o->get_expected_max() == 0;  // a flag takes no value
    }
    return out;
  }();
  return names;
}

std::string resolve(const fs::path& base, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (base / p).lexically_normal().string();
}

BatchTake withDefaults(const BatchDefaults& d) {
  BatchTake t;
  t.mapPath = d.mapPath, t.rigPath = d.rigPath, t.truthPath = d.truthPath;
  t.options = d.options;
  return t;
}

}  // namespace

std::vector<OptionWords> groupOptionWords(const std::vector<std::string>& words) {
  std::vector<OptionWords> out;
  for (const std::string& w : words) {
    if (w.rfind("--", 0) == 0 && w.size() > 2) {
      out.push_back({w});
    } else {
      if (out.empty() || out.back().front().find('=') != std::string::npos)
        throw options::UsageError("blendmap batch: '" + w + "' is not an option (retarget options start with --)");
      out.back().push_back(w);
    }
  }
  return mergeOptions({}, out);
}

std::vector<OptionWords> mergeOptions(std::vector<OptionWords> base, const std::vector<OptionWords>& over) {
  for (const OptionWords& o : over) {
    const std::string name = optionName(o.front());
    base.erase(
        std::remove_if(base.begin(), base.end(), [&](const OptionWords& b) { return optionName(b.front()) == name; }),
        base.end());
    base.push_back(o);
  }
  std::stable_sort(base.begin(), base.end(), [](const OptionWords& a, const OptionWords& b) {
    return optionName(a.front()) < optionName(b.front());
  });
  return base;
}

std::vector<std::string> flatten(const std::vector<OptionWords>& options) {
  std::vector<std::string> out;
  for (const auto& o : options) out.insert(out.end(), o.begin(), o.end());
  return out;
}

std::vector<BatchTake> readManifest(const std::string& path, const BatchDefaults& defaults) {
  const std::string text = core::readTextFile(path, "batch manifest");
  const fs::path base = fs::path(path).parent_path();
  std::vector<std::string> header;
  std::vector<BatchTake> takes;
  int lineNo = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++lineNo;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields = core::splitFields(line, ',');
    for (auto& f : fields) f = trim(f);
    const std::string where = path + " line " + std::to_string(lineNo);
    if (header.empty()) {
      header = fields;
      if (std::find(header.begin(), header.end(), "take") == header.end())
        throw core::Error(where + ": the header needs a 'take' column (e.g. take,map,rig,name,solver,ks)");
      std::set<std::string> seen;
      for (const std::string& h : header) {
        if (!seen.insert(h).second) throw core::Error(where + ": column '" + h + "' appears twice");
        if (h == "take" || h == "map" || h == "rig" || h == "truth" || h == "name") continue;
        if (!retargetOptions().count(h))
          throw core::Error(where + ": column '" + h +
                            "' is neither take, map, rig, truth, name nor a retarget option (see `blendmap retarget "
                            "--help`; write options without dashes: ks, solver, holdout)");
      }
      continue;
    }
    if (fields.size() != header.size())
      throw core::Error(where + ": has " + std::to_string(fields.size()) + " fields but the header has " +
                        std::to_string(header.size()) + " (fields are not quoted: no commas inside a field)");
    BatchTake t = withDefaults(defaults);
    t.origin = where;
    std::vector<OptionWords> rowOptions;
    for (size_t c = 0; c < header.size(); ++c) {
      const std::string& h = header[c];
      const std::string& v = fields[c];
      if (h == "take")
        t.takePath = resolve(base, v);
      else if (h == "name")
        t.name = v;
      else if (v.empty())
        continue;
      else if (h == "map")
        t.mapPath = resolve(base, v);
      else if (h == "rig")
        t.rigPath = resolve(base, v);
      else if (h == "truth")
        t.truthPath = resolve(base, v);
      else if (retargetOptions().at(h)) {
        const std::string b = core::toLower(v);
        if (b == "1" || b == "true" || b == "yes")
          rowOptions.push_back({"--" + h});
        else if (!(b == "0" || b == "false" || b == "no"))
          throw core::Error(where + ": column '" + h + "' is a flag: write 1/true/yes or 0/false/no (got '" + v + "')");
      } else {
        rowOptions.push_back({"--" + h, h == "preset" ? resolve(base, v) : v});
      }
    }
    if (t.takePath.empty()) throw core::Error(where + ": the take field is empty");
    if (t.name.empty()) t.name = core::fileStem(t.takePath);
    t.options = mergeOptions(t.options, rowOptions);
    takes.push_back(std::move(t));
  }
  if (takes.empty()) throw core::Error(path + ": no takes (a header row, then one row per take)");
  return takes;
}

std::vector<BatchTake> findTakes(const std::string& pattern, const BatchDefaults& defaults) {
  std::error_code ec;
  std::vector<std::string> files;
  const bool folder = fs::is_directory(pattern, ec);
  const fs::path dir = folder ? fs::path(pattern) : fs::path(pattern).parent_path();
  const std::string glob = folder ? "*" : fs::path(pattern).filename().string();
  if (!fs::is_directory(dir.empty() ? "." : dir, ec))
    throw core::Error(pattern + ": no such folder (--takes takes a folder or a glob like 'dir/*.csv')");
  for (const auto& e : fs::directory_iterator(dir.empty() ? "." : dir, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const std::string name = e.path().filename().string();
    if (fnmatch(glob.c_str(), name.c_str(), 0) != 0) continue;
    const std::string ext = core::fileExtension(name);
    if (folder && ext != "csv" && ext != "trc" && ext != "ma" && ext != "c3d") continue;
    files.push_back((dir.empty() ? fs::path(name) : dir / name).string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw core::Error(pattern + ": no take files match");
  std::vector<BatchTake> takes;
  for (const std::string& f : files) {
    BatchTake t = withDefaults(defaults);
    t.takePath = f;
    t.name = core::fileStem(f);
    t.origin = f;
    takes.push_back(std::move(t));
  }
  return takes;
}

void checkTakes(const std::vector<BatchTake>& takes) {
  std::map<std::string, std::string> names;
  for (const BatchTake& t : takes) {
    if (t.name.empty() || t.name[0] == '.' ||
        t.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
            std::string::npos)
      throw core::Error(t.origin + ": output name '" + t.name +
                        "' must be letters, digits, '_', '-' and '.' (not first): it names a folder under --out");
    if (auto [it, fresh] = names.emplace(t.name, t.origin); !fresh)
      throw core::Error(t.origin + ": output name '" + t.name + "' is also " + it->second +
                        "'s; give each take its own name (a manifest's name column)");
    if (t.rigPath.empty()) throw core::Error(t.origin + ": no rig (give --rig or a rig column)");
  }
}

std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  long i = -1, n = -1;
  if (slash == std::string::npos || !core::parseInt(text.substr(0, slash), i) ||
      !core::parseInt(text.substr(slash + 1), n) || n < 1 || n > 1000000 || i < 0 || i >= n)
    throw options::UsageError("blendmap batch: --shard takes I/N with 0 <= I < N, e.g. 0/4 (got '" + text + "')");
  return {static_cast<int>(i), static_cast<int>(n)};
}

std::vector<BatchTake> shardTakes(std::vector<BatchTake> takes, int index, int count) {
  std::sort(takes.begin(), takes.end(), [](const BatchTake& a, const BatchTake& b) { return a.name < b.name; });
  std::vector<BatchTake> out;
  for (size_t k = 0; k < takes.size(); ++k)
    if (static_cast<int>(k % static_cast<size_t>(count)) == index) out.push_back(std::move(takes[k]));
  return out;
}

}  // namespace blendmap::app
