// pmorph internal: a growing hash grid for sequential Poisson-disk selection (dart throwing in a fixed order).
#ifndef PMORPH_MORPHOLOGY_INTERNAL_POISSON_DISK_H
#define PMORPH_MORPHOLOGY_INTERNAL_POISSON_DISK_H

#include <pmorph/point_cloud.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pmorph::internal {

/// Accepts points one at a time when no accepted point is closer than `radius`. The outcome depends only
/// on the order of the candidates, which keeps every caller deterministic.
///
/// Cells have side 2 radius, so a ball of the radius meets at most two cells per axis: the point's own and
/// the neighbour on the side of the nearer face (8 cells, against 27 with cells of side radius). The cells
/// live in an open-addressing hash table (linear probing) holding the head of a list of the cell's points:
/// the dilation's sampler runs about a million queries per run, sequentially, and a node-based map of
/// vectors cost a pointer chase and an allocation per cell (benchmark/README.md, end to end).
class Poisson_disk_grid {
 public:
  explicit Poisson_disk_grid(double radius)
      : r2_(radius * radius), inv_(0.5 / radius), table_(initial_capacity, Slot{empty, none}) {}

  /// True when a point already accepted lies closer than `radius` to p.
  bool is_covered(const Vector3& p) const {
    std::int64_t c[3][2];
    for (int a = 0; a < 3; ++a) {
      const double f = p[a] * inv_;
      const double lo = std::floor(f);
      c[a][0] = std::int64_t(lo);
      c[a][1] = f - lo < 0.5 ? c[a][0] - 1 : c[a][0] + 1;
    }
    for (int k = 0; k < 8; ++k) {
      for (std::uint32_t i = head(key(c[0][k & 1], c[1][(k >> 1) & 1], c[2][k >> 2])); i != none; i = next_[i])
        if ((points_[i] - p).squaredNorm() < r2_) return true;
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
    if (2 * (used_ + 1) > table_.size()) grow();
    const auto i = std::uint32_t(points_.size());
    const std::uint64_t k = key(cell(p.x()), cell(p.y()), cell(p.z()));
    Slot& slot = find(table_, shift_, k);
    if (slot.key == empty) slot.key = k, ++used_;
    next_.push_back(slot.head);
    slot.head = i;
    points_.push_back(p);
  }
  /// Room for n accepted points (the cells' table still grows with the cells).
  void reserve(std::size_t n) {
    next_.reserve(n);
    points_.reserve(n);
  }
  const std::vector<Vector3>& points() const { return points_; }

 private:
  struct Slot {
    std::uint64_t key;
    std::uint32_t head;
  };
  static constexpr std::uint64_t empty = ~std::uint64_t(0);  // no cell key has its top bit set
  static constexpr std::uint32_t none = ~std::uint32_t(0);
  static constexpr int initial_bits = 10;
  static constexpr std::size_t initial_capacity = std::size_t(1) << initial_bits;

  std::int64_t cell(double v) const { return std::int64_t(std::floor(v * inv_)); }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto u = [](std::int64_t v) { return std::uint64_t(v + (std::int64_t(1) << 20)) & 0x1FFFFF; };
    return u(x) | (u(y) << 21) | (u(z) << 42);
  }
  // Fibonacci hashing: the cell keys of a surface are clustered, the multiplication spreads them. The bucket
  // is the product's top bits, the ones that depend on every bit of the key: its bits 20 and up (taken
  // before) ignore z below 2^22 slots, and a dilation's lookups probed 25 slots on average.
  static std::size_t bucket(std::uint64_t k, int shift) {
    return std::size_t((k * 0x9E3779B97F4A7C15ull) >> shift);
  }
  static Slot& find(std::vector<Slot>& table, int shift, std::uint64_t k) {
    const std::size_t mask = table.size() - 1;
    std::size_t b = bucket(k, shift);
    while (table[b].key != k && table[b].key != empty) b = (b + 1) & mask;
    return table[b];
  }
  std::uint32_t head(std::uint64_t k) const {
    const std::size_t mask = table_.size() - 1;
    for (std::size_t b = bucket(k, shift_);; b = (b + 1) & mask) {
      const Slot& s = table_[b];
      if (s.key == k) return s.head;
      if (s.key == empty) return none;
    }
  }
  void grow() {
    std::vector<Slot> bigger(2 * table_.size(), Slot{empty, none});
    --shift_;
    for (const Slot& s : table_)
      if (s.key != empty) find(bigger, shift_, s.key) = s;
    table_.swap(bigger);
  }

  double r2_, inv_;
  std::vector<Slot> table_;
  int shift_ = 64 - initial_bits;  // 64 - log2 of the table's size: the bucket is the product's top bits
  std::size_t used_ = 0;
  std::vector<std::uint32_t> next_;  // next point of the same cell
  std::vector<Vector3> points_;
};

}  // namespace pmorph::internal

#endif  // PMORPH_MORPHOLOGY_INTERNAL_POISSON_DISK_H
