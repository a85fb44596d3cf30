// pmorph internal: the implementation of Morphological_projector (included by its header; the library's own
// element models are instantiated once in src/lib/morphology/morphological_projection.cpp).
#ifndef PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGICAL_PROJECTION_IMPL_H
#define PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGICAL_PROJECTION_IMPL_H

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/morphology/internal/poisson_disk.h>

#include <CGAL/tags.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <type_traits>
#include <utility>

namespace pmorph {

namespace internal {
struct Mean_shift_neighbor {
  std::uint32_t index;
  double exponent;
};

// Elements that name the face of B supporting a direction (Lp_ball: edges and faces of the cube and the
// octahedron). The Euclidean ball has none and keeps its own steps.
template <typename E, typename = void>
struct Has_support_faces : std::false_type {};
template <typename E>
struct Has_support_faces<E, std::void_t<decltype(std::declval<const E&>().support_face_directions_at(
                                Vector3(), Vector3(), 0.0, static_cast<Vector3*>(nullptr)))>>
    : std::bool_constant<!E::is_euclidean_ball> {};

// How far (in the components of a unit normal) the surface normal at a centre may be from the normal cone
// of an edge or face of the element for that edge or face to be treated as the touching one. A centre d off
// the contact along an edge tilts the normal by d x curvature; the plain steps left centres up to 0.05 off
// on a unit sphere sampled at 0.046. A vertex contact within the tolerance costs a failed free step.
inline constexpr double support_face_tolerance = 0.1;
// The same once the centre is refined (its normal is then in the touching face's cone to about 1e-3).
inline constexpr double contact_face_tolerance = 0.01;
}  // namespace internal

template <typename E>
Morphological_projector<E>::Morphological_projector(const Point_set_surface& surface, const E& element,
                                                    Morphology_side side,
                                                    const Morphological_projection_parameters& parameters)
    : element_(side == Morphology_side::dilation ? element : element.reflection()),
      side_(side),
      sign_(side == Morphology_side::dilation ? 1.0 : -1.0),
      surface_(&surface) {
  surface_samples_ = &surface.samples();
  init(surface.samples(), surface.sample_grid(), parameters);
}

template <typename E>
Morphological_projector<E>::Morphological_projector(const Oriented_point_cloud& samples, const E& element,
                                                    Morphology_side side,
                                                    const Morphological_projection_parameters& parameters)
    : element_(side == Morphology_side::dilation ? element : element.reflection()),
      side_(side),
      sign_(side == Morphology_side::dilation ? 1.0 : -1.0) {
  surface_samples_ = &samples;
  init(samples, nullptr, parameters);
}

template <typename E>
void Morphological_projector<E>::init(const Oriented_point_cloud& samples, const internal::Neighbor_search* sample_grid,
                                      const Morphological_projection_parameters& parameters) {
  if (samples.empty()) throw Input_error("morphology: the input point set is empty");
  if (!samples.has_normals()) throw Input_error("morphology: the input points need oriented normals");
  if (parameters.number_of_seeds < 1 || parameters.number_of_seeds > Morphological_projection::max_modes)
    throw Parameter_error("number_of_seeds: must be between 1 and " +
                          std::to_string(Morphological_projection::max_modes));
  if (parameters.bandwidth < 0 || parameters.coarse_radius < 0 || parameters.tolerance < 0)
    throw Parameter_error("morphological projection: bandwidth, coarse_radius and tolerance must be >= 0");
  params_ = parameters;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!(samples.normals[i].norm() > 0) || !samples.points[i].allFinite())
      throw Input_error("morphology: input point " + std::to_string(i) + " has a zero normal or a non-finite value");
  // The set-up's loops run with TBB when asked (each item writes its own slot, sums are taken in order: the
  // same projector whatever the threads).
  auto run = [&](std::size_t n, auto&& body) {
    if (params_.parallel) internal::chunked_for<CGAL::Parallel_tag>(n, body, Progress_callback(), 1024);
    else internal::chunked_for<CGAL::Sequential_tag>(n, body, Progress_callback(), 1024);
  };
  // The samples are stored in the cell order of a grid of about 12 samples per cell (x fastest, then y, z)
  // so that the mean shift's neighbourhoods are contiguous in memory; original_index_ maps back. That grid,
  // renumbered in its own order, is then the fine one; it is the surface's grid when there is one (the same
  // points and cell size), copied: no layout at all instead of four and a sort (half of the ball's set-up:
  // benchmark/README.md, end to end).
  {
    internal::Neighbor_search probe =
        sample_grid && sample_grid->size() == samples.size() ? *sample_grid : internal::Neighbor_search(samples.points);
    original_index_.resize(samples.size());
    points_.resize(samples.size());
    normals_.resize(samples.size());
    run(samples.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) {
        const std::size_t i = probe.index_of_slot(k);
        original_index_[k] = i;
        points_[k] = probe.slot_point(k);
        normals_[k] = (sign_ / samples.normals[i].norm()) * samples.normals[i];
      }
    });
    probe.renumber_by_slot();
    fine_ = std::move(probe);
  }
  // Mean nearest-neighbour spacing on a deterministic subset (every k-th sample) for speed.
  {
    const std::size_t stride = std::max<std::size_t>(1, points_.size() / 20000);
    std::vector<double> nearest((points_.size() + stride - 1) / stride, -1.0);
    run(nearest.size(), [&](std::size_t b, std::size_t e) {
      thread_local std::vector<std::size_t> idx;
      thread_local std::vector<double> d2;
      for (std::size_t k = b; k < e; ++k) {
        fine_.k_nearest(points_[k * stride], 2, idx, d2);
        if (d2.size() == 2) nearest[k] = std::sqrt(d2[1]);
      }
    });
    double sum = 0;
    std::size_t count = 0;
    for (const double d : nearest)
      if (d >= 0) sum += d, ++count;
    spacing_ = count ? sum / double(count) : element_.scale() / 10;
    if (!(spacing_ > 0)) spacing_ = element_.scale() / 10;
  }
  sigma_ = params_.bandwidth > 0 ? params_.bandwidth : 2 * spacing_;
  inv_sigma2_ = 1 / (sigma_ * sigma_);
  // We chose a value kernel half as wide as the spatial one: the modes are the same, the mean shift
  // contracts about five times faster than with equal widths (the paper's Eq. 10 uses one sigma for both).
  inv_sigma_b2_ = 4 * inv_sigma2_;
  tol_ = params_.tolerance > 0 ? params_.tolerance : 1e-5 * element_.scale();
  gamma_ = element_.minimum();
  support_ = surface_ ? surface_->support() : 0;
  separation_ = 2 * sigma_;
  search_ratio_ = element_.bounding_radius() / element_.inner_radius();
  if constexpr (E::is_euclidean_ball) {
    // The exact fit needs neither the mean shift's grid nor the coarse seeds.
    if (params_.closest_sample_ball) {
      closest_ = internal::Closest_sample_search(points_, params_.parallel);
      return;
    }
  }
  fine_ = internal::Neighbor_search(points_, sigma_);

  // Sec. 4: a Poisson-disk subsample at a fifth of the element scale, in a grid of cell = scale.
  coarse_radius_ = params_.coarse_radius > 0 ? params_.coarse_radius : element_.scale() / 5;
  internal::Poisson_disk_grid grid(coarse_radius_);
  for (const Vector3& p : points_) grid.try_insert(p);
  coarse_points_ = grid.points();
  coarse_ = internal::Neighbor_search(coarse_points_, element_.scale());
  // The coarse search can miss the best sample by the coarse radius; values within this margin of the
  // best are still candidates for the second seed.
  margin_ = element_.max_gradient_norm() * coarse_radius_;
  separation_ = std::max(separation_, coarse_radius_ * 1.5);
}

