// pmorph internal: a cache-friendly processing order for batches of queries.
#ifndef PMORPH_INTERNAL_SPATIAL_ORDER_H
#define PMORPH_INTERNAL_SPATIAL_ORDER_H

#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud.h>

#include <cstddef>
#include <vector>

namespace pmorph::internal {

/// A permutation of [0, points.size()) along a Morton (Z-order) curve over cells of side `cell`, ties by
/// index. Queries processed in this order hit the same grid cells one after another instead of missing the
/// cache on every query of a randomly ordered batch; results are still written to each query's own slot,
/// so the output does not depend on the order. Non-finite points go last.
std::vector<std::size_t> spatial_order(const std::vector<Vector3>& points, double cell);

/// The same order into `order`, with `callback` told the fraction done between blocks of 65536 keys and
/// between the merges of the sorted blocks (a few ms apart at 10^6 points, where the whole sort takes
/// ~100 ms); false, `order` unspecified, when it returns false. The order does not depend on the polls.
bool spatial_order(const std::vector<Vector3>& points, double cell, const Progress_callback& callback,
                   std::vector<std::size_t>& order);

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_SPATIAL_ORDER_H
