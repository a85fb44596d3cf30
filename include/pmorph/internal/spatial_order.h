// pmorph internal: a cache-friendly processing order for batches of queries.
#ifndef PMORPH_INTERNAL_SPATIAL_ORDER_H
#define PMORPH_INTERNAL_SPATIAL_ORDER_H

#include <pmorph/point_cloud.h>

#include <cstddef>
#include <vector>

namespace pmorph::internal {

/// A permutation of [0, points.size()) along a Morton (Z-order) curve over cells of side `cell`, ties by
/// index. Queries processed in this order hit the same grid cells one after another instead of missing the
/// cache on every query of a randomly ordered batch; results are still written to each query's own slot,
/// so the output does not depend on the order. Non-finite points go last.
std::vector<std::size_t> spatial_order(const std::vector<Vector3>& points, double cell);

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_SPATIAL_ORDER_H