template <typename E>
std::size_t Morphological_projector<E>::nearest_sample(const Vector3& x) const {
  return closest_.empty() ? fine_.nearest(x) : closest_.nearest(x);
}

// The ball's exact fit: B_p(x) = |x - p| - s is lowest at the nearest sample, which is the mode Eq. 10
// converges to as sigma -> 0, without its bias (the weighted mean of the samples lies off a curved
// surface). One mode; a second part of the surface at the same distance (a crease of the result) is
// found by the polish of project_converged().
template <typename E>
void Morphological_projector<E>::closest_sample_fit(const Vector3& x, Fit& f) const {
  // Consecutive queries of a batch are usually close (the sampler's and project_points' orders): the last
  // answer of this thread bounds the search. The answer does not depend on the hint (determinism).
  thread_local std::size_t last = 0;
  const std::size_t i = closest_.nearest(x, last);
  last = i;
  Morphological_mode& m = f.modes[0];
  m.center = points_[i];
  m.normal = normals_[i];
  m.value = element_.value_at(m.center, x);
  m.best_sample = i;
  f.n = 1;
  f.best = 0;
}

template <typename E>
Vector3 Morphological_projector<E>::offset_seed(std::size_t i) const {
  const Vector3& p = surface_samples_->points[i];
  const Vector3 n = (sign_ / surface_samples_->normals[i].norm()) * surface_samples_->normals[i];
  return p + element_.support_point_at(p, n);
}

template <typename E>
void Morphological_projector<E>::to_original_indices(Morphological_projection& r) const {
  for (int j = 0; j < r.number_of_modes; ++j) r.modes[j].best_sample = original_index_[r.modes[j].best_sample];
}

// The closest coarse samples under the element distance B_p(x). Any p with B_p(x) <= v satisfies
// |x - p| <= (R_b / r_in) (v - gamma) for the elements' gauges (gamma = min B), so the ball query is exact
// for that bound.
template <typename E>
int Morphological_projector<E>::global_seeds(const Vector3& x, Vector3* seeds, int max_seeds) const {
  const Vector3& nn = coarse_points_[coarse_.nearest(x)];
  const double v0 = element_.value_at(nn, x);
  const double radius = std::max(0.0, search_ratio_ * (v0 + margin_ - gamma_));
  struct Candidate {
    double value;
    std::uint32_t index;
  };
  thread_local std::vector<Candidate> candidates;
  candidates.clear();
  double best = std::numeric_limits<double>::infinity();
  coarse_.for_each_in_ball(x, std::max(radius, (nn - x).norm()), [&](std::size_t i, double) {
    const double v = element_.value_at(coarse_points_[i], x);
    if (v <= v0 + margin_) candidates.push_back({v, std::uint32_t(i)});
    best = std::min(best, v);
  });
  // Seed j: the lowest value (ties: lowest index) within the margin of the best, at least the separation
  // away from the seeds already chosen. A linear scan per seed: cheaper than sorting the candidates.
  int n = 0;
  while (n < max_seeds) {
    int arg = -1;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const Candidate& c = candidates[k];
      if (c.value > best + margin_ && n > 0) continue;
      if (arg >= 0 && (c.value > candidates[std::size_t(arg)].value ||
                       (c.value == candidates[std::size_t(arg)].value && c.index > candidates[std::size_t(arg)].index)))
        continue;
      const Vector3& p = coarse_points_[c.index];
      bool far = true;
      for (int j = 0; j < n && far; ++j) far = (seeds[j] - p).squaredNorm() > separation_ * separation_;
      if (far) arg = int(k);
    }
    if (arg < 0) break;
    seeds[n++] = coarse_points_[candidates[std::size_t(arg)].index];
  }
  return n;
}

