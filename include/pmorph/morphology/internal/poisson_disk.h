// pmorph internal: a growing hash grid for sequential Poisson-disk selection (dart throwing in a fixed order).
#ifndef PMORPH_MORPHOLOGY_INTERNAL_POISSON_DISK_H
#define PMORPH_MORPHOLOGY_INTERNAL_POISSON_DISK_H

#include <pmorph/point_cloud.h>

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace pmorph::internal {

/// Accepts points one at a time when no accepted point is closer than `radius`. The outcome depends only
/// on the order of the candidates, which keeps every caller deterministic.
class Poisson_disk_grid {
 public:
  explicit Poisson_disk_grid(double radius) : r2_(radius * radius), inv_(1 / radius) {}

  /// True when a point already accepted lies within `radius` of p.
  bool is_covered(const Vector3& p) const { return is_covered(p, r2_); }
  bool is_covered(const Vector3& p, double squared_radius) const {
    const std::int64_t cx = cell(p.x()), cy = cell(p.y()), cz = cell(p.z());
    const int reach = squared_radius <= r2_ ? 1 : int(std::ceil(std::sqrt(squared_radius) * inv_));
    for (std::int64_t z = cz - reach; z <= cz + reach; ++z)
      for (std::int64_t y = cy - reach; y <= cy + reach; ++y)
        for (std::int64_t x = cx - reach; x <= cx + reach; ++x) {
          auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (std::uint32_t i : it->second)
            if ((points_[i] - p).squaredNorm() < squared_radius) return true;
        }
    return false;
  }
  /// Accepts p when it is not covered; returns whether it was.
  bool try_insert(const Vector3& p) {
    if (is_covered(p)) return false;
    insert(p);
    return true;
  }
  void insert(const Vector3& p) {
    cells_[key(cell(p.x()), cell(p.y()), cell(p.z()))].push_back(std::uint32_t(points_.size()));
    points_.push_back(p);
  }
  const std::vector<Vector3>& points() const { return points_; }

 private:
  std::int64_t cell(double v) const { return std::int64_t(std::floor(v * inv_)); }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto u = [](std::int64_t v) { return std::uint64_t(v + (std::int64_t(1) << 20)) & 0x1FFFFF; };
    return u(x) | (u(y) << 21) | (u(z) << 42);
  }
  double r2_, inv_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
  std::vector<Vector3> points_;
};

}  // namespace pmorph::internal

#endif  // PMORPH_MORPHOLOGY_INTERNAL_POISSON_DISK_H
