// pmorph: dilation of an oriented point set by a structuring element (Point Morphology, Sec. 3.3-3.4).
#ifndef PMORPH_MORPHOLOGY_DILATE_H
#define PMORPH_MORPHOLOGY_DILATE_H

#include <pmorph/morphology/internal/morphology_on_range.h>

namespace pmorph {

/// \ingroup PkgPmorphMorphology
/// Samples the boundary of the dilation of the shape sampled by `points` by `element`, at a given spacing,
/// and writes `std::pair<Point_3, Vector_3>` (position, unit outward normal) to `out`.
///
/// Every output point is a converged dilation projection P_D^inf (Eq. 13-15): the element is fitted by mean
/// shift over the input samples, the point shifted outward when it starts inside (sign of the point set
/// surface) and projected onto the fitted element. See sample_morphology() for how the surface is covered.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the output is bit-identical whatever the number of threads.
/// \tparam Element a model of StructuringElement (Ball_element, Cube_element, Octahedron_element,
///   Lp_ball_element, Point_sampled_element, Spatially_varying_element<...>, Any_structuring_element).
/// \param np optional named parameters:
///  - `point_map`, `normal_map` (CGAL; a `CGAL::Point_set_3` needs neither; normals are required);
///  - `pmorph::parameters::spacing(h)`: output spacing (default: half the input's mean spacing, at most
///    half the element scale);
///  - `pmorph::parameters::surface_kind(Surface_kind)` (default APSS) and `pss_scale(sigma)` (default
///    default_pss_scale of the input): the point set surface giving the inside/outside indicator and the
///    constraint I(c) = 0 of the element centres;
///  - `pmorph::parameters::projection_parameters(Morphological_projection_parameters)`;
///  - `callback` (CGAL): `std::function<bool(double)>`, fraction done; returning false cancels (status
///    cancelled, nothing written);
///  - `random_seed` (CGAL): phase of the surface-growing rings (default 0).
/// \return the report: status, number of points, number of morphological projections and their rate.
/// Throws Input_error (no normals, empty input) and Parameter_error (bad spacing or scale).
template <typename ConcurrencyTag, typename PointRange, typename Element, typename OutputIterator,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Morphology_report dilate(const PointRange& points, const Element& element, OutputIterator out,
                         const NamedParameters& np = CGAL::parameters::default_values()) {
  return internal::morphology_on_range<ConcurrencyTag>(Morphology_side::dilation, points, element, out, np);
}

}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_DILATE_H