// The sample of lowest B_p(x) below `threshold` among those farther than sigma from every mode's centre
// (the bound on |x - p| above limits the search); +infinity when there is none. For the exact fit, `nearest`
// receives the sample nearest to x when one lies in the searched ball (then none outside it is nearer;
// ties: the lowest index, as Closest_sample_search), else -1: the final inside test then needs no search of
// its own (it was a third of the tree's nearest-sample time in fandisk's opening, benchmark/README.md).
template <typename E>
double Morphological_projector<E>::unrepresented_minimum(const Vector3& x, const Fit& f, double threshold,
                                                         std::size_t& arg, std::size_t* nearest) const {
  if (nearest) *nearest = std::size_t(-1);
  double best = std::numeric_limits<double>::infinity();
  const double sigma2 = sigma_ * sigma_;
  auto visit = [&](std::size_t i) {
    const double v = element_.value_at(points_[i], x);
    if (!(v < threshold) || !(v < best)) return;
    for (int j = 0; j < f.n; ++j)
      if ((f.modes[j].center - points_[i]).squaredNorm() < sigma2) return;
    best = v, arg = i;
  };
  const double radius = search_ratio_ * (threshold - gamma_);
  if (closest_.empty()) {
    fine_.for_each_in_ball(x, radius, [&](std::size_t i, double) { visit(i); });
  } else {
    // The ball reaches one element radius from x: the tree skips the empty cells the grid would scan.
    thread_local std::vector<std::size_t> found;
    closest_.in_ball(x, radius, found);
    for (std::size_t i : found) visit(i);  // increasing index: the same winner as the grid's scan
    if (nearest) {
      // The squared distance summed as the tree sums it (x, y, z in order; no FMA), the same winner.
      double nearest2 = std::numeric_limits<double>::infinity();
      for (std::size_t i : found) {
        const double dx = x[0] - points_[i][0], dy = x[1] - points_[i][1], dz = x[2] - points_[i][2];
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < nearest2) nearest2 = d2, *nearest = i;
      }
    }
  }
  return best;
}

// The inside test where the surface is not defined (dense samplings): the side of the nearest sample's
// tangent plane, with the mean normal of the samples within sigma of it (a pseudo-normal). At a sharp edge
// the nearest sample's own normal is the normal of one face only, and a point facing the other face lies
// in its tangent plane (the sign is then a coin toss: an erosion kept points outside the end of a thin fin,
// at the element's distance from its edge); the mean normal of both faces decides it.
template <typename E>
bool Morphological_projector<E>::behind_nearest_sample(const Vector3& x, std::size_t nearest) const {
  const std::size_t i = nearest != std::size_t(-1) ? nearest : nearest_sample(x);
  Vector3 normal = Vector3::Zero();
  fine_.for_each_in_ball(points_[i], sigma_, [&](std::size_t j, double) { normal += normals_[j]; });
  return (x - points_[i]).dot(normal) < 0;
}

// The exact fit's centre is sample i with its own normal, x behind its tangent plane. At the rim of a thin
// sheet (an erosion's, in an opening) that normal is one side's, and the half of the rim's cap beyond its
// plane counted as inside: step() pushed those points through the centre, they converged onto points already
// taken and the opening's caps were left bare (coverage p99 0.75 -> 1.81 spacings at the goal size,
// benchmark/README.md). Where the normals within sigma of the sample spread by more than 120 degrees (a
// rim, or a sheet thinner than sigma) the side of its pseudo-normal's plane decides, as in
// behind_nearest_sample(). We chose that bound to leave edges up to 120 degrees as they were: at fandisk's
// right-angled edges the pseudo-normal moved samples of the closing's dilation (9dafddb, reverted) and its
// crease recall fell from 0.976 to 0.933 in test_closing_opening by the sampling's chance (two crease points
// 1.002 and 1.03 spacings from a sample), not by a bias; where the normals are that close the own plane errs
// only on the narrow end of a cap. Only an `inside` answer is checked: the reverse error (a point inside a
// sheet taken as outside) lies within the surface's support, where the surface decides (inside()).
template <typename E>
bool Morphological_projector<E>::behind_rim_sample(const Vector3& x, std::size_t i) const {
  Vector3 normal = Vector3::Zero();
  double spread = 1;  // the lowest cosine between sample i's normal and a neighbour's
  fine_.for_each_in_ball(points_[i], sigma_, [&](std::size_t j, double) {
    normal += normals_[j];
    spread = std::min(spread, normals_[j].dot(normals_[i]));
  });
  return !(spread < -0.5) || (x - points_[i]).dot(normal) < 0;
}

