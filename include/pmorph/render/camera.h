// pmorph: the camera shared by the splat renderer and the TLDI rasterizer (perspective or orthographic).
#ifndef PMORPH_RENDER_CAMERA_H
#define PMORPH_RENDER_CAMERA_H

#include <pmorph/point_cloud.h>

#include <Eigen/Geometry>

#include <vector>

namespace pmorph {

/// \ingroup PkgPmorphRef
/// A pinhole (perspective) or orthographic camera with a W x H pixel grid.
///
/// Depth is the *view depth*: the distance from the eye along the viewing axis (centre - eye), in the
/// units of the scene, so that TLDI layers and separation distances are lengths, not normalized device
/// depths. Only points whose view depth lies in [near_plane, far_plane] are drawn (frustum culling of the
/// splat centres). Pixel (0, 0) is the top-left one; pixel (i, j) covers [i, i+1) x [j, j+1).
struct Camera {
  enum class Projection { perspective, orthographic };

  Projection projection = Projection::perspective;
  Vector3 eye{0, 0, 4};
  Vector3 centre{0, 0, 0};
  Vector3 up{0, 1, 0};
  double fov_y_degrees = 90;      ///< vertical field of view (perspective)
  double ortho_half_height = 1;   ///< half the height of the view volume (orthographic)
  double near_plane = 1;
  double far_plane = 6;
  int width = 1024;
  int height = 1024;

  /// Throws Parameter_error naming the offending member: non-positive or huge resolution (> 16384),
  /// eye == centre, up parallel to the view axis, fov outside (0, 180), near >= far, non-finite values,
  /// a non-positive near plane under perspective.
  void validate() const;
};

/// The camera's orthonormal frame and projection constants, computed once (validates the camera).
class Camera_view {
 public:
  explicit Camera_view(const Camera& camera);

  const Camera& camera() const { return camera_; }
  /// Coordinates in the view frame: x right, y up, z the view depth.
  Vector3 to_view(const Vector3& p) const {
    const Vector3 d = p - camera_.eye;
    return Vector3(right_.dot(d), up_.dot(d), forward_.dot(d));
  }
  /// Continuous pixel coordinates (x to the right, y downwards) of a view-frame point with z > 0.
  /// (Inline: the rasterizer calls it once per point per frame.)
  void to_pixel(const Vector3& v, double& px, double& py) const {
    const double s = camera_.projection == Camera::Projection::perspective ? 1.0 / v.z() : 1.0;
    px = (v.x() * s / half_width_ * 0.5 + 0.5) * camera_.width;
    py = (0.5 - v.y() * s / half_height_ * 0.5) * camera_.height;
  }
  /// Pixels per scene unit for a length parallel to the image plane at view depth z.
  double pixels_per_unit(double z) const {
    const double s = camera_.projection == Camera::Projection::perspective ? 1.0 / z : 1.0;
    return s * camera_.height / (2.0 * half_height_);
  }
  /// Length of the view ray through the centre of pixel (i, j) per unit of view depth (1 when orthographic):
  /// multiplies a depth difference to give the distance along that ray.
  double ray_length_factor(int i, int j) const;
  /// True when the view depth z lies between the near and far planes.
  bool in_depth_range(double z) const { return z >= camera_.near_plane && z <= camera_.far_plane; }
  const Vector3& forward() const { return forward_; }
  const Vector3& right() const { return right_; }
  const Vector3& up() const { return up_; }

 private:
  Camera camera_;
  Vector3 forward_, right_, up_;
  double half_width_;   // perspective: tan(fov_x / 2); orthographic: half width of the view volume
  double half_height_;  // perspective: tan(fov_y / 2); orthographic: half height
};

/// A perspective camera that sees the whole box [bbox_min, bbox_max] from `view_direction` (the direction
/// the camera looks in), with near/far planes hugging the box's bounding sphere. A degenerate (single point)
/// box is framed as a box of size 1.
Camera frame_bounding_box(const Vector3& bbox_min, const Vector3& bbox_max, int width, int height,
                          const Vector3& view_direction = Vector3(0, 0, -1), const Vector3& up = Vector3(0, 1, 0),
                          double fov_y_degrees = 40);

/// The bounding box of a set of clouds (throws Input_error when they hold no point).
void bounding_box(const std::vector<const Oriented_point_cloud*>& clouds, Vector3& bbox_min, Vector3& bbox_max);

}  // namespace pmorph

#endif  // PMORPH_RENDER_CAMERA_H
