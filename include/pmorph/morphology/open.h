// pmorph: opening of an oriented point set by a structuring element (Point Morphology, Sec. 3.6):
// O = D∘Σ∘E, the dilation of the morphological sampling of the erosion.
#ifndef PMORPH_MORPHOLOGY_OPEN_H
#define PMORPH_MORPHOLOGY_OPEN_H

#include <pmorph/morphology/internal/morphology_sequence_on_range.h>

namespace pmorph {

/// \ingroup PkgPmorphMorphology
/// Samples the boundary of the opening of the shape sampled by `points` by `element` (fins, bumps and
/// bridges thinner than the element removed, the rest unchanged) and writes `std::pair<Point_3, Vector_3>`
/// to `out`. The erosion is sampled densely with its element centres, thinned by Σ at σ_p, and dilated.
/// Template and named parameters, report and exceptions: as close(). Longer chains of operators:
/// apply_morphology_sequence() in pmorph/morphology/morphology_sequence.h.
template <typename ConcurrencyTag, typename PointRange, typename Element, typename OutputIterator,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Morphology_sequence_report open(const PointRange& points, const Element& element, OutputIterator out,
                                const NamedParameters& np = CGAL::parameters::default_values()) {
  return internal::morphology_sequence_on_range<ConcurrencyTag>(
      Morphology_sequence{{Morphology_operation::opening, Any_structuring_element(element)}}, points, out, np);
}

}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_OPEN_H
