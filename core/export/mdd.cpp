#include "core/export/mdd.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>

#include "core/util/error.h"

namespace blendmap::core {

namespace {
void putBigEndian(std::ostream& o, uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                     static_cast<char>(v)};
  o.write(b, 4);
}
void putFloat(std::ostream& o, float f) {
  putBigEndian(o, std::bit_cast<uint32_t>(f));
}
}  // namespace

void writeMdd(std::ostream& out, const std::vector<Eigen::MatrixXd>& frames, double fps) {
  if (frames.empty()) throw Error("an MDD cache needs at least one frame");
  if (!(fps > 0.0) || !std::isfinite(fps)) throw Error("an MDD cache needs a positive frame rate");
  const Eigen::Index points = frames[0].rows();
  putBigEndian(out, static_cast<uint32_t>(frames.size()));
  putBigEndian(out, static_cast<uint32_t>(points));
  for (size_t f = 0; f < frames.size(); ++f) putFloat(out, static_cast<float>(static_cast<double>(f) / fps));
  for (const Eigen::MatrixXd& m : frames) {
    if (m.rows() != points || m.cols() != 3) throw Error("internal: MDD frames with different point counts");
    for (Eigen::Index v = 0; v < points; ++v)
      for (int k = 0; k < 3; ++k) putFloat(out, static_cast<float>(m(v, k)));
  }
}

}  // namespace blendmap::core
