// pmorph internal: the CGAL-style front of close(), open() and apply_morphology_sequence() on a range:
// named parameters, point/normal maps, the output iterator.
#ifndef PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_SEQUENCE_ON_RANGE_H
#define PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_SEQUENCE_ON_RANGE_H

#include <pmorph/morphology/internal/morphology_on_range.h>
#include <pmorph/morphology/morphology_sequence.h>

/// `pmorph::parameters::resample_result(bool)`: pass the last step's result through Σ too (default false).
PMORPH_ADD_NAMED_PARAMETER(resample_result_t, resample_result)

namespace pmorph::internal {

template <typename ConcurrencyTag, typename PointRange, typename OutputIterator, typename NP>
Morphology_sequence_report morphology_sequence_on_range(const Morphology_sequence& sequence, const PointRange& points,
                                                        OutputIterator out, const NP& np) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using Helper = CGAL::Point_set_processing_3_np_helper<PointRange, NP>;
  using Kernel = typename Helper::Geom_traits;
#ifndef CGAL_LINKED_WITH_TBB
  static_assert(!std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value,
                "Parallel_tag is enabled but TBB is unavailable.");
#endif
  Morphology_sequence_parameters parameters;
  parameters.spacing = choose_parameter(get_parameter(np, internal_np::spacing_t_value), 0.0);
  parameters.max_points =
      std::size_t(choose_parameter(get_parameter(np, internal_np::max_points_t_value), parameters.max_points));
  parameters.pss_scale = choose_parameter(get_parameter(np, internal_np::pss_scale_t_value), 0.0);
  parameters.surface = choose_parameter(get_parameter(np, internal_np::surface_kind_t_value), Surface_kind::apss);
  parameters.resample_result = choose_parameter(get_parameter(np, internal_np::resample_result_t_value), false);
  parameters.detect_features = choose_parameter(get_parameter(np, internal_np::detect_features_t_value), true);
  parameters.random_seed = std::uint64_t(choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u));
  parameters.callback = choose_parameter(get_parameter(np, CGAL::internal_np::callback), Progress_callback());
  parameters.parallel = std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value;
  parameters.projection = choose_parameter(get_parameter(np, internal_np::projection_parameters_t_value),
                                           Morphological_projection_parameters());
  Morphological_samples result;
  const Morphology_sequence_report report =
      apply_morphology_sequence(oriented_cloud_from_range(points, np), sequence, parameters, result);
  for (std::size_t i = 0; i < result.size(); ++i) {
    const Vector3& p = result.cloud.points[i];
    const Vector3& n = result.cloud.normals[i];
    *out++ = std::make_pair(typename Kernel::Point_3(p.x(), p.y(), p.z()), typename Kernel::Vector_3(n.x(), n.y(), n.z()));
  }
  return report;
}

}  // namespace pmorph::internal

#endif  // PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_SEQUENCE_ON_RANGE_H
