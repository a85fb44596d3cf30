#include "camera_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pmorph::cli {

std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& option) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (item.empty() || used != item.size() || !std::isfinite(value))
      throw Usage_error(option + ": '" + item + "' is not a number");
    values.push_back(value);
  }
  if (values.size() != count)
    throw Usage_error(option + ": expected " + std::to_string(count) + " comma-separated numbers, got " +
                      std::to_string(values.size()));
  return values;
}

void apply_affine_transform(Oriented_point_cloud& cloud, const std::string& text, const std::string& option) {
  if (text.empty()) return;
  const std::vector<double> m = parse_numbers(text, 16, option);
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
    throw Usage_error(option + ": the last row must be 0,0,0,1 (affine transforms only)");
  Eigen::Matrix3d linear;
  linear << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
  const Vector3 t(m[3], m[7], m[11]);
  const double determinant = linear.determinant();
  if (!std::isfinite(determinant) || std::abs(determinant) < 1e-300)
    throw Usage_error(option + ": the matrix is singular or its entries are too large");
  const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
  Oriented_point_cloud moved = cloud;
  for (Vector3& p : moved.points) p = linear * p + t;
  for (Vector3& n : moved.normals) {
    n = normal_matrix * n;
    const double length = n.norm();
    if (!(length > 0) || !std::isfinite(length)) throw Usage_error(option + ": a normal does not survive the matrix");
    n /= length;
  }
  for (const Vector3& p : moved.points)
    if (!p.allFinite()) throw Usage_error(option + ": the transformed coordinates overflow");
  cloud = std::move(moved);
}

void add_camera_options(CLI::App& sub, Camera_options& options, bool framing, int default_resolution) {
  options.resolution = default_resolution;
  sub.add_option("--camera", options.camera,
                 "Eye, centre and up: EX,EY,EZ,CX,CY,CZ,UX,UY,UZ" +
                     std::string(framing ? " (default: frame all inputs)" : " (default 0,0,4,0,0,0,0,1,0)"));
  sub.add_option("--fov", options.fov, "Vertical field of view in degrees (perspective)");
  sub.add_option("--near", options.near_plane, "Near plane (view depth from the eye)");
  sub.add_option("--far", options.far_plane, "Far plane (view depth from the eye)");
  sub.add_option("--resolution", options.resolution, "Image width and height in pixels")->capture_default_str();
  if (framing) {
    sub.add_flag("--ortho", options.orthographic, "Orthographic projection (auto-framed)");
    sub.add_option("--view-direction", options.view_direction, "Auto-framing: direction the camera looks in")
        ->capture_default_str();
  }
}

Camera make_camera(const Camera_options& options, const Vector3& lo, const Vector3& hi,
                   const std::optional<Camera>& fallback) {
  if (options.resolution <= 0 || options.resolution > 16384)
    throw Usage_error("--resolution: must be between 1 and 16384, got " + std::to_string(options.resolution));
  Camera camera;
  if (!options.camera.empty()) {
    const std::vector<double> v = parse_numbers(options.camera, 9, "--camera");
    camera.eye = Vector3(v[0], v[1], v[2]);
    camera.centre = Vector3(v[3], v[4], v[5]);
    camera.up = Vector3(v[6], v[7], v[8]);
    if (!fallback) {  // depth range of the box along this view
      const Vector3 forward = (camera.centre - camera.eye).normalized();
      double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
      for (int c = 0; c < 8; ++c) {
        const Vector3 corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
        const double z = forward.dot(corner - camera.eye);
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
      }
      const double margin = 0.02 * (zmax - zmin) + 1e-9;
      camera.far_plane = std::max(zmax + margin, 1e-6);
      camera.near_plane = std::max(zmin - margin, 1e-3 * camera.far_plane);
    }
  } else if (fallback) {
    camera = *fallback;
  } else {
    const std::vector<double> d = parse_numbers(options.view_direction, 3, "--view-direction");
    camera = frame_bounding_box(lo, hi, options.resolution, options.resolution, Vector3(d[0], d[1], d[2]));
    if (options.orthographic) {
      const double radius = std::max(0.5 * (hi - lo).norm(), 0.5);
      camera.projection = Camera::Projection::orthographic;
      camera.ortho_half_height = 1.02 * radius;
    }
  }
  camera.width = camera.height = options.resolution;
  if (options.fov) camera.fov_y_degrees = *options.fov;
  if (options.near_plane) camera.near_plane = *options.near_plane;
  if (options.far_plane) camera.far_plane = *options.far_plane;
  try {
    camera.validate();
  } catch (const Parameter_error& e) {
    throw Usage_error(e.what());
  }
  return camera;
}

nlohmann::json camera_json(const Camera& c) {
  return {{"eye", {c.eye.x(), c.eye.y(), c.eye.z()}},
          {"centre", {c.centre.x(), c.centre.y(), c.centre.z()}},
          {"up", {c.up.x(), c.up.y(), c.up.z()}},
          {"projection", c.projection == Camera::Projection::perspective ? "perspective" : "orthographic"},
          {"fov", c.fov_y_degrees},
          {"near", c.near_plane},
          {"far", c.far_plane},
          {"width", c.width},
          {"height", c.height}};
}

}  // namespace pmorph::cli
