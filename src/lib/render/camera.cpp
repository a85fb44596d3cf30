#include <pmorph/error.h>
#include <pmorph/render/camera.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <string>

namespace pmorph {

namespace {
constexpr double pi = 3.14159265358979323846;

bool finite(const Vector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
}  // namespace

void Camera::validate() const {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw Parameter_error("camera resolution: must be between 1 and 16384 pixels per side, got " +
                          std::to_string(width) + " x " + std::to_string(height));
  if (!finite(eye) || !finite(centre) || !finite(up))
    throw Parameter_error("camera: eye, centre and up must be finite");
  const Vector3 forward = centre - eye;
  if (forward.norm() <= 1e-12 * (1 + eye.norm()))
    throw Parameter_error("camera: eye and centre coincide, the view direction is undefined");
  if (up.norm() == 0 || forward.normalized().cross(up.normalized()).norm() < 1e-9)
    throw Parameter_error("camera up: must not be zero or parallel to the view direction");
  if (!std::isfinite(near_plane) || !std::isfinite(far_plane) || !(near_plane < far_plane))
    throw Parameter_error("camera near/far: need near < far, got near " + std::to_string(near_plane) +
                          " and far " + std::to_string(far_plane));
  if (projection == Projection::perspective) {
    if (!(fov_y_degrees > 0 && fov_y_degrees < 180))
      throw Parameter_error("camera fov: must be in (0, 180) degrees, got " + std::to_string(fov_y_degrees));
    if (!(near_plane > 0))
      throw Parameter_error("camera near: must be positive under perspective, got " + std::to_string(near_plane));
  } else if (!(ortho_half_height > 0) || !std::isfinite(ortho_half_height)) {
    throw Parameter_error("camera ortho_half_height: must be positive");
  }
}

Camera_view::Camera_view(const Camera& camera) : camera_(camera) {
  camera.validate();
  forward_ = (camera.centre - camera.eye).normalized();
  right_ = forward_.cross(camera.up).normalized();
  up_ = right_.cross(forward_);
  const double aspect = double(camera.width) / double(camera.height);
  half_height_ = camera.projection == Camera::Projection::perspective
                     ? std::tan(camera.fov_y_degrees * pi / 360.0)
                     : camera.ortho_half_height;
  half_width_ = half_height_ * aspect;
}

double Camera_view::ray_length_factor(int i, int j) const {
  if (camera_.projection == Camera::Projection::orthographic) return 1.0;
  const double x = ((i + 0.5) / camera_.width * 2.0 - 1.0) * half_width_;
  const double y = (1.0 - (j + 0.5) / camera_.height * 2.0) * half_height_;
  return std::sqrt(1.0 + x * x + y * y);
}

Camera frame_bounding_box(const Vector3& bbox_min, const Vector3& bbox_max, int width, int height,
                          const Vector3& view_direction, const Vector3& up, double fov_y_degrees) {
  if (!finite(bbox_min) || !finite(bbox_max)) throw Input_error("frame_bounding_box: non-finite bounding box");
  if (view_direction.norm() == 0) throw Parameter_error("frame_bounding_box view_direction: must not be zero");
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fov_y_degrees = fov_y_degrees;
  camera.up = up;
  const Vector3 centre = 0.5 * (bbox_min + bbox_max);
  double radius = 0.5 * (bbox_max - bbox_min).norm();
  if (!(radius > 0)) radius = 0.5;
  // The narrower of the two fields of view must hold the bounding sphere.
  const double half_y = fov_y_degrees * pi / 360.0;
  const double half_x = std::atan(std::tan(half_y) * double(width) / std::max(1, height));
  const double distance = radius / std::sin(std::min(half_x, half_y));
  camera.centre = centre;
  camera.eye = centre - view_direction.normalized() * distance;
  camera.near_plane = std::max(distance - 1.05 * radius, 1e-3 * distance);
  camera.far_plane = distance + 1.05 * radius;
  camera.validate();
  return camera;
}

void bounding_box(const std::vector<const Oriented_point_cloud*>& clouds, Vector3& bbox_min, Vector3& bbox_max) {
  bbox_min = Vector3::Constant(std::numeric_limits<double>::infinity());
  bbox_max = -bbox_min;
  for (const Oriented_point_cloud* cloud : clouds)
    for (const Vector3& p : cloud->points) {
      bbox_min = bbox_min.cwiseMin(p);
      bbox_max = bbox_max.cwiseMax(p);
    }
  if (!(bbox_min.x() <= bbox_max.x())) throw Input_error("bounding box: the point clouds are empty");
}

}  // namespace pmorph
