// pmorph internal: what the four point set surfaces share: the samples, their grid, the kernel, and the
// iterated projection loop.
#ifndef PMORPH_INTERNAL_PSS_SAMPLES_H
#define PMORPH_INTERNAL_PSS_SAMPLES_H

#include <pmorph/internal/neighbor_search.h>
#include <pmorph/pss/point_set_surface.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace pmorph::internal {

/// The kernel of every model: phi(d) = (1 - d^2/h^2)^4 on [0, h), the compactly supported kernel of
/// Guennebaud & Gross 2007. It is smooth (C^3 at the border), cheap (no exp), and its support h is the radius
/// of the ball the grid is queried with. `dphi` is d phi / d(x) / (x - p) so that grad phi = dphi (x - p).
struct Kernel_value {
  double phi = 0;
  double dphi = 0;
};
inline Kernel_value kernel(double d2, double inv_h2) {
  const double t = 1 - d2 * inv_h2;
  if (t <= 0) return {};
  const double t3 = t * t * t;
  return {t3 * t, -8 * inv_h2 * t3};
}

/// The sample set of a point set surface: oriented samples, their grid, and the kernel support of each
/// sample (one global support, or per-point radii).
class Pss_samples {
 public:
  /// Validates (non-empty, normals, finite, positive scale) and builds the grid and the radii.
  Pss_samples(Oriented_point_cloud cloud, const Pss_parameters& parameters);

  const Oriented_point_cloud& cloud() const { return cloud_; }
  /// Unique to this sample set (copies share it: same samples, same answers), for caches keyed by surface.
  std::uint64_t id() const { return id_; }
  const Pss_parameters& parameters() const { return parameters_; }
  /// Global support, or the mean of the per-point radii.
  double support() const { return support_; }

  /// Calls f(slot, q, kernel) for every sample whose kernel reaches x, with q = p - x (the fit frame is
  /// centred on x: large coordinates cancel here, once) and the kernel value at x (phi > 0). `slot` indexes
  /// the grid order: read the sample's data with normal(slot) and radius(slot), stored in that order so the
  /// scan stays contiguous in memory.
  template <typename F>
  void for_each_neighbor(const Vector3& x, F&& f) const {
    if (inv_radius2_.empty()) {
      grid_.for_each_slot_in_ball(x, support_, [&](std::size_t s, double d2) {
        const Kernel_value k = kernel(d2, inv_support2_);
        if (k.phi > 0) f(s, Vector3(grid_.slot_point(s) - x), k);
      });
    } else {
      grid_.for_each_slot_in_ball(x, max_radius_, [&](std::size_t s, double d2) {
        const Kernel_value k = kernel(d2, inv_radius2_[s]);
        if (k.phi > 0) f(s, Vector3(grid_.slot_point(s) - x), k);
      });
    }
  }
  /// The largest kernel support of any sample: a ball of this radius around x holds every sample whose
  /// kernel reaches x.
  double reach() const { return inv_radius2_.empty() ? support_ : max_radius_; }
  double inv_support2() const { return inv_support2_; }
  double inv_radius2(std::size_t slot) const { return inv_radius2_[slot]; }
  const Neighbor_search& grid() const { return grid_; }
  const Vector3& normal(std::size_t slot) const { return normals_[slot]; }
  const Vector3& slot_point(std::size_t slot) const { return grid_.slot_point(slot); }
  /// Support of the sample in `slot`.
  double radius(std::size_t slot) const { return inv_radius2_.empty() ? support_ : radii_[slot]; }
  bool has_per_point_radii() const { return !inv_radius2_.empty(); }
  /// The per-point supports and their inverse squares in slot order (empty with a global support).
  const std::vector<double>& radii() const { return radii_; }
  const std::vector<double>& inv_radii2() const { return inv_radius2_; }
  bool is_defined_at(const Vector3& x) const;
  /// Slot of the sample nearest to x among those whose kernel reaches x (size() when none). With per-point
  /// radii, "nearest" is the highest kernel value.
  std::size_t nearest_in_reach(const Vector3& x) const;
  /// Where no kernel reaches x, the implicit value and gradient continue as those of the nearest sample's
  /// tangent plane, so that value() has a meaningful sign everywhere (inside/outside far from the samples).
  struct Plane_value {
    double value;
    Vector3 gradient;
  };
  Plane_value nearest_plane(const Vector3& x) const;

