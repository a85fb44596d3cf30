// pmorph: batch projection of a point range onto a point set surface (CGAL point-set function style).
#ifndef PMORPH_PSS_PROJECT_POINTS_H
#define PMORPH_PSS_PROJECT_POINTS_H

#include <pmorph/error.h>
#include <pmorph/internal/is_point_set_3.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/internal/spatial_order.h>
#include <pmorph/internal/sub_progress.h>
#include <pmorph/named_parameters.h>
#include <pmorph/pss/point_set_surface.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_utils.h>

#include <cstddef>
#include <iterator>
#include <memory>
#include <type_traits>
#include <vector>

/// `pmorph::parameters::pss_parameters(Pss_parameters)`: the model parameters of the surface built by
/// project_points(points, kind, out, np).
PMORPH_ADD_NAMED_PARAMETER(pss_parameters_t, pss_parameters)

namespace pmorph {
namespace internal {

/// Positions of a range through its point map (CGAL::Point_set_3 needs none), in double precision. A range
/// of pmorph::Vector3 with no point map is taken as is.
template <typename PointRange, typename NP>
std::vector<Vector3> positions_from_range(const PointRange& points, const NP& np) {
  using Value = typename std::iterator_traits<typename PointRange::const_iterator>::value_type;
  constexpr bool has_point_map =
      !std::is_same<typename CGAL::internal_np::Get_param<typename NP::base, CGAL::internal_np::point_t>::type,
                    CGAL::internal_np::Param_not_found>::value;
  if constexpr (std::is_same<Value, Vector3>::value && !has_point_map) {
    return std::vector<Vector3>(points.begin(), points.end());
  } else {
    using Helper = CGAL::Point_set_processing_3_np_helper<PointRange, NP>;
    const auto point_map = Helper::get_const_point_map(points, np);
    std::vector<Vector3> out;
    out.reserve(std::size_t(std::distance(points.begin(), points.end())));
    for (const auto& item : points) {
      const auto& p = get(point_map, item);
      out.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    return out;
  }
}

/// Positions and normals of a range; throws Input_error when it has no normals.
template <typename PointRange, typename NP>
Oriented_point_cloud oriented_cloud_from_range(const PointRange& points, const NP& np) {
  using Helper = CGAL::Point_set_processing_3_np_helper<PointRange, NP>;
  Oriented_point_cloud cloud;
  cloud.points = positions_from_range(points, np);
  bool has_normals = Helper::has_normal_map();
  if constexpr (Is_point_set_3<PointRange>::value) has_normals = points.has_normal_map();
  if (!has_normals) throw Input_error("project_points: the points have no normals (give a normal_map)");
  if constexpr (Helper::has_normal_map()) {
    const auto normal_map = Helper::get_normal_map(points, np);
    cloud.normals.reserve(cloud.points.size());
    for (const auto& item : points) {
      const auto& n = get(normal_map, item);
      cloud.normals.emplace_back(CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z()));
    }
  }
  return cloud;
}

}  // namespace internal

/// \ingroup PkgPmorphPss
/// Projects every point of `points` onto `surface` (Surface_projection::point, normal, status, iterations)
/// and writes one Surface_projection per point to `out`, in the order of the range.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`.
/// Results are bit-identical whatever the thread count (every projection is independent).
/// \param points a range of CGAL points (or of pmorph::Vector3)
/// \param np optional: `point_map` (default: identity, or the point map of a `CGAL::Point_set_3`),
/// `callback` (`std::function<bool(double)>`, fraction done; return false to stop).
/// \return false when the callback stopped the run; nothing is written then.
template <typename ConcurrencyTag, typename PointRange, typename OutputIterator,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
bool project_points(const PointRange& points, const Point_set_surface& surface, OutputIterator out,
                    const NamedParameters& np = CGAL::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const Progress_callback callback =
      choose_parameter(get_parameter(np, CGAL::internal_np::callback), Progress_callback());
  if (callback && !callback(0.0)) return false;
  const std::vector<Vector3> queries = internal::positions_from_range(points, np);
  // Processed along a space-filling curve (cache friendly), each result written to its query's slot. The
  // curve's sort (~100 ms at 10^6 points) polls: 0-5 % of the progress.
  std::vector<std::size_t> order;
  if (!internal::spatial_order(queries, surface.support(), internal::sub_progress(callback, 0.0, 0.05), order))
    return false;
  std::vector<Surface_projection> result(queries.size());
  const bool done = internal::parallel_for_each_index<ConcurrencyTag>(
      queries.size(), [&](std::size_t k) { result[order[k]] = surface.project(queries[order[k]]); },
      internal::sub_progress(callback, 0.05, 1.0));
  if (!done) return false;
  std::copy(result.begin(), result.end(), out);
  return true;
}

/// \ingroup PkgPmorphPss
/// Builds the point set surface of kind `kind` on the oriented points of the range and projects those same
/// points onto it: the PSS smoothing of MeshLab's MLS filters. Writes one Surface_projection per point.
///
/// \param np optional: `point_map`, `normal_map` (required unless the range is a `CGAL::Point_set_3` with
/// normals), `pmorph::parameters::pss_parameters(Pss_parameters)` (default: automatic scale), `callback`.
/// Throws Input_error when the points have no normals, see also make_point_set_surface().
template <typename ConcurrencyTag, typename PointRange, typename OutputIterator,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
bool project_points(const PointRange& points, Surface_kind kind, OutputIterator out,
                    const NamedParameters& np = CGAL::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  Pss_parameters parameters =
      choose_parameter(get_parameter(np, internal_np::pss_parameters_t_value), Pss_parameters());
  if (!parameters.callback)
    parameters.callback = choose_parameter(get_parameter(np, CGAL::internal_np::callback), Progress_callback());
  std::unique_ptr<Point_set_surface> surface;
  try {
    surface = make_point_set_surface(kind, internal::oriented_cloud_from_range(points, np), parameters);
  } catch (const Operation_cancelled&) {
    return false;
  }
  return project_points<ConcurrencyTag>(points, *surface, out, np);
}

}  // namespace pmorph

#endif  // PMORPH_PSS_PROJECT_POINTS_H
