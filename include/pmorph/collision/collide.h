// pmorph: collision and separation distance between point clouds through their TLDIs (Sec. 6).
#ifndef PMORPH_COLLISION_COLLIDE_H
#define PMORPH_COLLISION_COLLIDE_H

#include <pmorph/collision/splat_cloud.h>
#include <pmorph/collision/tldi.h>
#include <pmorph/render/camera.h>

#include <CGAL/tags.h>

#include <cstdint>
#include <optional>
#include <type_traits>
#include <vector>

/// The thickness compression factor rho of Sec. 6.1 (default 0.05).
PMORPH_ADD_NAMED_PARAMETER(compression_factor_t, compression_factor)
/// Whether to run the early rejection test of Sec. 6.2 first (default true).
PMORPH_ADD_NAMED_PARAMETER(early_rejection_t, early_rejection)
/// Whether to find every colliding pixel (default true) or stop at the first collision found.
PMORPH_ADD_NAMED_PARAMETER(all_colliding_pixels_t, all_colliding_pixels)
/// Treat the clouds as closed surfaces bounding solids (default false; see Collision_options::solid).
PMORPH_ADD_NAMED_PARAMETER(solid_t, solid)
/// Also test the span between the front and back surfaces of stacked layers (see Collision_options; in the
/// CGAL-style collide, default true when both clouds are oriented splats, else false).
PMORPH_ADD_NAMED_PARAMETER(stack_surfaces_t, stack_surfaces)

