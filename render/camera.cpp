#include "render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace blendmap::render {

namespace {
constexpr float kMaxPitch = 1.5533f;  // 89 degrees
}

Eigen::Vector3f OrbitCamera::eye() const {
  const Eigen::Vector3f dir(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  return target + distance * dir;
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Eigen::Vector3f e = eye();
  const Eigen::Vector3f f = (target - e).normalized();
  Eigen::Vector3f up(0, 1, 0);
  Eigen::Vector3f s = f.cross(up);
  if (s.norm() < 1e-6f) s = Eigen::Vector3f(1, 0, 0);
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

float OrbitCamera::nearPlane() const {
  return std::max(1e-3f, distance - 4.0f * sceneRadius) * 0.5f;
}
float OrbitCamera::farPlane() const {
  return distance + 4.0f * sceneRadius;
}

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  const float n = nearPlane(), f = farPlane();
  const float t = 1.0f / std::tan(fovY / 2.0f);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / std::max(aspect, 1e-6f);
  p(1, 1) = t;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0f * f * n / (f - n);
  p(3, 2) = -1.0f;
  return p;
}

void OrbitCamera::orbit(float dx, float dy) {
  yaw -= 0.01f * dx;
  pitch = std::clamp(pitch + 0.01f * dy, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(float dx, float dy, int viewportHeight) {
  const Eigen::Matrix4f v = view();
  const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = v.block<1, 3>(1, 0).transpose();
  const float perPixel = 2.0f * distance * std::tan(fovY / 2.0f) / std::max(1, viewportHeight);
  target += (-dx * right + dy * up) * perPixel;
}

void OrbitCamera::zoom(float steps) {
  distance = std::clamp(distance * std::pow(0.9f, steps), 1e-3f, 1e6f);
}

void OrbitCamera::frame(const Eigen::Vector3f& center, float radius) {
  target = center;
  sceneRadius = std::max(radius, 1e-3f);
  distance = sceneRadius / std::sin(fovY / 2.0f) * 1.05f;
}

void OrbitCamera::presetFront() {
  yaw = 0.0f, pitch = 0.0f;
}
void OrbitCamera::presetSide() {
  yaw = 1.5707963f, pitch = 0.0f;
}

Ray OrbitCamera::ray(float x, float y, int width, int height) const {
  const float aspect = static_cast<float>(width) / std::max(1, height);
  const float ndcX = 2.0f * x / std::max(1, width) - 1.0f;
  const float ndcY = 1.0f - 2.0f * y / std::max(1, height);
  const float t = std::tan(fovY / 2.0f);
  const Eigen::Matrix4f v = view();
  const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3f up = v.block<1, 3>(1, 0).transpose();
  const Eigen::Vector3f back = v.block<1, 3>(2, 0).transpose();
  Ray r;
  r.origin = eye();
  r.direction = (ndcX * t * aspect * right + ndcY * t * up - back).normalized();
  return r;
}

bool OrbitCamera::project(const Eigen::Vector3f& p, int width, int height, Eigen::Vector3f& out) const {
  const float aspect = static_cast<float>(width) / std::max(1, height);
  const Eigen::Vector4f clip = projection(aspect) * view() * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  if (clip.w() <= 1e-6f) return false;
  const Eigen::Vector3f ndc = clip.head<3>() / clip.w();
  out = Eigen::Vector3f((ndc.x() + 1.0f) * 0.5f * width, (1.0f - ndc.y()) * 0.5f * height, ndc.z());
  return true;
}

}  // namespace blendmap::render
