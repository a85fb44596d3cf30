// pmorph internal: fixed-radius and k-nearest queries on a compact uniform grid.
#ifndef PMORPH_INTERNAL_NEIGHBOR_SEARCH_H
#define PMORPH_INTERNAL_NEIGHBOR_SEARCH_H

#include <pmorph/point_cloud.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <numeric>
#include <vector>

namespace pmorph::internal {

/// A uniform grid in compressed-row form: the points are copied in cell order (x fastest, then y, z),
/// with their original indices, and `cell_start_` gives the first slot of every cell. A row of cells along
/// x is therefore one contiguous run of points, which is what makes ball queries cheap: a query scans one
/// run per (y, z) row of the ball's cells, trimmed to the ball's chord.
///
/// Chosen over CGAL's Kd_tree after benchmark/bench_neighbor_search.cpp (see benchmark/README.md).
/// The grid is capped at 8 n + 64 cells (the cell size grows when the bounding box is huge for the density),
/// so degenerate inputs (far outliers, coordinates near 1e6, all points equal) cost memory linear in n.
///
/// All queries are const and touch no shared mutable state: safe from any number of threads. Results come
/// in a deterministic order that depends only on the points and the cell size.
class Neighbor_search {
 public:
  Neighbor_search() = default;
  /// cell_size <= 0: chosen from the point density (about 8-16 points per cell). Throws Input_error on a
  /// non-finite point and Parameter_error on more than 2^32 - 2 points. `callback` is told the fraction of
  /// the construction done every `points_between_polls` points or cells (a few ms: the build of a 5M-point
  /// grid takes hundreds of ms); Operation_cancelled when it returns false.
  explicit Neighbor_search(const std::vector<Vector3>& points, double cell_size = 0,
                           const std::function<bool(double)>& callback = {});
  static constexpr std::size_t points_between_polls = std::size_t(1) << 16;

  std::size_t size() const { return points_.size(); }
  double cell_size() const { return h_; }

  /// Calls f(std::size_t index, double squared_distance) for every point with |p - center| <= radius,
  /// in grid order.
  template <typename F>
  void for_each_in_ball(const Vector3& center, double radius, F&& f) const;
  /// Appends the indices of the points with |p - center| <= radius to `out`, in grid order.
  void in_ball(const Vector3& center, double radius, std::vector<std::size_t>& out) const;
  /// The min(k, size()) nearest points, sorted by increasing distance (ties by index). Replaces the
  /// contents of both vectors.
  void k_nearest(const Vector3& q, std::size_t k, std::vector<std::size_t>& indices,
                 std::vector<double>& squared_distances) const;
  /// Index of the nearest point (the smallest index among equidistant ones); size() must be > 0.
  std::size_t nearest(const Vector3& q) const;
  /// Point `index` in the original indexing.
  const Vector3& point(std::size_t index) const { return points_[slot_of_[index]]; }

  /// The grid's own order ("slots", 0 .. size()-1: cell by cell). Callers that keep per-point data copied in
  /// slot order read it contiguously with the points, which matters for cache misses on large clouds.
  template <typename F>
  void for_each_slot_in_ball(const Vector3& center, double radius, F&& f) const;  // f(slot, squared_distance)
  /// Calls f(std::size_t begin, std::size_t end) for runs of consecutive slots that together hold every point
  /// with |p - center| <= radius, and some points a little farther (the rows of cells the ball crosses,
  /// trimmed to its chord), in increasing slot order. For callers that test the points themselves without a
  /// branch per point (see Pss_neighborhood::gather).
  template <typename F>
  void for_each_run_in_ball(const Vector3& center, double radius, F&& f) const;
  std::size_t slot_of(std::size_t index) const { return slot_of_[index]; }
  /// Renumbers the points in slot order (index = slot): the grid of the points copied in slot order,
  /// without laying it out again.
  void renumber_by_slot() {
    std::iota(index_.begin(), index_.end(), 0u);
    slot_of_ = index_;
  }
  std::size_t index_of_slot(std::size_t slot) const { return index_[slot]; }
  const Vector3& slot_point(std::size_t slot) const { return points_[slot]; }