// Eq. 10, normalised (PAPER-NOTES): c <- sum w_i p_i / sum w_i with
// w_i = exp(-|c - p_i|^2 / sigma^2) exp(-(v_i^2 - v_min^2) / sigma_b^2), v_i = B_{p_i}(x) - gamma >= 0
// (the offset gamma of Eq. 37 makes the objective a density). Subtracting v_min only rescales all weights
// and keeps them from underflowing when the element is much larger than sigma.
template <typename E>
bool Morphological_projector<E>::mean_shift(const Vector3& x, Vector3 c, Morphological_mode& mode) const {
  thread_local std::vector<internal::Mean_shift_neighbor> nb;
  const double radius = 2 * sigma_;
  const double stop2 = (0.01 * sigma_) * (0.01 * sigma_);
  const double value_tolerance = 1e-4 * sigma_;
  double last_value = std::numeric_limits<double>::infinity();
  bool any = false;
  Vector3 normal = Vector3::Zero();
  std::size_t best_sample = 0;
  for (int it = 0; it < params_.mean_shift_iterations; ++it) {
    nb.clear();
    double vmin = std::numeric_limits<double>::infinity();
    fine_.for_each_in_ball(c, radius, [&](std::size_t i, double d2) {
      const double v = std::max(0.0, element_.value_at(points_[i], x) - gamma_);
      if (v < vmin) vmin = v, best_sample = i;
      nb.push_back({std::uint32_t(i), d2 * inv_sigma2_ + v * v * inv_sigma_b2_});
    });
    if (nb.empty()) break;
    any = true;
    const double offset = vmin * vmin * inv_sigma_b2_;
    double w_sum = 0;
    Vector3 p_sum = Vector3::Zero();
    normal.setZero();
    for (const auto& q : nb) {
      const double w = std::exp(offset - q.exponent);
      w_sum += w;
      p_sum += w * points_[q.index];
      normal += w * normals_[q.index];
    }
    const Vector3 next = p_sum / w_sum;
    const double moved2 = (next - c).squaredNorm();
    c = next;
    // What the projection needs is B_c(x): stop once it settles too (flat minima of polyhedral elements
    // leave the centre free to drift along a face, at no cost to the result).
    const double value = element_.value_at(c, x);
    const bool settled = std::abs(value - last_value) < value_tolerance;
    last_value = value;
    if (moved2 < stop2 || (settled && it > 0)) break;
  }
  if (!any) return false;
  mode.center = c;
  const double nn = normal.norm();
  mode.normal = nn > 0 ? Vector3(normal / nn) : Vector3::UnitZ();
  mode.value = element_.value_at(c, x);
  mode.best_sample = best_sample;
  return true;
}

template <typename E>
void Morphological_projector<E>::fit(const Vector3& x, const Vector3* seeds, int n_seeds, Fit& f) const {
  if (!closest_.empty()) {
    closest_sample_fit(x, f);
    return;
  }
  f.n = 0;
  f.best = -1;
  for (int s = 0; s < n_seeds; ++s) {
    Morphological_mode m;
    if (!mean_shift(x, seeds[s], m)) continue;
    // Seeds that climbed to the same mode are merged (keep the lower value).
    int same = -1;
    for (int j = 0; j < f.n && same < 0; ++j)
      if ((f.modes[j].center - m.center).squaredNorm() < 0.25 * sigma_ * sigma_) same = j;
    if (same >= 0) {
      if (m.value < f.modes[same].value) f.modes[same] = m;
      continue;
    }
    f.modes[f.n++] = m;
  }
  for (int j = 0; j < f.n; ++j)
    if (f.best < 0 || f.modes[j].value < f.modes[f.best].value) f.best = j;  // Eq. 11
}

// The indicator I_h (Sec. 3.4): the sign of the point set surface where it is defined (within its support
// of the centre); farther away, the side of the tangent plane at the fitted centre.
template <typename E>
bool Morphological_projector<E>::inside(const Vector3& x, const Morphological_mode& mode) const {
  if (surface_ && (x - mode.center).squaredNorm() < support_ * support_ && surface_->is_defined_at(x))
    return sign_ * surface_->value(x) < 0;
  // For a ball the fitted centre is the closest surface point, so its tangent plane decides (at a rim, its
  // pseudo-normal's: behind_rim_sample()). Other elements reach x from centres that need not be close to it (a
  // cube's face slides over a whole patch).
  if constexpr (E::is_euclidean_ball) {
    const bool behind = (x - mode.center).dot(mode.normal) < 0;
    return behind && (closest_.empty() || behind_rim_sample(x, mode.best_sample));
  }
  return behind_nearest_sample(x);
}

// P_B o epsilon (Eq. 12-14): shift a point on the wrong side past the surface by the element's extent,
// then the (Newton-like) step onto the fitted element.
template <typename E>
Vector3 Morphological_projector<E>::step(const Vector3& x0, const Fit& f) const {
  const Morphological_mode& m = f.modes[f.best];
  Vector3 x = x0;
  if (inside(x, m)) {
    Vector3 u = m.center - x;
    const double l = u.norm();
    u = l > 0 ? Vector3(u / l) : Vector3(-m.normal);
    x += element_.extent_at(m.center, u) * u;
  }
  const double v = element_.value_at(m.center, x);
  const Vector3 g = element_.gradient_at(m.center, x);
  const double gn = g.norm();
  return gn > 0 ? Vector3(x - (v / gn) * (g / gn)) : x;
}

template <typename E>
double Morphological_projector<E>::coarse_minimum(const Vector3& x, Vector3* argmin) const {
  Vector3 seeds[1];
  const int n = global_seeds(x, seeds, 1);
  if (n == 0) return std::numeric_limits<double>::infinity();
  *argmin = seeds[0];
  return element_.value_at(seeds[0], x);
}

