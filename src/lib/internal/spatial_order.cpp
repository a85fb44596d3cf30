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

bool spatial_order(const std::vector<Vector3>& points, double cell, const Progress_callback& callback,
                   std::vector<std::size_t>& order) {
  const std::size_t n = points.size();
  // Progress: the keys 0-10 %, the blocks' sorts 10-60 %, the merges 60-100 %.
  auto poll = [&](double fraction) { return !callback || callback(fraction); };
  if (!poll(0)) return false;
  constexpr std::size_t block = std::size_t(1) << 16;
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity());
  for (const Vector3& p : points)
    if (p.allFinite()) lo = lo.cwiseMin(p);
  const double inv = cell > 0 && std::isfinite(cell) ? 1 / cell : 0;
  const auto top = double((1 << 21) - 1);
  using Key = std::pair<std::uint64_t, std::size_t>;
  std::vector<Key> keys(n);
  for (std::size_t b = 0; b < n; b += block) {
    for (std::size_t i = b; i < std::min(n, b + block); ++i) {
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
    if (!poll(0.1 * double(std::min(n, b + block)) / double(n))) return false;
  }
  // A merge sort of blocks: the keys are distinct (ties broken by index), so the order is the one of
  // std::sort whatever the blocks.
  for (std::size_t b = 0; b < n; b += block) {
    std::sort(keys.begin() + std::ptrdiff_t(b), keys.begin() + std::ptrdiff_t(std::min(n, b + block)));
    if (!poll(0.1 + 0.5 * double(std::min(n, b + block)) / double(n))) return false;
  }
  std::vector<Key> merged(n);
  std::size_t levels = 0, level = 0;
  for (std::size_t width = block; width < n; width *= 2) ++levels;
  for (std::size_t width = block; width < n; width *= 2, ++level) {
    for (std::size_t b = 0; b < n; b += 2 * width) {
      const auto first = keys.begin() + std::ptrdiff_t(b), middle = keys.begin() + std::ptrdiff_t(std::min(n, b + width)),
                 last = keys.begin() + std::ptrdiff_t(std::min(n, b + 2 * width));
      std::merge(first, middle, middle, last, merged.begin() + std::ptrdiff_t(b));
      if (!poll(0.6 + 0.4 * (double(level) + double(std::min(n, b + 2 * width)) / double(n)) / double(levels)))
        return false;
    }
    keys.swap(merged);
  }
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = keys[i].second;
  return true;
}

std::vector<std::size_t> spatial_order(const std::vector<Vector3>& points, double cell) {
  std::vector<std::size_t> order;
  spatial_order(points, cell, {}, order);
  return order;
}

}  // namespace pmorph::internal