 private:
  Oriented_point_cloud cloud_;
  Pss_parameters parameters_;
  Neighbor_search grid_;
  std::vector<Vector3> normals_;      // unit normals, in grid slot order
  std::vector<double> radii_;         // per-point supports in slot order (empty with a global support)
  std::vector<double> inv_radius2_;
  double support_ = 0, inv_support2_ = 0, max_radius_ = 0;
  std::uint64_t id_ = 0;
};

using Array4 = Eigen::Array<double, 4, 1>;

/// On a lambda passed to Pss_neighborhood::for_each_batch: GCC otherwise kept the APSS moments' lambda out of
/// line, each batch stored to memory and read back by a call (13 % of a Table 2 dilation's CPU time).
#if defined(__GNUC__) || defined(__clang__)
#define PMORPH_BATCH_INLINE __attribute__((always_inline))
#else
#define PMORPH_BATCH_INLINE
#endif

/// Four candidates of a Pss_neighborhood seen from an evaluation point x.
struct Neighbor_batch {
  Array4 qx, qy, qz;  ///< p - x
  Array4 nx, ny, nz;  ///< unit normal (0 on padding)
  Array4 phi, dphi;   ///< kernel at x (see kernel()): 0 beyond the sample's support and on padding
  Array4 radius;      ///< the sample's support
};

/// The samples within `reach` of a centre c, copied out of the grid in structure-of-arrays form (offsets
/// p - c, normals, supports), padded to a multiple of four. One projection fits several times at points
/// that move much less than the support: gathering a slightly larger ball once and re-weighting it is
/// cheaper than walking the grid at every fit, and the fits then run on short contiguous arrays four
/// samples at a time. Offsets are taken in double from the centre (large coordinates cancel there, once)
/// and the evaluation point's offset from it is subtracted next, so the fit frame is still centred on x.
///
/// The set is exact, not approximate: covers(x) says when every sample whose kernel reaches x is in it,
/// and candidates beyond the kernel get weight exactly 0, so a fit on it equals a fit on a fresh query up to
/// the order of the sums.
///
/// Candidate k of the ball is summed in lane k mod 4. Most fits are evaluated near the centre (85 % of a
/// Table 2 dilation's within an eighth of the kernel reach), and from there the candidates farther than
/// their support plus that distance have weight exactly 0: gather() leaves them out, each lane keeping its
/// own candidates in order (a third fewer batches). A lane's sum without its terms that are exactly +0 or
/// -0 is the same, bit for bit (a lane starts at +0 and never holds -0). A fit farther from the centre
/// needs the whole ball first: reads() says when, widen() gathers it around the same centre.
class Pss_neighborhood {
 public:
  /// The samples within `reach` of `centre`, those a fit within near_batch_distance of the centre reads.
  void gather(const Pss_samples& samples, const Vector3& centre, double reach);
  /// All the samples of the ball gathered last (a fit anywhere in it).
  void widen(const Pss_samples& samples);
  /// True when B(x, samples.reach()) lies inside the gathered ball.
  bool covers(const Vector3& x) const {
    return gathered_ && (x - centre_).norm() + kernel_reach_ <= reach_ * (1 - 1e-12);
  }
  /// True when the set holds every candidate the kernel reaches from x (covers(x) and near enough to the
  /// centre, or the whole ball gathered): the fits at x may read it.
  bool reads(const Vector3& x) const {
    return covers(x) && (whole_ || (x - centre_).squaredNorm() <= near_distance_ * near_distance_);
  }
  /// Calls f(const Neighbor_batch&) for each group of four candidates, seen from x (reads(x) must hold).
  template <typename F>
  void for_each_batch(const Vector3& x, F&& f) const {
    if (per_point_)
      batches<true>(x, f);
    else
      batches<false>(x, f);
  }
  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  bool per_point_radii() const { return per_point_; }
  /// Forgets the set (the next covers() is false), e.g. between surfaces.
  void clear() { gathered_ = false; }

