// pmorph internal: what the dilation's sampler keeps of one start point's converged projection.
#ifndef PMORPH_MORPHOLOGY_INTERNAL_PROJECTED_START_H
#define PMORPH_MORPHOLOGY_INTERNAL_PROJECTED_START_H

#include <pmorph/morphology/morphological_projection.h>

namespace pmorph::internal {

/// The fields of a Morphological_projection the selection and the report read: a quarter of its size
/// without the modes, so a round's slots are a quarter of the fresh pages to fault in and fill.
struct Projected_start {
  Vector3 point = Vector3::Zero();
  Vector3 normal = Vector3::Zero();
  Vector3 center = Vector3::Zero();
  Morphological_projection_status status = Morphological_projection_status::undefined;
  int projections = 0;

  Projected_start() = default;
  explicit Projected_start(const Morphological_projection& r)
      : point(r.point), normal(r.normal), center(r.center), status(r.status), projections(r.projections) {}
};

}  // namespace pmorph::internal

#endif  // PMORPH_MORPHOLOGY_INTERNAL_PROJECTED_START_H
