// The legend's "in view" (visibility.h), without a window: frustum, facing and occlusion on small hand-made meshes,
// and the legend's coverage over the visible face (shares of the visible area, summing to one).

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "app/studio/document.h"
#include "app/studio/face_coloring.h"
#include "app/studio/visibility.h"
#include "core/mesh/mesh_geometry.h"

using namespace blendmap;

namespace {
/// An n by n grid of quads in the plane z = z0 spanning [x0, x0 + size] by [y0, y0 + size], facing +z (or -z).
void addGrid(render::Points3f& p, std::vector<uint32_t>& tris, int n, float x0, float y0, float size, float z0,
             bool facingPlusZ = true) {
  const int base = static_cast<int>(p.rows());
  p.conservativeResize(base + (n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.row(base + j * (n + 1) + i) << x0 + size * i / n, y0 + size * j / n, z0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if (facingPlusZ) {
        tris.insert(tris.end(), {a, b, d, a, d, c});
      } else {
        tris.insert(tris.end(), {a, d, b, a, c, d});
      }
    }
}

render::OrbitCamera frontCamera() {
  render::OrbitCamera cam;
  cam.target = Eigen::Vector3f::Zero();
  cam.distance = 30.0f;
  cam.sceneRadius = 5.0f;
  return cam;
}

int count(const std::vector<char>& v, int from, int to) {
  return static_cast<int>(std::count(v.begin() + from, v.begin() + to, 1));
}
}  // namespace

TEST(Visibility, APlaneInFrontHidesThePlaneBehindIt) {
  render::Points3f p(0, 3);
  std::vector<uint32_t> tris;
  addGrid(p, tris, 10, -4, -4, 8, 0.0f);  // back plane, 121 vertices
  addGrid(p, tris, 10, -2, -2, 4, 2.0f);  // a smaller plane 2 units in front of its middle
  const render::Points3f normals = core::vertexNormals(p, tris);
  const std::vector<char> vis = studio::visibleVertices(p, normals, tris, frontCamera(), 800, 600);
  EXPECT_EQ(count(vis, 121, 242), 121) << "the front plane is all visible";
  // Back-plane vertices strictly inside the front plane's shadow are hidden, those well outside it are not.
  int hiddenInside = 0, inside = 0, visibleOutside = 0, outside = 0;
  for (int v = 0; v < 121; ++v) {
    const float x = p(v, 0), y = p(v, 1);
    // The front plane at z = 2 seen from z = 30 covers |x|, |y| < 2 * 30 / 28 at z = 0.
    if (std::fabs(x) < 1.9f && std::fabs(y) < 1.9f) ++inside, hiddenInside += !vis[v];
    if (std::fabs(x) > 2.6f || std::fabs(y) > 2.6f) ++outside, visibleOutside += vis[v];
  }
  EXPECT_GT(inside, 0);
  EXPECT_EQ(hiddenInside, inside);
  EXPECT_EQ(visibleOutside, outside);
}

TEST(Visibility, OutsideTheFrustumAndFacingAwayAreNotVisible) {
  render::Points3f p(0, 3);
  std::vector<uint32_t> tris;
  addGrid(p, tris, 4, -1, -1, 2, 0.0f);        // 25 vertices in view, facing the camera
  addGrid(p, tris, 4, 40, -1, 2, 0.0f);        // 25 far to the side: outside the frustum
  addGrid(p, tris, 4, 3, -1, 2, 0.0f, false);  // 25 facing away from the camera
  const render::Points3f normals = core::vertexNormals(p, tris);
  const render::OrbitCamera cam = frontCamera();
  const std::vector<char> vis = studio::visibleVertices(p, normals, tris, cam, 800, 600);
  EXPECT_EQ(count(vis, 0, 25), 25);
  EXPECT_EQ(count(vis, 25, 50), 0) << "outside the frustum";
  EXPECT_EQ(count(vis, 50, 75), 0) << "facing away";
  studio::VisibilityOptions o;
  o.frontFacing = false;
  EXPECT_EQ(count(studio::visibleVertices(p, normals, tris, cam, 800, 600, nullptr, o), 50, 75), 25);
  // A mask limits the vertices tested.
  std::vector<char> mask(75, 0);
  mask[3] = 1;
  const std::vector<char> masked = studio::visibleVertices(p, normals, tris, cam, 800, 600, &mask);
  EXPECT_EQ(count(masked, 0, 75), 1);
  EXPECT_TRUE(masked[3]);
  // Turned round, the camera sees the other side: the first plane now faces away.
  render::OrbitCamera back = cam;
  back.yaw = 3.14159265f;
  EXPECT_EQ(count(studio::visibleVertices(p, normals, tris, back, 800, 600), 0, 25), 0);
}

TEST(Visibility, ClosedMeshesWoundInsideOutStillPassTheFacingTest) {
  // A cube: from the front only the four corners of its front face are visible, whichever way it is wound.
  render::Points3f p(8, 3);
  for (int k = 0; k < 8; ++k) p.row(k) << (k & 1 ? 1.f : -1.f), (k & 2 ? 1.f : -1.f), (k & 4 ? 1.f : -1.f);
  std::vector<uint32_t> tris = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};  // outward
  for (int flip = 0; flip < 2; ++flip) {
    if (flip)
      for (size_t t = 0; t < tris.size(); t += 3) std::swap(tris[t + 1], tris[t + 2]);
    const render::Points3f normals = core::vertexNormals(p, tris);
    const std::vector<char> vis = studio::visibleVertices(p, normals, tris, frontCamera(), 640, 480);
    for (int k = 0; k < 8; ++k) EXPECT_EQ(vis[k], (k & 4) ? 1 : 0) << "corner " << k << (flip ? " (inside out)" : "");
  }
}