// Eq. 9 asks for the surface point whose element reaches closest to x; the mean shift's mode is only near
// it (the mean of the samples lies off a curved surface, and polyhedral elements touch the surface with a
// vertex, so the sample values err at first order). Starting from the best of the snapped mode, the mode's
// lowest sample and that sample snapped, each step goes to the minimiser on the tangent plane at c,
// x - ((x - c) . n / h(n)) b*(n) (h the extent, b* the support point: for a ball the foot of x on the
// plane), and back onto the surface; a step that does not lower B_c(x) is halved. Clean samples are on the
// surface, so the lowest sample also guards sharp input edges, which every PSS rounds.
// For a ball the minimiser is the foot of x, near the mode's lowest sample: clean samples lie on the
// surface within about one spacing of it, so the minimum of B_c(x) is at most the ball's sag over a spacing
// (spacing² / s, allowing for curvature) below that sample's value. A PSS point lower than that lies off the
// samples (the PSS of a sheet thinner than its support bulges past the sheet's rim: the dilation step of an
// opening grew 0.016 = half the spacing there) and is not taken. Other elements reach their minimiser
// from centres that can lie far from the mode's samples (a face sliding over a patch): no floor.
template <typename E>
void Morphological_projector<E>::refine_center(const Vector3& x, Morphological_mode& m, bool on_surface,
                                               double& face_tolerance) const {
  double value = element_.value_at(m.center, x);
  Vector3 c = m.center, n = m.normal;
  const double floor = E::is_euclidean_ball
                           ? element_.value_at(points_[m.best_sample], x) - spacing_ * spacing_ / element_.scale()
                           : -std::numeric_limits<double>::infinity();
  if (!on_surface) {
    const Vector3 sample = points_[m.best_sample];
    value = element_.value_at(sample, x);
    c = sample, n = normals_[m.best_sample];
    // The ball's exact fit is the sample itself, and so is an extra mode. For a ball the steps below start
    // from the sample and its normal without projecting it first: their first trial is the surface point
    // at the foot of x on the sample's tangent plane, which is where the projected sample would lead; the
    // projection cost one PSS projection per polished point, a third of them all (benchmark/README.md, end
    // to end). Elements touching with a face need the surface's normal at the start (support_face).
    const int starts = m.center == sample ? (E::is_euclidean_ball ? 0 : 1) : 2;
    const Vector3 start_points[2] = {m.center, sample};
    for (int k = 0; k < starts; ++k) {
      const Surface_projection sp = surface_->project(start_points[k]);
      if (sp.status != Projection_status::converged) continue;
      const double v = element_.value_at(sp.point, x);
      if (v < value && v >= floor) value = v, c = sp.point, n = sign_ * sp.normal;
    }
  }
  // B changes at second order with the tangential position for a ball, at first order otherwise. (Ten times
  // larger, the ball's tolerance kept the end-to-end dilation's accuracy but lowered the crease recall of
  // fandisk's closing in test_closing_opening below its bound.)
  const double step_tolerance = E::is_euclidean_ball ? std::sqrt(2e-4 * element_.scale() * spacing_) : 1e-3 * spacing_;
  // For a ball a shorter step gains less than the full one (the gain is d^2 (1 - (1 - lambda)^2) / 2s on a
  // plane): a full step that does not lower B means the surface is no lower there than the current centre
  // (the PSS lies a little off the samples), and one halving covers the overshoot of a tangent-plane step on
  // a curved surface. Each halving costs a PSS projection; two thirds of the ball's trials were rejected.
  const double min_lambda = E::is_euclidean_ball ? 1.0 / 4 : 1.0 / 16;
  double lambda = 1;
  // Where an edge or a face of the element touches the surface, B_c(x) is flat to first order along it:
  // the tangent-plane step (whose support point jumps to a vertex with the sign of the normal's tiny
  // component along the edge) then leaves the centre where it is along the face and moves it only across,
  // and free_step() places it along the face. A failed free step (the face does not touch: a vertex or a
  // narrower face does) lowers the tolerance below the normal's largest component along the face. When it
  // failed because the surface is flat or concave along the face, which x does not enter, the caller keeps
  // that tolerance for the mode's next rounds: the same face would be tried and fail again there (most of
  // fandisk's free steps failed, on its planes, at one or two PSS probes each, and the tangent-plane steps
  // along the face before them). A free step that failed only by not lowering B_c(x) is tried again.
  double tolerance = internal::Has_support_faces<E>::value ? face_tolerance : -1;
  double kept_tolerance = tolerance;
  const int budget = internal::Has_support_faces<E>::value ? 24 : 12;
  // Other elements stop stepping (as when lambda runs out) once the steps are no longer worth a PSS
  // projection each (they were 99 per cube projection on fandisk, benchmark/README.md, Table 2): after an
  // accepted step that gained less than a tenth of the tolerance and less than half the step before (the
  // gains then shrink geometrically, about 8x a step: up to 13 more steps of the same length took nothing;
  // without the second test a tiny first gain also stopped steps that would gain more, and the octahedron
  // of test_morphology_minkowski lost accuracy, 4.58e-3 -> 6.17e-3), or when a halved step rose by more than
  // 0.45 of the rise of the step twice as long (on B(c + lambda d) = a lambda + b lambda^2 the ratio is above
  // 1/4 only uphill, a > 0, and 1/2 where B is linear along d, a vertex's support point jumping away; equal
  // rises of 0, a face lying on a plane: nothing to gain). The ball keeps its steps (its output is tuned).
  constexpr bool stop_stalled_steps = !E::is_euclidean_ball;
  const double negligible_gain = 0.1 * tol_;
  bool stalled = false;
  double last_rise = -1;  // the rise of B at the last trial when it was rejected, else -1
  double last_gain = 0;   // the gain of the last accepted step
  for (int it = 0; it < budget; ++it) {
    Vector3 directions[2];
    Vector3 nf = n;
    const int k = support_face(c, n, tolerance, directions, nf);
    const double h = element_.extent_at(c, nf);
    if (!(h > 0)) break;
    Vector3 target = x - ((x - c).dot(nf) / h) * element_.support_point_at(c, nf);
    for (int i = 0; i < k; ++i) target -= (target - c).dot(directions[i]) * directions[i];
    const Vector3 trial = c + lambda * (target - c);
    if (!(lambda > min_lambda) || stalled || (trial - c).squaredNorm() < step_tolerance * step_tolerance) {
      if (k == 0) break;
      stalled = false;
      last_rise = -1;
      const Vector3 tilt = n;
      const Free_step r = free_step(x, directions, k, c, n, value);
      if (r == Free_step::converged) break;
      if (r == Free_step::failed || r == Free_step::not_convex) {
        double largest = 0;
        for (int i = 0; i < k; ++i) largest = std::max(largest, std::abs(tilt.dot(directions[i])) / tilt.norm());
        tolerance = largest > 0 ? 0.99 * largest : -1;
        if (r == Free_step::not_convex) kept_tolerance = tolerance;
      }
      lambda = 1;
      continue;
    }
    const Surface_projection sp = surface_->project(trial);
    if (sp.status != Projection_status::converged) break;
    const double v = element_.value_at(sp.point, x);
    if (v < value && v >= floor) {
      if constexpr (stop_stalled_steps) {
        const double gain = value - v;
        stalled = gain < negligible_gain && gain < 0.5 * last_gain;
        last_gain = gain;
      }
      value = v, c = sp.point, n = sign_ * sp.normal;
      lambda = std::min(1.0, 2 * lambda);
      last_rise = -1;
    } else {
      if constexpr (stop_stalled_steps) {
        const double rise = v - value;
        stalled = last_rise >= 0 && rise >= 0.45 * last_rise;
        last_rise = rise;
      }
      lambda /= 2;
    }
  }
  m.center = c;
  m.normal = n;
  m.value = value;
  face_tolerance = kept_tolerance;
}

