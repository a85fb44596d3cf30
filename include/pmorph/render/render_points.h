// pmorph: shaded splat rendering of point clouds to an image (the TLDI rasterizer's front layer).
#ifndef PMORPH_RENDER_RENDER_POINTS_H
#define PMORPH_RENDER_RENDER_POINTS_H

#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud.h>
#include <pmorph/render/camera.h>
#include <pmorph/render/image.h>

#include <cstdint>
#include <vector>

namespace pmorph {

/// \ingroup PkgPmorphRef
/// One cloud to draw. Radii: `radii` (one per point) if given, else `radius` if positive, else
/// knn_splat_radii(points) (k = 7, scale 0.65). The points are referenced, not copied.
struct Render_cloud {
  const Oriented_point_cloud* cloud = nullptr;
  Rgb colour{90, 140, 220};
  std::vector<double> radii;
  double radius = 0;
  std::vector<Rgb> point_colours;         ///< optional, one per point, overrides `colour`
  std::vector<std::uint8_t> highlighted;  ///< optional, one per point: nonzero points drawn in highlight colour
};

struct Render_options {
  Rgb background{255, 255, 255};
  Rgb highlight{220, 30, 30};
  /// Optional W x H mask (row-major, top row first): nonzero pixels are tinted with the highlight colour,
  /// e.g. the colliding pixels returned by pmorph::collide.
  std::vector<std::uint8_t> highlight_pixels;
  double ambient = 0.25;  ///< Lambert shading: ambient + (1 - ambient) |n . l|, headlight from the camera
  bool parallel = true;
  /// Optional progress (fraction done) and cancellation: told before any work, during the radius
  /// estimation, between chunks of points of the projection and binning and between tiles of the shading
  /// (a few ms apart). When it returns false the rendering stops and throws Operation_cancelled: no image.
  Progress_callback callback;
};

/// Splat rendering (visibility, blending, normalization of the standard three-pass pipeline): per pixel the
/// front-most cylinder and every splat overlapping it in depth are blended with Gaussian weights exp(-x^2);
/// colours are shaded by the blended normal (unoriented normals welcome: |n . l|). Clouds without normals
/// are shaded by depth instead. All clouds are depth-tested together. Throws Parameter_error for a bad
/// camera or mask size, Input_error for inconsistent clouds, Operation_cancelled when options.callback
/// stops it.
Image render_points(const std::vector<Render_cloud>& clouds, const Camera& camera,
                    const Render_options& options = Render_options());

}  // namespace pmorph

#endif  // PMORPH_RENDER_RENDER_POINTS_H
