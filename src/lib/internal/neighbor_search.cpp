// pmorph internal: the uniform-grid neighbour search (construction and k-nearest queries).
#include <pmorph/error.h>
#include <pmorph/internal/neighbor_search.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace pmorph::internal {

namespace {
// Neighbours used to estimate the density when no cell size is given.
constexpr std::size_t density_neighbors = 12;
constexpr std::size_t density_samples = 256;
// A cell of side 1.6 r_12 (r_12: distance to the 12th neighbour) holds about 12 points both for surface
// samplings (pi r^2 / h^2 with the average cut of a surface through a cell) and for volumes (4/3 pi r^3 / h^3).
constexpr double cell_per_density_radius = 1.6;
}  // namespace

namespace {
void poll(const std::function<bool(double)>& callback, double fraction) {
  if (callback && !callback(fraction)) throw Operation_cancelled("neighbour grid: construction cancelled");
}
}  // namespace

Neighbor_search::Neighbor_search(const std::vector<Vector3>& points, double cell_size, const std::function<bool(double)>& callback) {
  const std::size_t n = points.size();
  if (n >= std::size_t(std::numeric_limits<std::uint32_t>::max()) - 1)
    throw Parameter_error("Neighbor_search: too many points (" + std::to_string(n) + ", at most 2^32 - 2)");
  if (n == 0) return;
  Vector3 lo = points[0], hi = points[0];
  // Progress: the bounding box 0-10 %, the first layout (the density guess) 10-50 %, the final one 50-100 %
  // (or 10-100 % with a given cell size).
  for (std::size_t i = 0; i < n; ++i) {
    if (i % points_between_polls == 0) poll(callback, 0.1 * double(i) / double(n));
    if (!points[i].allFinite())
      throw Input_error("Neighbor_search: point " + std::to_string(i) + " has a non-finite coordinate");
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  origin_ = lo;
  extent_ = hi - lo;
  const double max_abs = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  // (p - origin) is exact to about one ulp of the largest coordinate.
  slack_ = 8 * DBL_EPSILON * max_abs;

  if (cell_size > 0 && std::isfinite(cell_size)) {
    layout(points, cell_size, callback, 0.1, 1.0);
    return;
  }
  const double max_extent = extent_.maxCoeff();
  // First guess: a volume filling grid; for surface samplings its cells are too large, which is fine to
  // measure the density from a few k-nearest queries.
  const double guess = max_extent > 0 ? max_extent / std::cbrt(std::max(1.0, double(n) / 12.0)) : 1.0;
  layout(points, guess, callback, 0.1, 0.5);
  if (n < 2) return;
  const std::size_t k = std::min(n, density_neighbors + 1);  // the sample itself comes first
  const std::size_t m = std::min(n, density_samples);
  std::vector<double> radii;
  radii.reserve(m);
  std::vector<std::size_t> indices;
  std::vector<double> d2;
  for (std::size_t s = 0; s < m; ++s) {
    // Spread over the cell order, hence over space.
    k_nearest(points_[s * n / m], k, indices, d2);
    radii.push_back(std::sqrt(d2.back()));
  }
  std::nth_element(radii.begin(), radii.begin() + std::ptrdiff_t(m / 2), radii.end());
  const double r = radii[m / 2];
  if (r > 0) {
    layout(points, cell_per_density_radius * r, callback, 0.5, 1.0);
    density_radius_ = r;
  }
}

void Neighbor_search::layout(const std::vector<Vector3>& points, double cell_size, const std::function<bool(double)>& callback,
                             double begin, double end) {
  const std::size_t n = points.size();
  const double max_extent = extent_.maxCoeff();
  double h = std::max({cell_size, 1e-12 * max_extent, 4 * slack_, DBL_MIN * 1e10});
  // Cell ids are 32-bit.
  const double cap = std::min(8.0 * double(n) + 64.0, 4.0e9);
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) total *= std::floor(extent_[a] / h) + 1;
    if (total <= cap) break;
    h *= std::cbrt(total / cap) * 1.0001;
  }
  h_ = h;
  inv_h_ = 1.0 / h;
  for (int a = 0; a < 3; ++a) dims_[a] = std::int64_t(std::floor(extent_[a] / h)) + 1;
  const auto cells = std::size_t(dims_[0] * dims_[1] * dims_[2]);

  // Counting sort by cell, stable in the original order (deterministic slots). Three passes over the points
  // and one over the cells (up to 8 n + 64), each polled every points_between_polls.
  const double step = (end - begin) / 4;
  auto poll_at = [&](std::size_t i, std::size_t count, int pass) {
    if (i % points_between_polls == 0) poll(callback, begin + step * (pass + double(i) / double(count)));
  };
  std::vector<std::uint32_t> cell_of(n);
  cell_start_.clear();  // (frees the first layout's cells before allocating the second's)
  cell_start_.shrink_to_fit();
  poll(callback, begin);
  // The cells (up to 8 n + 64 counters: 160 MB for 5 million points) are zero-filled chunk by chunk: at once,
  // that alone was a pause of tens of ms without a poll.
  cell_start_.reserve(cells + 1);
  for (std::size_t c = 0; c < cells + 1; c += points_between_polls) {
    poll_at(c, cells + 1, 0);
    cell_start_.resize(std::min(cells + 1, c + points_between_polls), 0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    poll_at(i, n, 0);
    const Vector3 local = points[i] - origin_;
    const std::int64_t c =
        (clamped_cell(local.z(), 2) * dims_[1] + clamped_cell(local.y(), 1)) * dims_[0] + clamped_cell(local.x(), 0);
    cell_of[i] = std::uint32_t(c);
    ++cell_start_[std::size_t(c) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) {
    poll_at(c, cells, 1);
    cell_start_[c + 1] += cell_start_[c];
  }
  poll(callback, begin + 2 * step);
  // The sorted arrays are written in order chunk by chunk first: the scatter below writes them at random,
  // and on fresh memory its first few thousand points alone would fault in every page (66 ms of CPU
  // between two polls for 10^6 points on a loaded machine).
  points_.reserve(n);
  index_.reserve(n);
  slot_of_.reserve(n);
  for (std::size_t c = 0; c < n; c += points_between_polls) {
    poll(callback, begin + 2 * step);  // the fill pass below reports the progress from there
    const std::size_t e = std::min(n, c + points_between_polls);
    points_.resize(e, Vector3::Zero());
    index_.resize(e, 0);
    slot_of_.resize(e, 0);
  }
  points_.resize(n);
  index_.resize(n);
  slot_of_.resize(n);
  std::vector<std::uint32_t> fill;  // copied chunk by chunk, for the same reason
  fill.reserve(cells);
  for (std::size_t c = 0; c < cells; c += points_between_polls) {
    poll_at(c, cells, 2);
    fill.insert(fill.end(), cell_start_.begin() + std::ptrdiff_t(c),
                cell_start_.begin() + std::ptrdiff_t(std::min(cells, c + points_between_polls)));
  }
  for (std::size_t i = 0; i < n; ++i) {
    poll_at(i, n, 3);
    const std::uint32_t s = fill[cell_of[i]]++;
    points_[s] = points[i];
    index_[s] = std::uint32_t(i);
    slot_of_[i] = s;
  }
}

void Neighbor_search::in_ball(const Vector3& center, double radius, std::vector<std::size_t>& out) const {
  for_each_in_ball(center, radius, [&out](std::size_t i, double) { out.push_back(i); });
}

void Neighbor_search::k_nearest(const Vector3& q, std::size_t k, std::vector<std::size_t>& indices,
                                std::vector<double>& squared_distances) const {
  indices.clear();
  squared_distances.clear();
  k = std::min(k, size());
  if (k == 0) return;
  // Entries compare by (distance, index): ties are broken by index, so the result does not depend on the
  // scan order.
  using Entry = std::pair<double, std::uint32_t>;
  // Most queries (k up to the ~12 points of a cell, at a sample) have their k nearest within one cell size:
  // a ball query over the rows of cells it crosses and a partial sort give the same k entries as the ring
  // search below, about ten times faster than its heap over the 27 cells of the first ring. Where the
  // density is known (the cell size chosen from it) the first ball is the one expected to hold 2 k + 4
  // points of a surface (12 (r / r_12)^2), clamped to the cell size, then the cell size: the same answer
  // from fewer points scanned (with k_nearest_in_ball's stack buffer, the point set surface's and the
  // projector's set-up on Table 2's 13k fandisk samples, k = 7 and 2: 17.4 -> 9.9 and 17.4 -> 8.3 ms CPU).
  const double first = density_radius_ > 0
                           ? std::min(h_, density_radius_ * std::sqrt((2 * double(k) + 4) / double(density_neighbors)))
                           : h_;
  if (k_nearest_in_ball(q, k, first, indices, squared_distances)) return;
  if (first < h_ && k_nearest_in_ball(q, k, h_, indices, squared_distances)) return;
  // Max-heap: the k best entries so far.
  thread_local std::vector<Entry> heap;
  heap.clear();
  const Vector3 c = q - origin_;
  std::int64_t c0[3];
  for (int a = 0; a < 3; ++a) c0[a] = clamped_cell(c[a], a);

  auto scan = [&](std::int64_t iz, std::int64_t iy, std::int64_t x0, std::int64_t x1) {
    const auto row = std::size_t((iz * dims_[1] + iy) * dims_[0]);
    const std::uint32_t b = cell_start_[row + std::size_t(x0)], e = cell_start_[row + std::size_t(x1) + 1];
    for (std::uint32_t s = b; s < e; ++s) {
      const Entry entry((points_[s] - q).squaredNorm(), index_[s]);
      if (heap.size() < k) {
        heap.push_back(entry);
        std::push_heap(heap.begin(), heap.end());
      } else if (entry < heap.front()) {
        std::pop_heap(heap.begin(), heap.end());
        heap.back() = entry;
        std::push_heap(heap.begin(), heap.end());
      }
    }
  };

  // Rings of cells at growing Chebyshev distance R from the query's (clamped) cell. After ring R, every
  // unvisited point lies beyond one of the faces of the visited box that are not on the grid border.
  for (std::int64_t R = 0;; ++R) {
    const std::int64_t z0 = std::max<std::int64_t>(0, c0[2] - R), z1 = std::min(dims_[2] - 1, c0[2] + R);
    const std::int64_t y0 = std::max<std::int64_t>(0, c0[1] - R), y1 = std::min(dims_[1] - 1, c0[1] + R);
    const std::int64_t x0 = std::max<std::int64_t>(0, c0[0] - R), x1 = std::min(dims_[0] - 1, c0[0] + R);
    for (std::int64_t iz = z0; iz <= z1; ++iz) {
      const bool z_face = iz == c0[2] - R || iz == c0[2] + R;
      for (std::int64_t iy = y0; iy <= y1; ++iy) {
        if (z_face || iy == c0[1] - R || iy == c0[1] + R) {
          scan(iz, iy, x0, x1);
        } else {
          if (c0[0] - R >= 0) scan(iz, iy, c0[0] - R, c0[0] - R);
          if (R > 0 && c0[0] + R < dims_[0]) scan(iz, iy, c0[0] + R, c0[0] + R);
        }
      }
    }
    double bound = std::numeric_limits<double>::infinity();
    bool covered = true;
    for (int a = 0; a < 3; ++a) {
      if (c0[a] - R > 0) {
        covered = false;
        bound = std::min(bound, c[a] - double(c0[a] - R) * h_);
      }
      if (c0[a] + R < dims_[a] - 1) {
        covered = false;
        bound = std::min(bound, double(c0[a] + R + 1) * h_ - c[a]);
      }
    }
    if (covered) break;
    bound -= slack_;
    if (heap.size() == k && bound > 0 && heap.front().first < bound * bound) break;
  }
  std::sort_heap(heap.begin(), heap.end());
  indices.reserve(k);
  squared_distances.reserve(k);
  for (const Entry& e : heap) {
    indices.push_back(e.second);
    squared_distances.push_back(e.first);
  }
}

bool Neighbor_search::k_nearest_in_ball(const Vector3& q, std::size_t k, double radius, std::vector<std::size_t>& indices,
                                        std::vector<double>& squared_distances) const {
  // Compared by (distance, index), as k_nearest's entries; a plain struct: the buffer below is not zeroed.
  struct Entry {
    double d2;
    std::uint32_t index;
    bool operator<(const Entry& o) const { return d2 < o.d2 || (d2 == o.d2 && index < o.index); }
  };
  const double r2 = radius * radius;
  // The points in the ball go to a buffer on the stack without a branch per point (every point is written,
  // the count advances for those inside: an unpredictable test), which the balls of the spacing estimates
  // (about 2 k + 4 points) fit in; a larger ball is counted on and taken again into a vector.
  constexpr std::size_t stack_entries = 64;
  Entry local[stack_entries];
  std::size_t count = 0;
  for_each_run_in_ball(q, radius, [&](std::size_t b, std::size_t e) {
    for (std::size_t s = b; s < e; ++s) {
      const double d2 = (points_[s] - q).squaredNorm();
      local[std::min(count, stack_entries - 1)] = Entry{d2, index_[s]};
      count += d2 <= r2 ? 1 : 0;
    }
  });
  // Every point outside is farther than every point inside: the k best inside are the k nearest.
  if (count < k) return false;
  Entry* found = local;
  thread_local std::vector<Entry> buffer;
  if (count >= stack_entries) {
    buffer.clear();
    for_each_run_in_ball(q, radius, [&](std::size_t b, std::size_t e) {
      for (std::size_t s = b; s < e; ++s) {
        const double d2 = (points_[s] - q).squaredNorm();
        if (d2 <= r2) buffer.push_back(Entry{d2, index_[s]});
      }
    });
    found = buffer.data();
  }
  std::partial_sort(found, found + k, found + count);
  indices.resize(k);
  squared_distances.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    indices[i] = found[i].index;
    squared_distances[i] = found[i].d2;
  }
  return true;
}

std::size_t Neighbor_search::nearest(const Vector3& q) const {
  thread_local std::vector<std::size_t> indices;
  thread_local std::vector<double> d2;
  k_nearest(q, 1, indices, d2);
  return indices.front();
}

}  // namespace pmorph::internal