// The face of the element (vertex, edge or face, up to `tolerance` on the components of n; none when it is
// negative) whose normal cone holds the surface normal n at c: orthonormal directions along it, and n
// without its components along them (the normal of the planes that face supports). 0 for a vertex and for
// smooth elements.
template <typename E>
int Morphological_projector<E>::support_face(const Vector3& c, const Vector3& n, double tolerance,
                                             Vector3* directions, Vector3& face_normal) const {
  face_normal = n;
  if (!(tolerance >= 0)) return 0;
  if constexpr (internal::Has_support_faces<E>::value) {
    const int k = element_.support_face_directions_at(c, n, tolerance, directions);
    Vector3 m = n;
    for (int i = 0; i < k; ++i) m -= m.dot(directions[i]) * directions[i];
    const double l = m.norm();
    if (k > 0 && l > 0) {
      face_normal = m / l;
      return k;
    }
  }
  return 0;
}

// The centre's position along the touching edge (face) of the element: the minimiser of B_c(x) there is
// where the surface normal lies in that face's normal cone, i.e. has no component along the `k` directions
// (B changes at second order along them, like a ball's). Newton's method on those components, their
// derivatives along the surface from one probe per direction (the surface's curvature); the step is taken
// when it lowers B_c(x), halved up to three times. A surface flat or concave along the face has no
// minimiser there (the element then touches with a vertex): not_convex; a step that does not lower B: failed.
template <typename E>
typename Morphological_projector<E>::Free_step Morphological_projector<E>::free_step(const Vector3& x,
                                                                                     const Vector3* d, int k,
                                                                                     Vector3& c, Vector3& n,
                                                                                     double& value) const {
  // Unused rows and columns stay the identity (k = 1).
  Eigen::Matrix2d moved = Eigen::Matrix2d::Identity(), turned = Eigen::Matrix2d::Identity();
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();
  for (int i = 0; i < k; ++i) residual[i] = n.dot(d[i]);
  for (int j = 0; j < k; ++j) {
    const Vector3 t = d[j] - d[j].dot(n) * n;
    const double l = t.norm();
    if (!(l > 0)) return Free_step::failed;
    const Surface_projection sp = surface_->project(c + (spacing_ / l) * t);
    if (sp.status != Projection_status::converged) return Free_step::failed;
    const Vector3 nj = sign_ * sp.normal;
    for (int i = 0; i < k; ++i) {
      moved(i, j) = (sp.point - c).dot(d[i]);
      turned(i, j) = nj.dot(d[i]) - residual[i];
    }
  }
  // turned = J moved, J the derivative of the normal's components along the face: J must be positive
  // definite (a surface convex along the face) with a radius of curvature below 1000 element scales.
  if (!(std::abs(moved.determinant()) > 0)) return Free_step::failed;
  const Eigen::Matrix2d jacobian = turned * moved.inverse();
  const Eigen::Matrix2d symmetric = 0.5 * (jacobian + jacobian.transpose());
  const double min_curvature = 1e-3 / element_.scale();
  if (!(symmetric(0, 0) > min_curvature) || !(symmetric.determinant() > min_curvature * min_curvature))
    return Free_step::not_convex;
  Eigen::Vector2d step = jacobian.partialPivLu().solve(-residual);
  const double length = step.norm();
  if (!(length >= 1e-2 * spacing_)) return length < 1e-2 * spacing_ ? Free_step::converged : Free_step::failed;
  if (length > element_.scale()) step *= element_.scale() / length;
  for (int half = 0; half < 4; ++half, step /= 2) {
    Vector3 trial = c;
    for (int i = 0; i < k; ++i) trial += step[i] * d[i];
    const Surface_projection sp = surface_->project(trial);
    if (sp.status != Projection_status::converged) return Free_step::failed;
    const double v = element_.value_at(sp.point, x);
    if (v < value) {
      value = v, c = sp.point, n = sign_ * sp.normal;
      return Free_step::moved;
    }
  }
  return Free_step::failed;
}

