// pmorph: thickened layered depth images (Radwan, Ohrhallinger & Wimmer 2014, Sec. 4-5).
#ifndef PMORPH_COLLISION_TLDI_H
#define PMORPH_COLLISION_TLDI_H

#include <pmorph/collision/splat_cloud.h>
#include <pmorph/internal/sub_progress.h>
#include <pmorph/render/camera.h>

#include <CGAL/tags.h>

#include <cstdint>
#include <limits>
#include <memory>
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

namespace internal {
struct Tldi_workspace_impl;
}

/// \ingroup PkgPmorphRef
/// The buffers of the rasterizer (footprints, tile bins, per-tile fragment lists, per-tile query state),
/// kept from one call of build_tldi / collide to the next: a scene re-rasterized every frame then reuses
/// them instead of allocating and clearing them again. One workspace serves one call at a time; results
/// do not depend on whether (or which) workspace is given.
class Tldi_workspace {
 public:
  Tldi_workspace();
  ~Tldi_workspace();
  Tldi_workspace(Tldi_workspace&&) noexcept;
  Tldi_workspace& operator=(Tldi_workspace&&) noexcept;
  /// Bytes currently held by the buffers.
  std::size_t memory_bytes() const;
  internal::Tldi_workspace_impl& impl() { return *impl_; }

 private:
  std::unique_ptr<internal::Tldi_workspace_impl> impl_;
};

/// \ingroup PkgPmorphRef
/// A TLDI: for every pixel the layers of the thickened boundary, front to back (non-overlapping). Stored
/// by 32 x 32 screen tiles: only tiles holding a layer have per-pixel offsets.
class Tldi {
 public:
  static constexpr int tile_size = 32;
  Tldi() = default;
  const Camera& camera() const { return camera_; }
  int width() const { return camera_.width; }
  int height() const { return camera_.height; }
  /// Layers of pixel (i, j), i the column, j the row from the top.
  std::size_t number_of_layers(int i, int j) const {
    const std::uint32_t* o = offsets(i, j);
    return o ? o[1] - o[0] : 0;
  }
  const Tldi_layer& layer(int i, int j, std::size_t k) const { return layers_[offsets(i, j)[0] + k]; }
  std::size_t total_layers() const { return layers_.size(); }
  std::size_t max_layers() const { return max_layers_; }
  /// Pixels holding at least one layer.
  std::size_t covered_pixels() const { return covered_pixels_; }
  /// Points whose centre lay in the camera's depth range (the others are culled).
  std::size_t points_drawn() const { return points_drawn_; }
  /// Bytes of the finished structure: sizeof(Tldi_layer) = 8 per pixel-layer, 4 per pixel of the tiles
  /// holding layers (offsets), 4 per tile.
  std::size_t memory_bytes() const {
    return (tile_slot_.size() + offsets_.size()) * sizeof(std::uint32_t) + layers_.size() * sizeof(Tldi_layer);
  }
  /// Peak bytes used while building (rasterizer buffers included).
  std::size_t peak_build_bytes() const { return peak_build_bytes_; }

  friend Tldi build_tldi(const Splat_cloud&, const Camera&, std::size_t, bool, Tldi_workspace*,
                         const Progress_callback&);

 private:
  static constexpr std::uint32_t no_tile = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::size_t tile_pixels = std::size_t(tile_size) * tile_size;
  /// The pixel's offsets pair into layers_, or null when its tile holds no layer.
  const std::uint32_t* offsets(int i, int j) const {
    const std::size_t t = std::size_t(j / tile_size) * tiles_x_ + std::size_t(i / tile_size);
    if (tile_slot_.empty() || tile_slot_[t] == no_tile) return nullptr;
    return offsets_.data() + tile_slot_[t] * (tile_pixels + 1) + std::size_t(j % tile_size) * tile_size +
           std::size_t(i % tile_size);
  }
  Camera camera_;
  std::size_t tiles_x_ = 0;
  std::vector<std::uint32_t> tile_slot_;  // per tile: its block of offsets_, or no_tile
  std::vector<std::uint32_t> offsets_;    // per stored tile: tile_pixels + 1 offsets (row-major in the tile)
  std::vector<Tldi_layer> layers_;
  std::size_t max_layers_ = 0;
  std::size_t covered_pixels_ = 0;
  std::size_t points_drawn_ = 0;
  std::size_t peak_build_bytes_ = 0;
};

/// Builds the TLDI of an engine-form cloud: at most `max_layers` layers per pixel (front to back).
/// Throws Parameter_error for a bad camera, Input_error for bad radii. An empty cloud gives an empty TLDI.
/// `workspace` (optional) keeps the rasterizer's buffers for the next call. `callback` (optional) is told
/// the fraction done before any work, between chunks of points of the projection and binning passes and
/// between tiles of the layer peeling (a few ms apart); when it returns false the build stops there and
/// throws Operation_cancelled (nothing is returned; the workspace stays reusable).
Tldi build_tldi(const Splat_cloud& cloud, const Camera& camera,
                std::size_t max_layers = std::numeric_limits<std::size_t>::max(), bool parallel = true,
                Tldi_workspace* workspace = nullptr, const Progress_callback& callback = {});

/// \ingroup PkgPmorphRef
/// Builds the TLDI of `points` seen by `camera`. Named parameters: point_map (Point_set_3 needs none),
/// splat_radius | splat_radius_map | (radius_neighbors = 7, radius_scale = 0.65), splat_scale = 1,
/// number_of_layers (default all), callback (CGAL's: `std::function<bool(double)>`, fraction done, the
/// radius estimation included; false stops the work: Operation_cancelled, nothing returned).
template <typename ConcurrencyTag = CGAL::Parallel_if_available_tag, typename PointRange,
          typename NP = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<!std::is_same<PointRange, Splat_cloud>::value>>
Tldi build_tldi(const PointRange& points, const Camera& camera, const NP& np = CGAL::parameters::default_values()) {
  const Progress_callback callback = CGAL::parameters::choose_parameter(
      CGAL::parameters::get_parameter(np, CGAL::internal_np::callback), Progress_callback());
  const Splat_cloud cloud = internal::make_splat_cloud<ConcurrencyTag>(points, np, callback, 0.0, 0.5);
  const std::size_t layers = CGAL::parameters::choose_parameter(
      CGAL::parameters::get_parameter(np, internal_np::number_of_layers_t{}), std::numeric_limits<std::size_t>::max());
  const double begin = internal::estimates_radii(np) ? 0.5 : 0.0;  // no estimation: the build is the whole run
  return build_tldi(cloud, camera, layers, std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value, nullptr,
                    internal::sub_progress(callback, begin, 1.0));
}

}  // namespace pmorph

#endif  // PMORPH_COLLISION_TLDI_H
