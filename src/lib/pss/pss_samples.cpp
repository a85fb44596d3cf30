// pmorph: validation and set-up shared by the point set surfaces.
#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/internal/pss_samples.h>
#include <pmorph/mean_spacing.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <string>
#include <type_traits>
#include <utility>

namespace pmorph::internal {

Pss_samples::Pss_samples(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : cloud_(std::move(cloud)), parameters_(parameters) {
  static std::atomic<std::uint64_t> last_id{0};
  id_ = ++last_id;
  // The callback serves the construction only: a built surface does not call it (nor keep what it captures).
  const std::function<bool(double)> callback = std::move(parameters_.callback);
  parameters_.callback = nullptr;
  auto poll = [&](double fraction) {
    if (callback && !callback(fraction)) throw Operation_cancelled("point set surface: construction cancelled");
  };
  // Progress: the grid 0-10 %, the default scale or the per-point radii 10-100 %.
  auto part = [&](double begin) -> Progress_callback {
    if (!callback) return {};
    return [&callback, begin](double f) { return callback(begin + (1 - begin) * f); };
  };
  if (cloud_.empty()) throw Input_error("point set surface: the point cloud is empty");
  if (!cloud_.has_normals()) throw Input_error("point set surface: the point cloud has no normals");
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    if (!cloud_.points[i].allFinite())
      throw Input_error("point set surface: point " + std::to_string(i) + " has a non-finite coordinate");
    const double len = cloud_.normals[i].norm();
    if (!std::isfinite(len) || len == 0)
      throw Input_error("point set surface: normal " + std::to_string(i) + " is zero or not finite");
    cloud_.normals[i] /= len;
  }
  if (!(parameters_.scale >= 0) || !std::isfinite(parameters_.scale))
    throw Parameter_error("scale: must be positive (or 0 for the default), got " + std::to_string(parameters_.scale));
  if (parameters_.per_point_radii && parameters_.radius_neighbors < 1)
    throw Parameter_error("radius_neighbors: must be at least 1");
  if (!(parameters_.tolerance > 0)) throw Parameter_error("tolerance: must be positive");
  if (!(parameters_.apss_beta >= 0)) throw Parameter_error("apss_beta: must be in [0, 1]");
  if (!(parameters_.rimls_sigma_n > 0)) throw Parameter_error("rimls_sigma_n: must be positive");
  if (!(parameters_.rimls_sigma_r >= 0)) throw Parameter_error("rimls_sigma_r: must be positive (or 0 for the default)");

  poll(0.0);
  Progress_callback grid_part;
  if (callback) grid_part = [&callback](double f) { return callback(0.1 * f); };
  grid_ = Neighbor_search(cloud_.points, 0, grid_part);
  poll(0.1);
  normals_.resize(cloud_.size());
  for (std::size_t s = 0; s < cloud_.size(); ++s) normals_[s] = cloud_.normals[grid_.index_of_slot(s)];
  if (!parameters_.per_point_radii) {
    // The default scale from the surface's own grid (default_pss_scale() builds the same one).
    if (parameters_.scale == 0)
      parameters_.scale = default_pss_scale_factor * mean_spacing_on_grid(grid_, 6, default_pss_scale_queries, part(0.1));
    support_ = parameters_.scale;
    if (!(support_ > 0))  // every sample at the same place
      throw Input_error("point set surface: cannot derive a kernel scale (all points coincide); give one");
    inv_support2_ = 1 / (support_ * support_);
    return;
  }
  if (parameters_.scale == 0) parameters_.scale = default_pss_radius_factor;
  const std::size_t n = cloud_.size();
  const std::size_t k = std::min<std::size_t>(std::size_t(parameters_.radius_neighbors), n - 1);
  radii_.assign(n, 0);
  const bool done = parallel_for_each_index<CGAL::Parallel_if_available_tag>(n, [&](std::size_t s) {
    thread_local std::vector<std::size_t> indices;
    thread_local std::vector<double> d2;
    grid_.k_nearest(grid_.slot_point(s), k + 1, indices, d2);  // the sample itself comes first
    radii_[s] = parameters_.scale * std::sqrt(d2.back());
  }, part(0.1));
  if (!done) throw Operation_cancelled("point set surface: construction cancelled");
  // A sample whose k neighbours coincide with it would have no support: give it the smallest positive one.
  double smallest = 0;
  for (double r : radii_)
    if (r > 0 && (smallest == 0 || r < smallest)) smallest = r;
  if (smallest == 0) throw Input_error("point set surface: cannot derive per-point radii (all points coincide)");
  inv_radius2_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (radii_[i] == 0) radii_[i] = smallest;
    inv_radius2_[i] = 1 / (radii_[i] * radii_[i]);
  }
  max_radius_ = *std::max_element(radii_.begin(), radii_.end());
  support_ = std::accumulate(radii_.begin(), radii_.end(), 0.0) / double(n);
}

