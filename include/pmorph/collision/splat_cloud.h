// pmorph: the engine form of a point cloud for the TLDI (positions, radii, an optional rigid motion), and
// the CGAL-style adaptor that fills it from any point range with property maps.
#ifndef PMORPH_COLLISION_SPLAT_CLOUD_H
#define PMORPH_COLLISION_SPLAT_CLOUD_H

#include <pmorph/error.h>
#include <pmorph/internal/is_point_set_3.h>
#include <pmorph/internal/sub_progress.h>
#include <pmorph/named_parameters.h>
#include <pmorph/point_cloud.h>

#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <array>
#include <string>
#include <type_traits>
#include <vector>

/// A global splat radius (all points): the paper's "globally uniform sampling density".
PMORPH_ADD_NAMED_PARAMETER(splat_radius_t, splat_radius)
/// A property map from the range's value type to a per-point radius (FT or double).
PMORPH_ADD_NAMED_PARAMETER(splat_radius_map_t, splat_radius_map)
/// k of the k-nearest-neighbour radius estimate (default 7, the paper's value).
PMORPH_ADD_NAMED_PARAMETER(radius_neighbors_t, radius_neighbors)
/// Factor of the k-th neighbour distance in the radius estimate (default 0.65, the paper's value).
PMORPH_ADD_NAMED_PARAMETER(radius_scale_t, radius_scale)
/// Multiplies every radius, however obtained (default 1): the "splat scale" of the paper's Table 3.
PMORPH_ADD_NAMED_PARAMETER(splat_scale_t, splat_scale)
/// Oriented discs along the points' normals (true) or the paper's view-aligned cylinders (false). Default:
/// true when the range carries normals (a `normal_map`, or a `CGAL::Point_set_3` with a normal property),
/// false otherwise; true without normals fits them (estimate_normals: PCA of 10 neighbours).
PMORPH_ADD_NAMED_PARAMETER(oriented_splats_t, oriented_splats)

namespace pmorph {

/// \ingroup PkgPmorphRef
/// A cloud as the TLDI rasterizer sees it. Radii: `radii` (one per point) when not empty, else `radius`.
/// `transform` (row-major 3 x 4, [R | t]) is applied to the points while rasterizing, so that a rigidly
/// moving cloud needs no copy per frame.
///
/// `normals` (one unit vector per point, orientation irrelevant) when not empty make the splats oriented
/// discs instead of the paper's view-aligned cylinders (pmorph's addition): a disc of radius r_i in the
/// point's tangent plane projects to an ellipse (narrow where the surface is seen edge-on, at least half a
/// pixel wide), and at each pixel its depth interval is [z - r_i, z + r_i] about the depth z where the
/// pixel's ray meets that plane (kept within the ball), so layers follow the surface across a splat's
/// footprint. The normals are turned by `transform`'s linear part.
struct Splat_cloud {
  std::vector<Vector3> points;
  std::vector<double> radii;
  std::vector<Vector3> normals;
  double radius = 0;
  std::array<double, 12> transform{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

  /// Throws Input_error / Parameter_error when the radii are missing, negative, non-finite or mismatched,
  /// or the normals mismatched, zero or non-finite.
  void validate(const std::string& name) const;
  void set_transform(const std::array<double, 16>& row_major_4x4);
};

/// Fills `radii` with knn_splat_radii(points, k, scale) (then multiplied by `splat_scale`). `callback` as in
/// knn_splat_radii (Operation_cancelled when it stops the estimation; `radii` is then left unchanged).
void estimate_radii(Splat_cloud& cloud, unsigned int k = 7, double scale = 0.65, double splat_scale = 1.0,
                    bool parallel = true, const Progress_callback& callback = {});

/// Fills `normals` with unit normals fitted to each point's k nearest neighbours (the eigenvector of the
/// smallest eigenvalue of their covariance: PCA), for oriented splats. Throws Input_error with k or fewer
/// points.
void estimate_normals(Splat_cloud& cloud, unsigned int k = 10, bool parallel = true);

namespace internal {

/// True when make_splat_cloud estimates the radii from the points (no splat_radius, no splat_radius_map).
template <typename NP>
bool estimates_radii(const NP& np) {
  constexpr bool has_map = !CGAL::parameters::is_default_parameter<NP, internal_np::splat_radius_map_t>::value;
  return !has_map &&
         CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::splat_radius_t{}), 0.0) == 0;
}

/// True when the range carries normals: a normal_map given, or a CGAL::Point_set_3 with a normal property.
template <typename PointRange, typename NP>
bool has_normals(const PointRange& points, const NP&) {
  if constexpr (Is_point_set_3<PointRange>::value)
    return !CGAL::parameters::is_default_parameter<NP, CGAL::internal_np::normal_t>::value || points.has_normal_map();
  else
    return CGAL::Point_set_processing_3_np_helper<PointRange, NP>::has_normal_map();
}

/// True when make_splat_cloud makes oriented splats (the oriented_splats parameter, else has_normals).
template <typename PointRange, typename NP>
bool makes_oriented_splats(const PointRange& points, const NP& np) {
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::oriented_splats_t{}),
                                            has_normals(points, np));
}