// The outward normal of the result at x = c* + b (Appendix A.9). On a smooth input the normal cone of
// X + B at x is N_X(c*) ^ N_B(b). Where the element is smooth at b that is grad B. Where it is not (a cube's
// vertex or edge touching the surface) grad B is only one subgradient, off by up to 55 degrees, and the
// normal is the input's at c*, which lies in N_B(b). The paper corrects grad B by the derivative of c*
// (Eq. 42-44); we use this closed form instead: the input normal n projected onto N_B(b), the cone spanned
// by the element's gradients around b (projection onto the cone: the best non-negative combination
// of at most three of them). The projection also absorbs the error of c* along a flat direction (a cube's
// edge slides along the surface), which makes n itself tilt out of the cone. A ball is smooth: grad B.
template <typename E>
Vector3 Morphological_projector<E>::result_normal(const Vector3& x, const Morphological_mode& m) const {
  const Vector3 gradient = element_.gradient_at(m.center, x).normalized();
  if constexpr (E::is_euclidean_ball) {
    return sign_ * gradient;
  } else {
    const double nn = m.normal.norm();
    if (!(nn > 0)) return sign_ * gradient;
    const Vector3 n = m.normal / nn;
    constexpr int max_generators = 8;
    std::array<Vector3, max_generators> generators;
    int k = 0;
    generators[k++] = gradient;
    // The polish leaves a vertex contact within about 1e-4 x scale of the vertex: look that far around b.
    const double delta = 1e-3 * element_.scale();
    for (int d = 0; d < 27 && k < max_generators; ++d) {
      const int dx = d % 3 - 1, dy = d / 3 % 3 - 1, dz = d / 9 - 1;  // the 26 neighbours of the cell
      const Vector3 direction(dx, dy, dz);
      if (direction.isZero()) continue;
      const Vector3 g = element_.gradient_at(m.center, x + delta * direction.normalized()).normalized();
      bool known = false;
      for (int j = 0; j < k && !known; ++j) known = (generators[j] - g).squaredNorm() < 1e-10;
      if (!known && g.allFinite()) generators[k++] = g;
    }
    if (k == 1) return sign_ * gradient;
    // Smallest residual |G_S l - n| over subsets S of one to three generators with l > 0.
    Vector3 best = gradient;
    double best_residual = std::numeric_limits<double>::infinity();
    const auto consider = [&](std::initializer_list<int> subset) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> G(3, int(subset.size()));
      int c = 0;
      for (int j : subset) G.col(c++) = generators[std::size_t(j)];
      const Eigen::MatrixXd normal_matrix = G.transpose() * G;
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal_matrix);
      if (ldlt.info() != Eigen::Success || !(std::abs(normal_matrix.determinant()) > 1e-12)) return;
      const Eigen::VectorXd l = ldlt.solve(G.transpose() * n);
      if ((l.array() <= 0).any()) return;
      const Vector3 v = G * l;
      const double residual = (v - n).squaredNorm();
      if (residual < best_residual && v.norm() > 1e-6) best_residual = residual, best = v.normalized();
    };
    for (int a = 0; a < k; ++a) {
      consider({a});
      for (int b = a + 1; b < k; ++b) {
        consider({a, b});
        for (int c = b + 1; c < k; ++c) consider({a, b, c});
      }
    }
    return sign_ * best;
  }
}

template <typename E>
Morphological_projection Morphological_projector<E>::project(const Vector3& x) const {
  Morphological_projection r;
  Vector3 seeds[Morphological_projection::max_modes];
  const int n = closest_.empty() ? global_seeds(x, seeds, params_.number_of_seeds) : 0;
  Fit f;
  fit(x, seeds, n, f);
  r.projections = 1;
  if (f.best < 0) {
    r.point = x;
    return r;
  }
  r.point = step(x, f);
  r.center = f.modes[f.best].center;
  r.normal = result_normal(r.point, f.modes[f.best]);
  r.number_of_modes = f.n;
  r.modes = f.modes;
  to_original_indices(r);
  r.status = Morphological_projection_status::converged;
  return r;
}