bool Pss_samples::is_defined_at(const Vector3& x) const {
  bool found = false;
  // Stops scanning cheaply once found: the remaining callbacks do nothing.
  for_each_neighbor(x, [&](std::size_t, const Vector3&, const Kernel_value&) { found = true; });
  return found;
}

std::size_t Pss_samples::nearest_in_reach(const Vector3& x) const {
  std::size_t best = cloud_.size();
  if (inv_radius2_.empty()) {
    // Global support: the highest kernel value is the smallest distance below the support (ties: the first
    // slot). Consecutive queries of a thread are usually close (the projections of a polish, batches in
    // space-filling order): this thread's last answer, when in reach, bounds the ball from the start (about a
    // spacing instead of the support's three; 8 % of a Table 2 dilation's CPU time before). The answer does
    // not depend on it: the lowest (distance, slot) in reach.
    thread_local std::size_t last = 0;  // a slot of any surface: checked against this one's size
    double best_d2 = support_ * support_, radius = support_;
    if (last < cloud_.size()) {
      const double d2 = (grid_.slot_point(last) - x).squaredNorm();
      if (d2 < best_d2) best_d2 = d2, best = last, radius = std::sqrt(d2);
    }
    grid_.for_each_run_in_ball(x, radius, [&](std::size_t b, std::size_t e) {
      for (std::size_t s = b; s < e; ++s) {
        const double d2 = (grid_.slot_point(s) - x).squaredNorm();
        if (d2 < best_d2 || (d2 == best_d2 && s < best && best < cloud_.size())) {
          best_d2 = d2;
          best = s;
        }
      }
    });
    if (best < cloud_.size()) last = best;
    return best;
  }
  double best_phi = 0;
  for_each_neighbor(x, [&](std::size_t s, const Vector3&, const Kernel_value& k) {
    if (k.phi > best_phi || (k.phi == best_phi && s < best)) {
      best_phi = k.phi;
      best = s;
    }
  });
  return best;
}

Pss_samples::Plane_value Pss_samples::nearest_plane(const Vector3& x) const {
  const std::size_t i = grid_.nearest(x);
  return {(x - cloud_.points[i]).dot(cloud_.normals[i]), cloud_.normals[i]};
}

}  // namespace pmorph::internal

