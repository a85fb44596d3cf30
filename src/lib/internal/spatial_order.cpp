// pmorph internal: Morton ordering of query batches.
#include <pmorph/internal/spatial_order.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace pmorph::internal {

namespace {
// Spreads the low 21 bits of v to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<std::size_t> spatial_order(const std::vector<Vector3>& points, double cell) {
  const std::size_t n = points.size();
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity());
  for (const Vector3& p : points)
    if (p.allFinite()) lo = lo.cwiseMin(p);
  const double inv = cell > 0 && std::isfinite(cell) ? 1 / cell : 0;
  const auto top = double((1 << 21) - 1);
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t key = std::numeric_limits<std::uint64_t>::max();
    if (points[i].allFinite()) {
      key = 0;
      for (int a = 0; a < 3; ++a) {
        const double c = std::min(top, std::max(0.0, std::floor((points[i][a] - lo[a]) * inv)));
        key |= spread_bits(std::uint64_t(c)) << a;
      }
    }
    keys[i] = {key, i};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = keys[i].second;
  return order;
}

}  // namespace pmorph::internal
