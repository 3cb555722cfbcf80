#include "core/export/maya_anim.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/util/error.h"
#include "core/util/format.h"

namespace blendmap::core {

namespace {

struct MayaRate {
  const char* name;
  double fps;
};
constexpr MayaRate kRates[] = {{"film", 24}, {"pal", 25}, {"ntsc", 30}, {"show", 48}, {"palf", 50}, {"ntscf", 60}};

// Maya attribute and node names: a letter or underscore, then letters, digits and underscores.
bool mayaName(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

}  // namespace

std::string mayaTimeUnit(double fps) {
  const MayaRate* nearest = &kRates[0];
  for (const MayaRate& r : kRates) {
    if (std::abs(r.fps - fps) < 1e-6) return r.name;
    if (std::abs(r.fps - fps) < std::abs(nearest->fps - fps)) nearest = &r;
  }
  throw Error("Maya .anim: Maya has no time unit for " + fmt("%g", fps) +
              " frames per second (it names film 24, pal 25, ntsc 30, show 48, palf 50, ntscf 60); resample the take "
              "to " +
              fmt("%g", nearest->fps) + " fps (" + nearest->name + ") and retarget again");
}

std::string mayaAnim(const Eigen::MatrixXd& curves, const std::vector<std::string>& poseNames, double fps,
                     const std::string& node) {
  if (curves.rows() == 0) throw Error("Maya .anim: the take has no frames");
  if (curves.cols() != static_cast<Eigen::Index>(poseNames.size()))
    throw Error("Maya .anim: " + std::to_string(curves.cols()) + " curves for " + std::to_string(poseNames.size()) +
                " poses");
  if (!mayaName(node)) throw Error("Maya .anim: '" + node + "' is not a Maya node name (letters, digits, _)");
  for (const std::string& p : poseNames)
    if (!mayaName(p))
      throw Error("Maya .anim: the pose name '" + p +
                  "' is not a Maya attribute name (letters, digits, _); rename the pose in the rig");
  const std::string unit = mayaTimeUnit(fps);
  const long frames = static_cast<long>(curves.rows());
  std::string out = "animVersion 1.1;\nmayaVersion 2020;\ntimeUnit " + unit +
                    ";\nlinearUnit cm;\nangularUnit deg;\nstartTime 1;\nendTime " + std::to_string(frames) + ";\n";
  char buf[64];
  for (size_t p = 0; p < poseNames.size(); ++p) {
    out += "anim weight." + poseNames[p] + " " + poseNames[p] + " " + node + " 0 1 " + std::to_string(p) + ";\n";
    out +=
        "animData {\n  input time;\n  output unitless;\n  weighted 0;\n  preInfinity constant;\n"
        "  postInfinity constant;\n  keys {\n";
    for (long f = 0; f < frames; ++f) {
      const double v = curves(f, static_cast<Eigen::Index>(p));
      if (!std::isfinite(v))
        throw Error("Maya .anim: the curve of " + poseNames[p] + " is not finite at frame " + std::to_string(f + 1));
      std::snprintf(buf, sizeof buf, "    %ld %.9g linear linear 1 1 0;\n", f + 1, v);
      out += buf;
    }
    out += "  }\n}\n";
  }
  return out;
}

}  // namespace blendmap::core