namespace pmorph::internal {

namespace {

// Widens the near bound far above the rounding of the distances (see Pss_neighborhood::collect).
constexpr double near_bound_factor = 1 + 1e-9;
// The most candidates a near gather counts (four 16-bit lane counters).
constexpr std::size_t max_lane_entries = std::size_t(4) * 0xFFFF;

// Copies the run [b, e) of the grid into the columns and returns the new count k of candidates within r2 of
// the centre, without a branch per point (half of the points of the runs are outside, an unpredictable test).
// Candidate k goes to lane k mod 4: Whole, to entry k; otherwise, only when it lies within its support plus
// the near distance (near2: that bound squared for the global support; per-point radii get theirs here), to
// the next free entry of its lane. `lanes` counts the entries taken, lane j in bits 16 j to 16 j + 15 (in a
// register: counters in memory made each point wait for the last one's store). The columns and the samples'
// arrays as plain pointers, the per-point radii chosen at compile time: the loop keeps them in registers.
template <bool PerPoint, bool Whole>
std::size_t gather_run(const Vector3* points, const Vector3* normals, const double* inv_radius2, const double* radii,
                       std::size_t b, std::size_t e, const Vector3& centre, double r2, double near, double near2,
                       double* ox, double* oy, double* oz, double* nx, double* ny, double* nz, double* inv_r2,
                       double* radius, std::size_t k, std::uint64_t& lanes) {
  std::uint64_t taken = lanes;
  for (std::size_t s = b; s < e; ++s) {
    const Vector3 o = points[s] - centre;
    const Vector3& n = normals[s];
    const double o2 = o.squaredNorm();
    std::size_t at = k;
    const auto shift = unsigned(16 * (k & 3));
    if constexpr (!Whole) at = 4 * std::size_t((taken >> shift) & 0xFFFF) + (k & 3);
    ox[at] = o.x();
    oy[at] = o.y();
    oz[at] = o.z();
    nx[at] = n.x();
    ny[at] = n.y();
    nz[at] = n.z();
    if constexpr (PerPoint) {
      inv_r2[at] = inv_radius2[s];
      radius[at] = radii[s];
    }
    if constexpr (!Whole) {
      double bound2 = near2;
      if constexpr (PerPoint) bound2 = ((radii[s] + near) * near_bound_factor) * ((radii[s] + near) * near_bound_factor);
      taken += std::uint64_t(o2 < bound2 ? 1 : 0) << shift;
    }
    k += o2 <= r2 ? 1 : 0;
  }
  lanes = taken;
  return k;
}

}  // namespace

void Pss_neighborhood::gather(const Pss_samples& samples, const Vector3& centre, double reach) {
  centre_ = centre;
  reach_ = reach;
  kernel_reach_ = samples.reach();
  support_ = samples.support();
  inv_h2_ = samples.inv_support2();
  per_point_ = samples.has_per_point_radii();
  near_distance_ = near_batch_distance * kernel_reach_;
  gathered_ = true;
  // Without a margin of the near distance (a single fit at the centre) the ball is gathered whole.
  collect(samples, !(reach >= (kernel_reach_ + near_distance_) * near_bound_factor));
}

void Pss_neighborhood::widen(const Pss_samples& samples) { collect(samples, true); }

// A candidate at |o| >= (h + e)(1 + 1e-9) from the centre, h its support, is beyond its kernel from any x
// within e of the centre: |q| = |o - (x - c)| >= h (1 + 1e-9) up to a few roundings of 1e-16, so
// 1 - |q|^2 / h^2 rounds below 0 and its weight and weight derivative are exactly 0.
void Pss_neighborhood::collect(const Pss_samples& samples, bool whole) {
  whole_ = whole;
  const Neighbor_search& grid = samples.grid();
  const double r2 = reach_ * reach_;
  const double near = near_distance_;
  const double near2 = ((support_ + near) * near_bound_factor) * ((support_ + near) * near_bound_factor);
  const Vector3* points = &grid.slot_point(0);
  const Vector3* normals = &samples.normal(0);
  const double* inv_radius2 = samples.inv_radii2().data();
  const double* radii = samples.radii().data();
  std::size_t k = 0;
  std::uint64_t lanes = 0;
  bool too_many = false;  // for the lanes' 16-bit counters: a ball of 2^18 samples is gathered whole
  grid.for_each_run_in_ball(centre_, reach_, [&](std::size_t b, std::size_t e) {
    too_many = too_many || (!whole && k + (e - b) >= max_lane_entries);
    if (too_many) return;
    const std::size_t need = k + (e - b) + 8;
    if (ox_.size() < need)
      for (auto* v : {&ox_, &oy_, &oz_, &nx_, &ny_, &nz_, &inv_r2_, &radius_}) v->resize(2 * need);
    double *ox = ox_.data(), *oy = oy_.data(), *oz = oz_.data(), *nx = nx_.data(), *ny = ny_.data(),
           *nz = nz_.data(), *inv_r2 = inv_r2_.data(), *radius = radius_.data();
    // The four instantiations of the loop, chosen once per run.
    const auto run = [&](auto per_point, auto whole_ball) {
      return gather_run<decltype(per_point)::value, decltype(whole_ball)::value>(
          points, normals, inv_radius2, radii, b, e, centre_, r2, near, near2, ox, oy, oz, nx, ny, nz, inv_r2,
          radius, k, lanes);
    };
    if (whole)
      k = per_point_ ? run(std::true_type{}, std::true_type{}) : run(std::false_type{}, std::true_type{});
    else
      k = per_point_ ? run(std::true_type{}, std::false_type{}) : run(std::false_type{}, std::false_type{});
  });
  if (too_many) {
    collect(samples, true);
    return;
  }
  count_ = k;
  // Padding, to whole batches: beyond every kernel (the evaluation point is within `reach` of the centre),
  // null normal.
  std::size_t filled[4] = {k / 4 + (k % 4 > 0), k / 4 + (k % 4 > 1), k / 4 + (k % 4 > 2), k / 4};
  if (!whole)
    for (std::size_t lane = 0; lane < 4; ++lane) filled[lane] = std::size_t((lanes >> (16 * lane)) & 0xFFFF);
  const std::size_t batches = *std::max_element(filled, filled + 4);
  padded_ = 4 * batches;
  if (ox_.size() < padded_ + 4)
    for (auto* v : {&ox_, &oy_, &oz_, &nx_, &ny_, &nz_, &inv_r2_, &radius_}) v->resize(padded_ + 4);
  const double far = 4 * reach_;
  for (std::size_t lane = 0; lane < 4; ++lane)
    for (std::size_t i = 4 * filled[lane] + lane; i < padded_; i += 4) {
      ox_[i] = oy_[i] = oz_[i] = far;
      nx_[i] = ny_[i] = nz_[i] = 0;
      inv_r2_[i] = 1 / r2;
      radius_[i] = 0;
    }
}

Pss_neighborhood& thread_neighborhood() {
  thread_local Pss_neighborhood nb;
  return nb;
}

}  // namespace pmorph::internal
