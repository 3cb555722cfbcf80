#include "support/tiny_rig.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

namespace blendmap::test {

namespace {
constexpr int kN = 16;
struct P3 {
  double x, y, z;
};
P3 neutralAt(int i, int j) {
  const double x = (i - (kN - 1) / 2.0), y = (j - (kN - 1) / 2.0);
  return {x, y, 4.0 - 0.04 * (x * x + y * y)};
}
// Pose p displaces a Gaussian blob around a centre, in a fixed direction.
P3 deltaAt(int p, int i, int j) {
  const double cx[6] = {4, 11, 4, 11, 7.5, 7.5}, cy[6] = {4, 4, 11, 11, 7.5, 2.5};
  const double dir[6][3] = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {0.7, 0.7, 0}, {0, -1, 0.5}};
  const double d2 = (i - cx[p]) * (i - cx[p]) + (j - cy[p]) * (j - cy[p]);
  const double a = 1.5 * std::exp(-d2 / (2.0 * 2.0 * 2.0));
  return {a * dir[p][0], a * dir[p][1], a * dir[p][2]};
}
void writeObj(const std::string& path, int pose, double weight) {
  std::ofstream o(path);
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      P3 n = neutralAt(i, j);
      if (pose >= 0) {
        P3 d = deltaAt(pose, i, j);
        n.x += weight * d.x, n.y += weight * d.y, n.z += weight * d.z;
      }
      o << "v " << n.x << ' ' << n.y << ' ' << n.z << "\n";
    }
  for (int j = 0; j + 1 < kN; ++j)
    for (int i = 0; i + 1 < kN; ++i) {
      const int a = j * kN + i + 1;
      o << "f " << a << ' ' << a + 1 << ' ' << a + 1 + kN << ' ' << a + kN << "\n";
    }
}
}  // namespace

std::string writeTinyRig(const std::string& folder) {
  std::filesystem::create_directories(folder);
  writeObj(folder + "/Neutral.obj", -1, 0.0);
  const char* names[6] = {"smile_L", "smile_R", "brow_L", "brow_R", "jawOpen", "pucker"};
  for (int p = 0; p < 6; ++p) writeObj(folder + "/" + names[p] + ".obj", p, 1.0);
  return folder;
}

std::string writeTinyTake(const std::string& path, int frames) {
  std::ofstream o(path);
  o << "frame,marker,x,y,z\n";
  for (int f = 0; f < frames; ++f) {
    const double t = f / 10.0;
    double w[6] = {0, 0, 0, 0, 0, 0};
    if (f > 0) {
      w[0] = 0.5 + 0.4 * std::sin(t);
      w[3] = 0.3 + 0.3 * std::cos(0.7 * t);
      w[4] = 0.4 * (1 + std::sin(0.5 * t)) / 2;
    }
    for (int j = 1; j < kN - 1; j += 3)
      for (int i = 1; i < kN - 1; i += 3) {
        P3 n = neutralAt(i, j);
        for (int p = 0; p < 6; ++p) {
          P3 d = deltaAt(p, i, j);
          n.x += w[p] * d.x, n.y += w[p] * d.y, n.z += w[p] * d.z;
        }
        o << f << ",v" << j * kN + i << ',' << n.x << ',' << n.y << ',' << n.z << "\n";
      }
  }
  return path;
}

}  // namespace blendmap::test
