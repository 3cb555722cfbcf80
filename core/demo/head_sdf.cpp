#include "core/demo/head_sdf.h"

#include <cmath>

#include "core/demo/falloff.h"

namespace blendmap::core::demo {

namespace {

using Vec3 = Eigen::Vector3d;

double smin(double a, double b, double k) {
  const double h = clamp01(0.5 + 0.5 * (b - a) / k);
  return b + (a - b) * h - k * h * (1.0 - h);
}
double smax(double a, double b, double k) {
  return -smin(-a, -b, k);
}

double sdEllipsoid(const Vec3& p, const Vec3& c, const Vec3& r) {
  const Vec3 q = p - c;
  const double k0 = q.cwiseQuotient(r).norm();
  const double k1 = q.cwiseQuotient(r.cwiseProduct(r)).norm();
  if (k1 < 1e-12) return -r.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}
double sdCapsule(const Vec3& p, const Vec3& a, const Vec3& b, double ra, double rb) {
  const Vec3 ab = b - a;
  const double t = clamp01((p - a).dot(ab) / ab.squaredNorm());
  return (p - (a + t * ab)).norm() - (ra + (rb - ra) * t);
}

}  // namespace

double headSdf(const HeadLayout& L, const Vec3& q) {
  // Folding x makes the implicit symmetric by construction; features that cross the mid-plane are centred on it.
  const Vec3 p(std::abs(q.x()), q.y(), q.z());
  double d = sdEllipsoid(p, {0.0, 2.6, -1.0}, {7.5, 9.4, 9.8});         // cranium and forehead
  d = smin(d, sdEllipsoid(p, {0.0, -3.4, 3.9}, {5.0, 4.4, 4.3}), 2.0);  // upper face
  double jaw = sdCapsule(p, {0.0, -9.3, 4.4}, {5.0, -7.6, -0.4}, 1.3, 1.3);
  jaw = smin(jaw, sdCapsule(p, {5.0, -7.6, -0.4}, {5.9, -2.0, -1.2}, 1.3, 1.2), 1.0);  // ramus up to the ear
  d = smin(d, jaw, 3.0);
  d = smin(d, sdEllipsoid(p, {0.0, -9.4, 6.2}, {2.6, 1.7, 1.6}), 2.0);           // chin
  d = smin(d, sdEllipsoid(p, {3.3, -6.4, 3.8}, {2.1, 2.4, 2.8}), 2.0);           // lower cheek
  d = smin(d, sdEllipsoid(p, {0.0, -6.0, 5.0}, {3.2, 3.2, 3.6}), 1.5);           // muzzle around the mouth
  d = smin(d, sdEllipsoid(p, {3.8, -2.8, 4.2}, {2.8, 2.8, 2.8}), 2.5);           // cheek
  d = smin(d, sdEllipsoid(p, {4.7, -0.5, 4.6}, {2.2, 1.3, 2.0}), 1.5);           // cheekbone
  d = smin(d, sdEllipsoid(p, {5.2, -2.6, 1.6}, {2.0, 3.6, 3.4}), 2.5);           // side of the face, over the masseter
  d = smin(d, sdCapsule(p, {0.0, 2.3, 8.0}, {3.2, 2.6, 7.4}, 0.75, 0.65), 1.5);  // brow ridge, inner part
  d = smin(d, sdCapsule(p, {3.2, 2.6, 7.4}, {5.3, 2.1, 5.7}, 0.65, 0.45), 1.5);  // brow ridge, outer part
  d = smax(d, -sdEllipsoid(p, {3.3, 0.6, 7.9}, {2.0, 1.3, 1.6}), 1.0);           // eye socket
  d = smin(d, (p - L.eyeCentre).norm() - (L.eyeRadius + L.lidGap), 0.35);        // lid shell over the eyeball
  double nose = sdCapsule(p, {0.0, 1.4, 8.0}, {0.0, -2.5, 9.9}, 0.55, 0.75);     // bridge
  nose = smin(nose, (p - Vec3(0.0, -2.75, 9.8)).norm() - 0.85, 0.5);             // tip
  nose = smin(nose, sdEllipsoid(p, {0.0, -2.2, 8.4}, {1.0, 2.2, 1.5}), 0.5);     // body
  nose = smin(nose, sdEllipsoid(p, {1.2, -3.1, 8.7}, {0.75, 0.65, 0.85}), 0.4);  // wing of the nose
  nose = smin(nose, sdCapsule(p, {0.0, -3.0, 9.7}, {0.0, -3.8, 8.6}, 0.35, 0.35), 0.3);  // columella
  d = smin(d, nose, 0.6);
  // Neck: an elliptic cylinder with a rounded flat bottom (the head is a bust), capped inside the head.
  const double neckSide = (Vec3(p.x() / 5.0, 0.0, (p.z() + 0.8) / 4.8).norm() - 1.0) * 4.8;
  double neck = smax(neckSide, -15.0 - p.y(), 0.8);
  neck = smax(neck, p.y() + 1.0, 0.5);
  d = smin(d, neck, 2.0);
  d = smin(d, sdEllipsoid(p, {7.5, -0.5, -1.4}, {1.0, 2.9, 1.8}), 0.6);  // ear
  return d;
}

Vec3 headRayDirection(double theta, double phi) {
  return {std::cos(phi) * std::sin(theta), std::sin(phi), std::cos(phi) * std::cos(theta)};
}

double headRayHit(const HeadLayout& L, const Vec3& dir) {
  const double step = 0.2;
  double inside = 0.0, t = step;
  while (t < 40.0 && headSdf(L, L.rayOrigin + t * dir) < 0.0) {
    inside = t;
    t += step;
  }
  double outside = t;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (inside + outside);
    (headSdf(L, L.rayOrigin + mid * dir) < 0.0 ? inside : outside) = mid;
  }
  return 0.5 * (inside + outside);
}

Vec3 headNormal(const HeadLayout& L, const Vec3& p) {
  const double h = 0.01;
  Vec3 g(headSdf(L, p + Vec3(h, 0, 0)) - headSdf(L, p - Vec3(h, 0, 0)),
         headSdf(L, p + Vec3(0, h, 0)) - headSdf(L, p - Vec3(0, h, 0)),
         headSdf(L, p + Vec3(0, 0, h)) - headSdf(L, p - Vec3(0, 0, h)));
  const double n = g.norm();
  return n > 0.0 ? Vec3(g / n) : Vec3(0, 0, 1);
}

}  // namespace blendmap::core::demo