namespace pmorph {

struct Collision_options {
  double compression_factor = 0.05;
  bool early_rejection = true;
  bool all_colliding_pixels = true;
  /// pmorph's addition, off in the paper: treat both clouds as closed surfaces bounding solids, so that a
  /// layer of one lying between an entry and an exit layer of the other (containment, deep interpenetration
  /// between pixel samples) is a collision too. Needs all layers at the pixels both clouds cover.
  bool solid = false;
  /// pmorph's addition, off in the paper: which surface estimates of a layer are compressed and tested.
  /// The paper's test (off) uses only the layer's centre, the mean of its blended near and far depths, and
  /// names the exact surface of stacks as future work; Sec. 4.2 defines the surface of a layer by one or two
  /// maximal balls, grown from its entry and from its exit. On: the centres of the layer's front and back
  /// cylinder groups (its near and far ends less one blended cylinder) are tested too, each compressed by
  /// the factor about itself (where all of a layer's cylinders overlap they coincide with the centre). A
  /// grazing ray through a silhouette fold crosses the surface near both ends of the stack, not at its
  /// centre, which is where the paper's test misses rim contacts: on the benchmark's full grid this removes
  /// nearly all false negatives at a given factor, but stacks beside the silhouette add false positives
  /// (benchmark/README.md), hence off by default.
  bool stack_surfaces = false;
  bool parallel = true;
  /// Optional buffers reused from one call to the next (see Tldi_workspace); not owned.
  Tldi_workspace* workspace = nullptr;
  /// Optional progress (fraction done) and cancellation: told before any work, between chunks of points of
  /// both clouds' projection and binning and between shared tiles of the query (a few ms apart). When it
  /// returns false the query stops there and throws Operation_cancelled: nothing is returned, since a
  /// result built from part of the tiles would read as a wrong "no collision".
  Progress_callback callback;
};

/// \ingroup PkgPmorphRef
struct Collision_result {
  bool collides = false;
  /// Unsigned separation along the view rays (Sec. 6.4): the smallest gap between compressed layers of
  /// the two clouds over the pixels both cover; 0 when they collide; empty when no pixel sees both.
  std::optional<double> distance;
  /// Pixels (j * width + i) where layers of the two clouds overlap, increasing. With
  /// all_colliding_pixels = false, a subset (at least one pixel when they collide).
  std::vector<std::uint32_t> colliding_pixels;
  /// collide_many: one entry per small cloud, true when it collides with the large one.
  std::vector<bool> colliding_parts;
  std::size_t layers_a = 0, layers_b = 0;              ///< most layers built at one pixel
  std::size_t layers_built_a = 0, layers_built_b = 0;  ///< layers built over all pixels (on demand)
  std::size_t early_decided_pixels = 0;                ///< pixels settled by the early rejection test
  std::size_t shared_pixels = 0;                       ///< pixels covered by both clouds
  std::size_t points_drawn_a = 0, points_drawn_b = 0;  ///< points inside the depth range (others culled)
  double build_ms = 0;  ///< projection of both clouds and binning into the screen tiles both touch
  double query_ms = 0;  ///< per shared tile: fragment lists, layers on demand, early rejection, comparison
  std::size_t peak_bytes = 0;  ///< rasterizer buffers (workspace) + per-tile query state
};

/// Collision of two engine-form clouds seen by `camera`. Per pixel: the early rejection test (front layer
/// of one against the back layer of the other, both ways) when enabled; otherwise, or when it does not
/// decide, both clouds' layers are built front to back on demand and merged in depth order, so each layer
/// of B is compared only with the layers of A it lies between (the CPU form of "the other cloud clipped
/// between consecutive layers"); the pixel stops at its first overlap. Layers are compressed about their
/// centre by the compression factor before the overlap test. A cloud that is empty or entirely culled
/// (behind the camera, outside the frustum) collides with nothing: collides = false, no distance.
/// Throws Parameter_error (camera, compression factor) / Input_error (radii, coordinates), and
/// Operation_cancelled when options.callback stops it.
Collision_result collide(const Splat_cloud& a, const Splat_cloud& b, const Camera& camera,
                         const Collision_options& options = Collision_options());

/// The same query for several compression factors from one rasterization and one sweep over the shared
/// tiles (each tile's fragment lists and each pixel's layers are made once for all factors;
/// options.compression_factor is ignored): what the benchmark's rho sweep needs. Each result carries the
/// shared build time and the sweep's query time.
std::vector<Collision_result> collide_for_each_compression(const Splat_cloud& a, const Splat_cloud& b,
                                                           const Camera& camera, const std::vector<double>& factors,
                                                           const Collision_options& options = Collision_options());

/// Several small clouds against one large one in a single pass: the small ones are rasterized together as
/// one labelled cloud (at most 64); `colliding_parts[k]` tells whether small cloud k collides with `large`.
Collision_result collide_many(const Splat_cloud& large, const std::vector<Splat_cloud>& small, const Camera& camera,
                              const Collision_options& options = Collision_options());

/// \ingroup PkgPmorphRef
/// CGAL-style entry: `a` and `b` are point ranges of the same type (Point_set_3 needs no map). Named
/// parameters, applied to both: point_map, normal_map; radii as in build_tldi (splat_radius |
/// splat_radius_map | radius_neighbors = 7 / radius_scale = 0.65, splat_scale = 1); oriented_splats
/// (default: true when the range carries normals, a normal_map or a Point_set_3 with a normal property);
/// compression_factor (0.05), early_rejection (true), all_colliding_pixels (true), solid (false),
/// stack_surfaces (default: true when both clouds are oriented splats, else false); callback (CGAL's:
/// `std::function<bool(double)>`, fraction done, both radius estimations included; false stops the work:
/// Operation_cancelled, nothing returned). Radii estimation is not counted in the timings.
///
/// The defaults follow benchmark/README.md "Stack spans" (full grid, rho 0.05): oriented splats with stack
/// surfaces meet issue 5's goals (bunny FN 0 / FP 0.054 %, armadillo FN 0 / FP 0.269 %). Without normals
/// the splats are the paper's cylinders and its test is kept: with cylinders the stack surfaces raise the
/// false positives to 0.59 % / 0.84 % (the stacks beside the silhouette), so they stay off there.
template <typename ConcurrencyTag = CGAL::Parallel_if_available_tag, typename PointRange,
          typename NP = CGAL::parameters::Default_named_parameters,
          typename = std::enable_if_t<!std::is_same<PointRange, Splat_cloud>::value>>
Collision_result collide(const PointRange& a, const PointRange& b, const Camera& camera,
                         const NP& np = CGAL::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  Collision_options options;
  options.compression_factor = choose_parameter(get_parameter(np, internal_np::compression_factor_t{}), 0.05);
  options.early_rejection = choose_parameter(get_parameter(np, internal_np::early_rejection_t{}), true);
  options.all_colliding_pixels = choose_parameter(get_parameter(np, internal_np::all_colliding_pixels_t{}), true);
  options.solid = choose_parameter(get_parameter(np, internal_np::solid_t{}), false);
  options.parallel = std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value;
  const Progress_callback callback = choose_parameter(get_parameter(np, CGAL::internal_np::callback), Progress_callback());
  // Progress: the radius estimations (when made) 0-25 % and 25-50 %, the query the rest.
  const double begin = internal::estimates_radii(np) ? 0.5 : 0.0;
  const Splat_cloud sa = internal::make_splat_cloud<ConcurrencyTag>(a, np, callback, 0.0, 0.25);
  const Splat_cloud sb = internal::make_splat_cloud<ConcurrencyTag>(b, np, callback, 0.25, 0.5);
  const bool oriented = !sa.normals.empty() && !sb.normals.empty();
  options.stack_surfaces = choose_parameter(get_parameter(np, internal_np::stack_surfaces_t{}), oriented);
  options.callback = internal::sub_progress(callback, begin, 1.0);
  return collide(sa, sb, camera, options);
}

}  // namespace pmorph

#endif  // PMORPH_COLLISION_COLLIDE_H
