#include "core/mesh/mesh_defects.h"

namespace blendmap::core {

namespace {
std::string plural(int n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}
}  // namespace

std::string MeshDefects::describe() const {
  std::string out;
  if (refusedFaces) out = plural(refusedFaces, "non-manifold face");
  if (degenerateFaces) out += (out.empty() ? "" : ", ") + plural(degenerateFaces, "degenerate face");
  return out;
}

}  // namespace blendmap::core
