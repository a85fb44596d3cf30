// pmorph: closing of an oriented point set by a structuring element (Point Morphology, Sec. 3.6):
// C = E∘Σ∘D, the erosion of the morphological sampling of the dilation.
#ifndef PMORPH_MORPHOLOGY_CLOSE_H
#define PMORPH_MORPHOLOGY_CLOSE_H

#include <pmorph/morphology/internal/morphology_sequence_on_range.h>

namespace pmorph {

/// \ingroup PkgPmorphMorphology
/// Samples the boundary of the closing of the shape sampled by `points` by `element` (gaps and slots
/// narrower than the element filled, the rest unchanged) and writes `std::pair<Point_3, Vector_3>`
/// (position, unit outward normal) to `out`.
///
/// The dilation is sampled densely with its fitted element centres, thinned by the morphological sampler Σ
/// (sharp feature lines kept, 6D blue noise elsewhere) at σ_p = min(σ, l) / 2, and a point set surface
/// built on Σ's output is eroded by the same element. See apply_morphology_sequence().
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the output is bit-identical whatever the number of threads.
/// \tparam Element one of the models held by Any_structuring_element (Ball_element, Cube_element,
///   Octahedron_element, Lp_ball_element, Point_sampled_element) or Any_structuring_element itself.
/// \param np optional named parameters:
///  - `point_map`, `normal_map` (CGAL; normals are required);
///  - `pmorph::parameters::spacing(σ_p)`: Σ's spacing, kept by both steps (default min(σ, l) / 2, σ the
///    input's PSS support, l the element's scale);
///  - `pmorph::parameters::surface_kind(Surface_kind)` (default APSS) and `pss_scale(σ)` (default automatic);
///  - `pmorph::parameters::projection_parameters(Morphological_projection_parameters)`;
///  - `pmorph::parameters::detect_features(bool)` (default true): Σ's feature lines;
///  - `pmorph::parameters::resample_result(bool)` (default false): Σ on the result too;
///  - `callback` (CGAL): fraction of the whole closing done; returning false cancels (nothing written);
///  - `random_seed` (CGAL, default 0).
/// \return the report, one entry per elementary step (counts, timings). Throws Input_error (no normals,
///   empty input) and Parameter_error (bad spacing or scale).
template <typename ConcurrencyTag, typename PointRange, typename Element, typename OutputIterator,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Morphology_sequence_report close(const PointRange& points, const Element& element, OutputIterator out,
                                 const NamedParameters& np = CGAL::parameters::default_values()) {
  return internal::morphology_sequence_on_range<ConcurrencyTag>(
      Morphology_sequence{{Morphology_operation::closing, Any_structuring_element(element)}}, points, out, np);
}

}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_CLOSE_H