 private:
  // Polls report(fraction) between [begin, end) of the construction's progress.
  void layout(const std::vector<Vector3>& points, double cell_size, const std::function<bool(double)>& callback,
              double begin, double end);
  // The k_nearest() answer when the ball of `radius` around q holds at least k points; false otherwise.
  bool k_nearest_in_ball(const Vector3& q, std::size_t k, double radius, std::vector<std::size_t>& indices,
                         std::vector<double>& squared_distances) const;
  // floor(local / h) clamped to the grid (NaN: 0). Compared before the conversion, which then truncates a
  // value of at least 1: std::floor's inline sequence (SSE2 has no roundsd) was about a quarter of the cost
  // of the rows of a ball query in the point set surface's gathers.
  std::int64_t clamped_cell(double local, int axis) const {
    const double c = local * inv_h_;
    if (!(c >= 1)) return 0;
    if (c >= double(dims_[axis] - 1)) return dims_[axis] - 1;
    return std::int64_t(c);
  }

  std::vector<Vector3> points_;            // in cell order
  std::vector<std::uint32_t> index_;       // original index of each slot
  std::vector<std::uint32_t> slot_of_;     // slot of each original index
  std::vector<std::uint32_t> cell_start_;  // cells + 1 entries
  Vector3 origin_ = Vector3::Zero();       // min corner of the bounding box
  Vector3 extent_ = Vector3::Zero();
  double h_ = 1, inv_h_ = 1;
  double slack_ = 0;                       // absolute rounding allowance of cell coordinates
  double density_radius_ = 0;              // median distance to the 12th neighbour (0: cell size given)
  std::int64_t dims_[3] = {1, 1, 1};
};

template <typename F>
void Neighbor_search::for_each_in_ball(const Vector3& center, double radius, F&& f) const {
  for_each_slot_in_ball(center, radius, [&](std::size_t s, double d2) { f(std::size_t(index_[s]), d2); });
}

template <typename F>
void Neighbor_search::for_each_slot_in_ball(const Vector3& center, double radius, F&& f) const {
  const double r2 = radius * radius;
  for_each_run_in_ball(center, radius, [&](std::size_t b, std::size_t e) {
    for (std::size_t s = b; s < e; ++s) {
      const double d2 = (points_[s] - center).squaredNorm();
      if (d2 <= r2) f(s, d2);
    }
  });
}

template <typename F>
void Neighbor_search::for_each_run_in_ball(const Vector3& center, double radius, F&& f) const {
  if (points_.empty() || !(radius >= 0)) return;
  // Cells are selected with a slightly widened radius so that rounding in the cell coordinates never
  // drops a point; the callers' final test is exact.
  const double rw = radius * (1 + 1e-12) + slack_;
  const double rw2 = rw * rw;
  const Vector3 c = center - origin_;
  std::int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    if (c[a] + rw < 0 || c[a] - rw > extent_[a] + slack_) return;
    lo[a] = clamped_cell(c[a] - rw, a);
    hi[a] = clamped_cell(c[a] + rw, a);
  }
  const std::int64_t nx = dims_[0], ny = dims_[1];
  for (std::int64_t iz = lo[2]; iz <= hi[2]; ++iz) {
    const double z0 = double(iz) * h_;
    const double dz = std::max({0.0, z0 - c.z(), c.z() - (z0 + h_)});
    const double dz2 = dz * dz;
    if (dz2 > rw2) continue;
    for (std::int64_t iy = lo[1]; iy <= hi[1]; ++iy) {
      const double y0 = double(iy) * h_;
      const double dy = std::max({0.0, y0 - c.y(), c.y() - (y0 + h_)});
      const double dyz2 = dz2 + dy * dy;
      if (dyz2 > rw2) continue;
      const double w = std::sqrt(rw2 - dyz2);  // half chord of the ball along x in this row
      const std::int64_t x0 = std::max(lo[0], clamped_cell(c.x() - w, 0));
      const std::int64_t x1 = std::min(hi[0], clamped_cell(c.x() + w, 0));
      if (x0 > x1) continue;
      const auto row = std::size_t((iz * ny + iy) * nx);
      const std::uint32_t b = cell_start_[row + std::size_t(x0)], e = cell_start_[row + std::size_t(x1) + 1];
      if (b < e) f(std::size_t(b), std::size_t(e));
    }
  }
}

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_NEIGHBOR_SEARCH_H
