// pmorph: thickened layered depth images (Radwan, Ohrhallinger & Wimmer 2014, Sec. 4-5).
#ifndef PMORPH_COLLISION_TLDI_H
#define PMORPH_COLLISION_TLDI_H

#include <pmorph/collision/splat_cloud.h>
#include <pmorph/render/camera.h>

#include <CGAL/tags.h>

#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

/// Build at most this many layers per pixel, front to back (default: all).
PMORPH_ADD_NAMED_PARAMETER(number_of_layers_t, number_of_layers)

namespace pmorph {

/// \ingroup PkgPmorphRef
/// One depth range of the thickened boundary along a pixel's view ray: the blended near and far depths
/// stored as their mean (the surface estimate) and half their difference, in view depth units.
struct Tldi_layer {
  float centre;
  float half_thickness;
  double near_depth() const { return double(centre) - half_thickness; }
  double far_depth() const { return double(centre) + half_thickness; }
};

/// \ingroup PkgPmorphRef
/// A TLDI: for every pixel the layers of the thickened boundary, front to back (non-overlapping).
class Tldi {
 public:
  Tldi() = default;
  const Camera& camera() const { return camera_; }
  int width() const { return camera_.width; }
  int height() const { return camera_.height; }
  /// Layers of pixel (i, j), i the column, j the row from the top.
  std::size_t number_of_layers(int i, int j) const { return offsets_[pixel(i, j) + 1] - offsets_[pixel(i, j)]; }
  const Tldi_layer& layer(int i, int j, std::size_t k) const { return layers_[offsets_[pixel(i, j)] + k]; }
  std::size_t total_layers() const { return layers_.size(); }
  std::size_t max_layers() const { return max_layers_; }
  /// Points whose centre lay in the camera's depth range (the others are culled).
  std::size_t points_drawn() const { return points_drawn_; }
  /// Bytes of the finished structure (per-pixel offsets + layers); sizeof(Tldi_layer) = 8 per pixel-layer.
  std::size_t memory_bytes() const {
    return offsets_.size() * sizeof(std::uint32_t) + layers_.size() * sizeof(Tldi_layer);
  }
  /// Peak bytes used while building (fragment lists included).
  std::size_t peak_build_bytes() const { return peak_build_bytes_; }

  friend Tldi build_tldi(const Splat_cloud&, const Camera&, std::size_t, bool);

 private:
  std::size_t pixel(int i, int j) const { return std::size_t(j) * camera_.width + i; }
  Camera camera_;
  std::vector<std::uint32_t> offsets_;
  std::vector<Tldi_layer> layers_;
  std::size_t max_layers_ = 0;
  std::size_t points_drawn_ = 0;
  std::size_t peak_build_bytes_ = 0;
};

/// Builds the TLDI of an engine-form cloud: at most `max_layers` layers per pixel (front to back).
/// Throws Parameter_error for a bad camera, Input_error for bad radii. An empty cloud gives an empty TLDI.
Tldi build_tldi(const Splat_cloud& cloud, const Camera& camera,
                std::size_t max_layers = std::numeric_limits<std::size_t>::max(), bool parallel = true);

/// \ingroup PkgPmorphRef
/// Builds the TLDI of `points` seen by `camera`. Named parameters: point_map (Point_set_3 needs none),
/// splat_radius | splat_radius_map | (radius_neighbors = 7, radius_scale = 0.65), splat_scale = 1,
/// number_of_layers (default all).
template <typename ConcurrencyTag = CGAL::Parallel_if_available_tag, typename PointRange,
          typename NP = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<!std::is_same<PointRange, Splat_cloud>::value>>
Tldi build_tldi(const PointRange& points, const Camera& camera, const NP& np = CGAL::parameters::default_values()) {
  const Splat_cloud cloud = internal::make_splat_cloud<ConcurrencyTag>(points, np);
  const std::size_t layers = CGAL::parameters::choose_parameter(
      CGAL::parameters::get_parameter(np, internal_np::number_of_layers_t{}), std::numeric_limits<std::size_t>::max());
  return build_tldi(cloud, camera, layers, std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value);
}

}  // namespace pmorph

#endif  // PMORPH_COLLISION_TLDI_H
