#pragma once
// PC2 point caches (Blender's Mesh Cache modifier, 3ds Max Point Cache):
//   char[12] "POINTCACHE2\0", int32 version = 1, int32 points, float32 start frame, float32 sample rate,
//   int32 samples, then samples * points * 3 float32 (x, y, z), little-endian.

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/util/limits.h"

namespace blendmap::core {

struct Pc2Header {
  int32_t points = 0;
  float startFrame = 0.0f;
  float sampleRate = 1.0f;  ///< frames between samples
  int32_t samples = 0;
};

/// Streams frames into a PC2 file; the header's sample count is written up front, so the frame count is known.
class Pc2Writer {
 public:
  Pc2Writer(std::ostream& out, const Pc2Header& header);
  /// Appends one frame (#points by 3). Throws Error when the size is wrong or more frames than announced arrive.
  void write(const Eigen::MatrixXd& points);
  int written() const { return written_; }

 private:
  std::ostream& out_;
  Pc2Header header_;
  int written_ = 0;
  std::vector<float> buffer_;
};

/// Reads a whole PC2 file into #samples matrices of #points by 3. Errors name the file and what is wrong: a header
/// promising more data than the file holds, more memory than `limits.maxBytes`, a position that is not finite or
/// outside kMaxCoordinate (util/limits.h).
std::vector<Eigen::MatrixXd> readPc2(const std::string& path, Pc2Header* header = nullptr,
                                     const ReadLimits& limits = {});
/// Reads only the header (cheap validation).
Pc2Header readPc2Header(const std::string& path);

}  // namespace blendmap::core