/// Reads the points of any range through its point map (CGAL's helper: Point_set_3 works with no map), the
/// normals when oriented splats are made (makes_oriented_splats: through the normal map, else fitted by
/// estimate_normals) and the radius options of `np` (splat_radius, splat_radius_map, else
/// k-nearest-neighbour estimate, which reports to `callback` as fractions in [begin, end]:
/// Operation_cancelled when it stops).
template <typename ConcurrencyTag, typename PointRange, typename NP>
Splat_cloud make_splat_cloud(const PointRange& points, const NP& np, const Progress_callback& callback = {},
                             double begin = 0, double end = 1) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using Helper = CGAL::Point_set_processing_3_np_helper<PointRange, NP>;
  const auto point_map = Helper::get_const_point_map(points, np);
  Splat_cloud cloud;
  for (const auto& element : points) {
    const auto& p = get(point_map, element);
    cloud.points.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  constexpr bool parallel = std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value;
  if (makes_oriented_splats(points, np) && !cloud.points.empty()) {
    bool read = false;
    if constexpr (Helper::has_normal_map()) {
      if (has_normals(points, np)) {
        const auto normal_map = Helper::get_normal_map(points, np);
        for (const auto& element : points) {
          const auto& n = get(normal_map, element);
          const Vector3 normal(CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z()));
          // Zero or non-finite normals stay so: Splat_cloud::validate names them.
          cloud.normals.push_back(normal.norm() > 0 ? Vector3(normal.normalized()) : normal);
        }
        read = true;
      }
    }
    if (!read) estimate_normals(cloud, 10, parallel);
  }
  const double splat_scale = choose_parameter(get_parameter(np, internal_np::splat_scale_t{}), 1.0);
  if (!(splat_scale > 0)) throw Parameter_error("splat_scale: must be positive");
  const double global = choose_parameter(get_parameter(np, internal_np::splat_radius_t{}), 0.0);
  constexpr bool has_map = !CGAL::parameters::is_default_parameter<NP, internal_np::splat_radius_map_t>::value;
  if (global != 0) {
    if (!(global > 0)) throw Parameter_error("splat_radius: must be positive");
    cloud.radius = global * splat_scale;
  } else if constexpr (has_map) {
    const auto radius_map = get_parameter(np, internal_np::splat_radius_map_t{});
    for (const auto& element : points) cloud.radii.push_back(CGAL::to_double(get(radius_map, element)) * splat_scale);
  } else {
    const unsigned int k = choose_parameter(get_parameter(np, internal_np::radius_neighbors_t{}), 7u);
    const double scale = choose_parameter(get_parameter(np, internal_np::radius_scale_t{}), 0.65);
    if (!cloud.points.empty())
      estimate_radii(cloud, k, scale, splat_scale, parallel, sub_progress(callback, begin, end));
  }
  return cloud;
}

}  // namespace internal
}  // namespace pmorph

#endif  // PMORPH_COLLISION_SPLAT_CLOUD_H
