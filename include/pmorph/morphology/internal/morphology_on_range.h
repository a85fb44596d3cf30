// pmorph internal: the CGAL-style front of dilate() and erode(): named parameters, point/normal maps,
// the point set surface, the output iterator.
#ifndef PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_ON_RANGE_H
#define PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_ON_RANGE_H

#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/named_parameters.h>
#include <pmorph/pss/project_points.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/tags.h>

#include <chrono>
#include <memory>
#include <type_traits>
#include <utility>

/// `pmorph::parameters::spacing(h)`: output spacing of dilate() / erode().
PMORPH_ADD_NAMED_PARAMETER(spacing_t, spacing)
/// `pmorph::parameters::surface_kind(Surface_kind)`: the point set surface of the input (default APSS).
PMORPH_ADD_NAMED_PARAMETER(surface_kind_t, surface_kind)
/// `pmorph::parameters::pss_scale(sigma)`: its kernel support (default: default_pss_scale of the input).
PMORPH_ADD_NAMED_PARAMETER(pss_scale_t, pss_scale)
/// `pmorph::parameters::projection_parameters(Morphological_projection_parameters)`: the projection's knobs.
PMORPH_ADD_NAMED_PARAMETER(projection_parameters_t, projection_parameters)
/// `pmorph::parameters::max_points(n)`: memory budget, in estimated output points (default 50 000 000).
PMORPH_ADD_NAMED_PARAMETER(max_points_t, max_points)

namespace pmorph::internal {

template <typename ConcurrencyTag, typename PointRange, typename Element, typename OutputIterator, typename NP>
Morphology_report morphology_on_range(Morphology_side side, const PointRange& points, const Element& element,
                                      OutputIterator out, const NP& np) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using Helper = CGAL::Point_set_processing_3_np_helper<PointRange, NP>;
  using Kernel = typename Helper::Geom_traits;
#ifndef CGAL_LINKED_WITH_TBB
  static_assert(!std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value,
                "Parallel_tag is enabled but TBB is unavailable.");
#endif
  Pss_parameters pss;
  pss.scale = choose_parameter(get_parameter(np, internal_np::pss_scale_t_value), 0.0);
  const Surface_kind kind = choose_parameter(get_parameter(np, internal_np::surface_kind_t_value), Surface_kind::apss);
  Morphology_sampling_parameters parameters;
  parameters.spacing = choose_parameter(get_parameter(np, internal_np::spacing_t_value), 0.0);
  parameters.max_points =
      std::size_t(choose_parameter(get_parameter(np, internal_np::max_points_t_value), parameters.max_points));
  parameters.random_seed = std::uint64_t(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u));
  parameters.callback = choose_parameter(get_parameter(np, CGAL::internal_np::callback), Progress_callback());
  parameters.parallel = std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value;
  parameters.projection = choose_parameter(get_parameter(np, internal_np::projection_parameters_t_value),
                                           Morphological_projection_parameters());
  pss.callback = parameters.callback;
  std::unique_ptr<Point_set_surface> surface;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    surface = make_point_set_surface(kind, oriented_cloud_from_range(points, np), pss);
  } catch (const Operation_cancelled&) {
    Morphology_report cancelled;
    cancelled.status = Morphology_status::cancelled;
    cancelled.message = "cancelled by the callback (point set surface)";
    return cancelled;
  }
  const double surface_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Oriented_point_cloud result;
  Morphology_report report = sample_morphology(*surface, element, side, parameters, result);
  report.surface_seconds = surface_seconds;
  for (std::size_t i = 0; i < result.size(); ++i) {
    const Vector3& p = result.points[i];
    const Vector3& n = result.normals[i];
    *out++ = std::make_pair(typename Kernel::Point_3(p.x(), p.y(), p.z()), typename Kernel::Vector_3(n.x(), n.y(), n.z()));
  }
  return report;
}

}  // namespace pmorph::internal

#endif  // PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_ON_RANGE_H
