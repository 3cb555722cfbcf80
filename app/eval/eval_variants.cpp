#include "app/eval/eval_variants.h"

#include <cstdio>
#include <sstream>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::app {

namespace {
std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}
std::string num(double k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", k);
  return buf;
}
}  // namespace

std::vector<EvalVariant> defaultVariants() {
  std::vector<EvalVariant> v;
  auto sweep = [&](const std::string& family, const std::string& options, std::initializer_list<double> ks) {
    for (double k : ks)
      v.push_back({family + " k=" + num(k), family, options + " --ks " + num(k) + " --kt " + num(k), k});
  };
  const std::string sets4 = "--solver sets --set-size 4 --set-candidates 6";
  const std::string refit = " --refit --refit-mu 1 --refit-smooth 10";
  v.push_back({"independent", "independent", "--solver independent", 0.0});
  sweep("bp", "--solver bp", {0.03, 0.1, 0.3, 1.0});  // the paper
  sweep("bp box", "--solver bp --weights box", {0.1});
  sweep("bp refit", "--solver bp --refit", {0.1});
  sweep("bp consensus", "--solver bp --consensus", {0.1});
  sweep("bp box per-pose consensus", "--solver bp --weights box --blend per-pose --consensus", {0.1});
  sweep("sets3 per-pose consensus", "--solver sets --set-size 3 --blend per-pose --consensus", {0.1});
  sweep("sets4", sets4, {0.1});
  sweep("sets4 consensus", sets4 + " --consensus", {0.03, 0.1, 0.3});
  sweep("sets4 per-pose consensus", sets4 + " --blend per-pose --consensus", {0.1});
  sweep("sets4 consensus refit", sets4 + " --consensus" + refit, {0.1});
  sweep("sets4 per-pose consensus refit", sets4 + " --blend per-pose --consensus" + refit, {0.03, 0.1, 0.3});
  // The global solve as it runs by default (L1 / L2 cross-validated on the take) and plain (before issue 11).
  for (double l : {0.0, 0.003, 0.01, 0.03, 0.1})
    v.push_back({"global lt=" + num(l), "global", "--solver global --global-kt " + num(l), l});
  for (double l : {0.0, 0.003, 0.01, 0.03, 0.1})
    v.push_back(
        {"global reg off lt=" + num(l), "global reg off", "--solver global --global-reg off --global-kt " + num(l), l});
  return v;
}

std::vector<EvalVariant> readVariants(const std::string& path) {
  std::istringstream in(core::readTextFile(path, "variants file"));
  std::vector<EvalVariant> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(t);
    for (std::string x; std::getline(ls, x, ';');) f.push_back(trim(x));
    if (f.size() != 4)
      throw core::Error(path + ":" + std::to_string(n) + ": expected 'family ; name ; sweep ; options'");
    double s = 0.0;
    if (!core::parseDouble(f[2], s))
      throw core::Error(path + ":" + std::to_string(n) + ": the sweep value is not a number");
    out.push_back({f[1], f[0], f[3], s});
  }
  if (out.empty()) throw core::Error(path + ": no variants");
  return out;
}

}  // namespace blendmap::app
