// Camera options shared by the render and collide commands, and parsing of comma-separated numbers.
#ifndef PMORPH_CLI_CAMERA_OPTIONS_H
#define PMORPH_CLI_CAMERA_OPTIONS_H

#include "cli.h"

#include <pmorph/render/camera.h>

#include <optional>
#include <string>
#include <vector>

namespace pmorph::cli {

/// Parses "a,b,c,..." into exactly `count` finite numbers; Usage_error naming `option` otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& option);

/// Applies the row-major 4 x 4 affine matrix `text` (16 numbers; empty: identity) to the points and, by the
/// inverse transpose of its linear part, renormalized, to the normals. Usage_error naming `option` when the
/// matrix is not affine, is singular or badly scaled (a transformed point or normal is not finite).
void apply_affine_transform(Oriented_point_cloud& cloud, const std::string& text, const std::string& option);

struct Camera_options {
  std::string camera;  ///< "EX,EY,EZ,CX,CY,CZ,UX,UY,UZ"; empty: the command's default
  std::optional<double> fov, near_plane, far_plane;
  int resolution = 1024;
  bool orthographic = false;
  std::string view_direction = "0,0,-1";  ///< auto-framing only
};

/// Declares --camera, --fov, --near, --far, --resolution (and --ortho / --view-direction when `framing`).
void add_camera_options(CLI::App& sub, Camera_options& options, bool framing, int default_resolution);

/// The camera the options describe. With no --camera: `fallback` when given, else a camera framing the
/// box [lo, hi] from --view-direction. --near/--far not given with --camera and no fallback: the box's
/// depth range along the view axis, with a margin.
Camera make_camera(const Camera_options& options, const Vector3& lo, const Vector3& hi,
                   const std::optional<Camera>& fallback);

nlohmann::json camera_json(const Camera& camera);

}  // namespace pmorph::cli

#endif  // PMORPH_CLI_CAMERA_OPTIONS_H