 private:
  template <bool PerPoint, typename F>
  void batches(const Vector3& x, F& f) const {
    const Vector3 d = x - centre_;
    const std::size_t n = padded_;
    Neighbor_batch b;
    for (std::size_t i = 0; i < n; i += 4) {
      b.qx = Eigen::Map<const Array4>(ox_.data() + i) - d.x();
      b.qy = Eigen::Map<const Array4>(oy_.data() + i) - d.y();
      b.qz = Eigen::Map<const Array4>(oz_.data() + i) - d.z();
      b.nx = Eigen::Map<const Array4>(nx_.data() + i);
      b.ny = Eigen::Map<const Array4>(ny_.data() + i);
      b.nz = Eigen::Map<const Array4>(nz_.data() + i);
      const Array4 d2 = b.qx * b.qx + b.qy * b.qy + b.qz * b.qz;
      if constexpr (PerPoint) {
        const Array4 inv_r2 = Eigen::Map<const Array4>(inv_r2_.data() + i);
        const Array4 t = (1 - d2 * inv_r2).max(0.0);
        const Array4 t3 = t * t * t;
        b.phi = t3 * t;
        b.dphi = -8 * inv_r2 * t3;
        b.radius = Eigen::Map<const Array4>(radius_.data() + i);
      } else {
        const Array4 t = (1 - d2 * inv_h2_).max(0.0);
        const Array4 t3 = t * t * t;
        b.phi = t3 * t;
        b.dphi = (-8 * inv_h2_) * t3;
        b.radius = Array4::Constant(support_);
      }
      f(b);
    }
  }

  void collect(const Pss_samples& samples, bool whole);

  Vector3 centre_ = Vector3::Zero();
  double reach_ = 0, kernel_reach_ = 0, support_ = 0, inv_h2_ = 0, near_distance_ = 0;
  bool per_point_ = false, gathered_ = false, whole_ = false;
  std::size_t count_ = 0, padded_ = 0;  // count_: the candidates of the whole ball
  // Columns, sized to a capacity (count_ and padded_ say how much is used).
  std::vector<double> ox_, oy_, oz_, nx_, ny_, nz_, inv_r2_, radius_;
};

/// A per-thread neighbourhood buffer (no allocation once warm).
Pss_neighborhood& thread_neighborhood();

/// Fits within this distance of a neighbourhood's centre (a fraction of the kernel reach) read only the
/// candidates the kernel may reach from there. Measured on Table 2's dilation at d-cover 0.002: 0.0625, 0.125
/// and 0.25 leave 69 %, 67 % and 78 % of the batches, and 19 %, 8.5 % and 5 % of the projections widen
/// (counted).
constexpr double near_batch_distance = 0.125;

/// A projection gathers its neighbourhood with this margin (a fraction of the kernel reach) and re-gathers
/// only when the iterate leaves it. Measured on bench_pss's input (see benchmark/README.md).
constexpr double neighborhood_margin = 0.5;

/// A fit at x: the implicit value and gradient there, and one projection step: x - distance * direction is
/// the projection onto the primitive fitted at x, whose normal there is `normal`.
struct Pss_step {
  bool defined = false;  ///< false: no sample in reach, or a degenerate fit
  double value = 0;
  Vector3 gradient = Vector3::Zero();
  double distance = 0;
  Vector3 direction = Vector3::Zero();
  Vector3 normal = Vector3::Zero();
  double local_support = 0;  ///< kernel support around x: the length the tolerance is relative to
};