template <typename E>
Morphological_projection Morphological_projector<E>::project_converged(const Vector3& x0) const {
  Morphological_projection r;
  Vector3 seeds[Morphological_projection::max_modes];
  int n_seeds = closest_.empty() ? global_seeds(x0, seeds, params_.number_of_seeds) : 0;
  Vector3 x = x0;
  Fit f;
  bool converged = false;
  int restarts = 0;
  for (int it = 0; it < params_.max_iterations; ++it) {
    fit(x, seeds, n_seeds, f);
    ++r.projections;
    if (f.best < 0) {
      r.point = x;
      r.status = Morphological_projection_status::undefined;
      return r;
    }
    const Vector3 next = step(x, f);
    const double moved = (next - x).norm();
    x = next;
    // Warm start: the next fit starts from this one's modes.
    n_seeds = f.n;
    for (int j = 0; j < f.n; ++j) seeds[j] = f.modes[j].center;
    if (moved < tol_ && !closest_.empty()) {
      converged = true;  // the exact fit is global already
      break;
    }
    if (moved < tol_) {
      // A fresh global search must not find an element reaching closer than the fitted one; otherwise
      // the warm start lost the global minimiser (Eq. 11): restart from fresh seeds (once).
      Vector3 arg;
      const double v = coarse_minimum(x, &arg);
      if (restarts == 0 && v < f.modes[f.best].value - 0.25 * sigma_) {
        ++restarts;
        n_seeds = global_seeds(x, seeds, params_.number_of_seeds);
        continue;
      }
      converged = true;
      break;
    }
  }
  r.point = x;
  if (!converged) {
    r.status = Morphological_projection_status::not_converged;
    return r;
  }
  // Polish. x must end on the boundary of the union of the elements placed on the surface: on the element
  // of lowest value among the modes, inside no other. Each round moves the modes' centres to the surface's
  // minimisers of B_c(x) (refine_center), projects x onto the lowest element (Newton steps, alternating at a
  // crease), then looks for a region of the surface no mode represents whose element may still contain x
  // (a mode the seeds missed): if its refined centre does contain x it joins the modes.
  const bool snap = params_.snap_to_surface && surface_ != nullptr;
  const double inside_tolerance = 1e-3 * spacing_ + tol_;
  // How much the best sample of a region may exceed the region's minimum: second order for a ball, first
  // order for elements touching the surface with a vertex or an edge.
  const double sample_margin = E::is_euclidean_ball ? 2 * spacing_ * spacing_ / element_.scale()
                                                    : element_.max_gradient_norm() * spacing_;
  // The last unrepresented region whose refined element did not contain x: its sample, x then and the value
  // reached. Elements other than the ball do not refine that region again (9 PSS projections, found again
  // in most rounds) while it still cannot contain x: B_c(x) moves by at most L |dx| with x (L the bound of
  // |grad B|), so its refinement cannot reach below that value minus L |x - x_then|. The ball keeps its
  // rounds (its output is tuned).
  constexpr bool skip_rejected_regions = !E::is_euclidean_ball;
  const double lipschitz = element_.max_gradient_norm();
  struct Rejected_region {
    std::size_t sample = 0;
    Vector3 x = Vector3::Zero();
    double value = 0;
    bool known = false;
  } rejected;
  std::array<double, Morphological_projection::max_modes> face_tolerances;
  face_tolerances.fill(internal::support_face_tolerance);
  bool clean = false;
  auto nearest_to_x = std::size_t(-1);  // x's nearest sample when the last round found it, else -1
  for (int round = 0; round < 6 && !clean; ++round) {
    if (snap)
      for (int j = 0; j < f.n; ++j) refine_center(x, f.modes[j], round > 0, face_tolerances[std::size_t(j)]);
    const Vector3 before = x;
    double vb = std::numeric_limits<double>::infinity();
    for (int it = 0; it < 16; ++it) {
      int best = 0;
      vb = std::numeric_limits<double>::infinity();
      for (int j = 0; j < f.n; ++j) {
        const double v = element_.value_at(f.modes[j].center, x);
        if (v < vb) vb = v, best = j;
      }
      f.best = best;
      const Morphological_mode& m = f.modes[best];
      if constexpr (internal::Has_support_faces<E>::value) {
        // The gradient is one face's normal: at an edge contact its steps leave x on that face, inside the
        // envelope, and each round only halves the gap. The envelope's point is c + b with b the point of
        // the touching edge (face) nearest x - c, taken within one input spacing of x: on a sharp input
        // edge the centre's normal is any of its cone, x on the element's face is on the envelope already,
        // and moving it farther to the edge would leave a band of the result bare.
        Vector3 directions[2], nf;
        const int k = snap ? support_face(m.center, m.normal, internal::contact_face_tolerance, directions, nf) : 0;
        if (k > 0) {
          Vector3 b = element_.support_point_at(m.center, nf);
          for (int i = 0; i < k; ++i) b += (x - m.center - b).dot(directions[i]) * directions[i];
          const Vector3 y = m.center + b;
          const double moved2 = (y - x).squaredNorm();
          if (std::abs(element_.value_at(m.center, y)) < tol_ && moved2 > tol_ * tol_ && moved2 < spacing_ * spacing_) {
            x = y;
            continue;
          }
        }
      }
      if (std::abs(vb) < tol_) break;
      const Vector3 g = element_.gradient_at(m.center, x);
      const double gn = g.norm();
      if (!(gn > 0)) break;
      x -= (vb / gn) * (g / gn);
    }
    std::size_t arg = 0;
    Morphological_mode extra;
    double extra_face_tolerance = internal::support_face_tolerance;
    bool add = false;
    if (unrepresented_minimum(x, f, sample_margin, arg, &nearest_to_x) < sample_margin &&
        !(skip_rejected_regions && snap && rejected.known &&
          (points_[arg] - points_[rejected.sample]).squaredNorm() < sigma_ * sigma_ &&
          rejected.value - lipschitz * (x - rejected.x).norm() >= -inside_tolerance)) {
      extra.center = points_[arg];
      extra.normal = normals_[arg];
      extra.best_sample = arg;
      extra.value = element_.value_at(extra.center, x);
      if (snap) refine_center(x, extra, false, extra_face_tolerance);
      add = extra.value < -inside_tolerance;
      if (!add) rejected = {arg, x, extra.value, true};
    }
    if (!add) {
      clean = (x - before).norm() < tol_ + 1e-3 * spacing_ && std::abs(vb) < inside_tolerance;
      continue;
    }
    if (f.n < Morphological_projection::max_modes) {
      face_tolerances[std::size_t(f.n)] = extra_face_tolerance;
      f.modes[f.n++] = extra;
    } else {
      // Replace the mode farthest from x under the element distance.
      int worst = 0;
      for (int j = 1; j < f.n; ++j)
        if (element_.value_at(f.modes[j].center, x) > element_.value_at(f.modes[worst].center, x)) worst = j;
      f.modes[worst] = extra;
      face_tolerances[std::size_t(worst)] = extra_face_tolerance;
    }
  }
  r.point = x;
  for (int j = 0; j < f.n; ++j) f.modes[j].value = element_.value_at(f.modes[j].center, x);
  const Morphological_mode& m = f.modes[f.best];
  r.center = m.center;
  r.number_of_modes = f.n;
  r.modes = f.modes;
  to_original_indices(r);
  r.normal = result_normal(x, m);
  // The result must lie on the requested crust: outside the shape for a dilation, inside for an erosion.
  if (!clean)
    r.status = Morphological_projection_status::not_converged;
  else if (behind_nearest_sample(x, nearest_to_x))
    r.status = Morphological_projection_status::wrong_side;
  else
    r.status = Morphological_projection_status::converged;
  return r;
}

}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGICAL_PROJECTION_IMPL_H
