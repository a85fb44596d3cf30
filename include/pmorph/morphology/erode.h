// pmorph: erosion of an oriented point set by a structuring element (Point Morphology, Sec. 3.4, Eq. 14).
#ifndef PMORPH_MORPHOLOGY_ERODE_H
#define PMORPH_MORPHOLOGY_ERODE_H

#include <pmorph/morphology/internal/morphology_on_range.h>

namespace pmorph {

/// \ingroup PkgPmorphMorphology
/// Samples the boundary of the erosion I ⊖ B = complement(complement(I) ⊕ B†) of the shape sampled by
/// `points`: the converged erosion projections P_E^inf, fitted with the reflected element B† and shifted
/// inward where a point starts outside. Normals point out of the eroded shape. Same parameters and
/// guarantees as dilate().
///
/// When the element fits nowhere inside the shape the erosion is empty: nothing is written and the report's
/// status is Morphology_status::empty_result, with a message.
template <typename ConcurrencyTag, typename PointRange, typename Element, typename OutputIterator,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Morphology_report erode(const PointRange& points, const Element& element, OutputIterator out,
                        const NamedParameters& np = CGAL::parameters::default_values()) {
  return internal::morphology_on_range<ConcurrencyTag>(Morphology_side::erosion, points, element, out, np);
}

}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_ERODE_H