/// The projection rule shared by the models: refit at the moved point (x_{k+1} = x_k - d_k g_k, the paper's
/// iterated Eq. 5, as Ponca does), until the step is below tolerance x local support. MeshLab instead
/// projects the original query onto the primitive fitted at the current iterate; both stop on the
/// stationary set P(x) = x, and moving the point lets the neighbourhood follow it.
///
/// The iteration starts from the projection of x onto the tangent plane of the nearest sample in reach.
/// Started at x itself, a query near the border of the kernel support sees a handful of samples with tiny
/// weights; the primitive fitted to them can pass through x, which is then a (spurious) stationary point
/// far off the surface, and elsewhere there the iteration converges slowly. On the benchmark input (queries
/// 0.01 off a sphere, support 0.011) this is the difference between a few % and no stray projection.
///
/// The fits read a Pss_neighborhood gathered around the starting point with a margin, re-gathered only when
/// the iterate leaves it (see Pss_neighborhood).
template <typename StepFunction>
Surface_projection iterate_projection_once(const Pss_samples& samples, const Vector3& x0, StepFunction& step) {
  const Pss_parameters& parameters = samples.parameters();
  Surface_projection result;
  result.point = x0;
  const std::size_t nearest = samples.nearest_in_reach(x0);
  if (nearest == samples.cloud().size()) {
    result.status = Projection_status::too_far;  // no sample in reach: the surface is undefined here
    return result;
  }
  const Vector3& n = samples.normal(nearest);
  Vector3 x = x0 - (x0 - samples.slot_point(nearest)).dot(n) * n;
  Pss_neighborhood& nb = thread_neighborhood();
  nb.clear();
  const int budget = parameters.max_iterations > 0 ? parameters.max_iterations : 1;
  for (int it = 1; it <= budget; ++it) {
    if (!nb.covers(x)) nb.gather(samples, x, (1 + neighborhood_margin) * samples.reach());
    else if (!nb.reads(x)) nb.widen(samples);
    const Pss_step s = step(nb, x);
    result.iterations = it;
    if (!s.defined) {  // the iterate left the data, or a degenerate fit
      result.status = Projection_status::unstable;
      return result;
    }
    x -= s.distance * s.direction;
    result.point = x;
    result.normal = s.normal;
    if (std::abs(s.distance) <= parameters.tolerance * s.local_support) {
      result.status = Projection_status::converged;
      return result;
    }
  }
  result.status = Projection_status::not_converged;
  return result;
}

/// The last projections of this thread, by surface and query point. A projection is a function of both, and
/// the polish of a morphological projection asks for the same point again: 16 % of a Table 2 dilation's PSS
/// projections (123k of 784k at d-cover 0.002) repeat one of the thread's last 16. A repeat is answered from
/// here, bit for bit (the point compared bitwise).
class Recent_projections {
 public:
  const Surface_projection* find(std::uint64_t surface, const Vector3& x) const {
    const Key key = bits_of(x);
    for (const Entry& e : entries_)
      if (e.surface == surface && e.key == key) return &e.result;
    return nullptr;
  }
  void add(std::uint64_t surface, const Vector3& x, const Surface_projection& result) {
    entries_[next_++ % entries_.size()] = {surface, bits_of(x), result};
  }

 private:
  // The coordinates' bit patterns: -0 and +0 are different queries, and a NaN never matches itself anyway.
  using Key = std::array<std::uint64_t, 3>;
  static_assert(sizeof(Key) == sizeof(Vector3), "a key holds the three coordinates");
  static Key bits_of(const Vector3& x) {
    Key key;
    std::memcpy(key.data(), x.data(), sizeof(key));
    return key;
  }
  struct Entry {
    std::uint64_t surface = 0;  // 0: empty (surface ids start at 1)
    Key key{};
    Surface_projection result;
  };
  std::array<Entry, 16> entries_{};
  std::size_t next_ = 0;
};

/// iterate_projection_once(), answered from this thread's Recent_projections when the point repeats.
template <typename StepFunction>
Surface_projection iterate_projection(const Pss_samples& samples, const Vector3& x0, StepFunction&& step) {
  thread_local Recent_projections recent;
  if (const Surface_projection* known = recent.find(samples.id(), x0)) return *known;
  Surface_projection result = iterate_projection_once(samples, x0, step);
  recent.add(samples.id(), x0, result);
  return result;
}

/// value and gradient from a fit, or from the nearest sample's plane where the fit is undefined.
template <typename Fit>
Pss_samples::Plane_value evaluate(const Pss_samples& samples, const Vector3& x, Fit&& fit) {
  Pss_neighborhood& nb = thread_neighborhood();
  nb.gather(samples, x, samples.reach());
  const Pss_step s = fit(nb, x);
  if (s.defined) return {s.value, s.gradient};
  return samples.nearest_plane(x);
}

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_PSS_SAMPLES_H
