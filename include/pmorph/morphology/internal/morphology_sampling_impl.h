// pmorph internal: implementation of sample_morphology (the library's models are compiled in src/lib).
#ifndef PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_SAMPLING_IMPL_H
#define PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_SAMPLING_IMPL_H

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/internal/spatial_order.h>
#include <pmorph/internal/sub_progress.h>
#include <pmorph/morphology/internal/poisson_disk.h>
#include <pmorph/morphology/internal/projected_start.h>

#include <CGAL/tags.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pmorph {
namespace internal {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace internal

template <typename Element>
Morphology_report sample_morphology(const Point_set_surface& surface, const Element& element, Morphology_side side,
                                    const Morphology_sampling_parameters& parameters, Oriented_point_cloud& output,
                                    std::vector<Vector3>* centers) {
  using Clock = std::chrono::steady_clock;
  Morphology_report report;
  output = Oriented_point_cloud();
  if (centers) centers->clear();
  // 0 means automatic; a negative or NaN spacing is a mistake, not a request for the default.
  if (!(parameters.spacing >= 0) || !std::isfinite(parameters.spacing))
    throw Parameter_error("spacing: must be positive and finite, or 0 for automatic (got " +
                          std::to_string(parameters.spacing) + ")");
  const auto setup_start = Clock::now();
  Morphological_projection_parameters projection = parameters.projection;
  projection.parallel = parameters.parallel && projection.parallel;
  const Morphological_projector<Element> projector(surface, element, side, projection);
  report.setup_seconds = std::chrono::duration<double>(Clock::now() - setup_start).count();
  auto seconds_since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  const double h = parameters.spacing > 0
                       ? parameters.spacing
                       : std::min(projector.mean_sample_spacing() / 2, element.scale() / 2);
  if (!(h > 0) || !std::isfinite(h))
    throw Parameter_error("spacing: must be positive and finite (got " + std::to_string(parameters.spacing) + ")");
  report.spacing = h;
  const Oriented_point_cloud& samples = surface.samples();
  const Morphology_output_estimate estimate =
      morphology_output_estimate(samples, projector.mean_sample_spacing(), h, side, element.bounding_radius());
  check_morphology_budget(estimate, h, parameters.max_points);

  // The rings' tests against the points accepted so far run in parallel (the grid is read only then), each
  // in its own slot; the insertions follow in order: the same choices as one sequential pass.
  // Polled as the projections are (every chunk, at most every 20 ms), reporting `fraction`.
  auto run = [&](std::size_t n, double fraction, auto&& body) {
    Progress_callback callback;
    if (parameters.callback) callback = [&](double) { return parameters.callback(fraction); };
    return parameters.parallel ? internal::chunked_for<CGAL::Parallel_tag>(n, body, callback, 256)
                               : internal::chunked_for<CGAL::Sequential_tag>(n, body, callback, 256);
  };
  std::vector<internal::Projected_start> results;
  // Projects every start point with P^inf into its own slot (deterministic whatever the threads).
  auto project_all = [&](const std::vector<Vector3>& starts, double p0, double p1) {
    Progress_callback callback;
    if (parameters.callback)
      callback = [&](double f) { return parameters.callback(p0 + (p1 - p0) * f); };
    // Every slot is overwritten below; they are made chunk by chunk, polled, because filling ~10^6 fresh
    // slots at once (page faults) was the longest pause without a poll (147 ms CPU, dilate at 10^6).
    results.clear();
    results.reserve(starts.size());
    for (std::size_t b = 0; b < starts.size(); b += std::size_t(1) << 14) {
      if (callback && !callback(0.0)) return false;
      results.resize(std::min(starts.size(), b + (std::size_t(1) << 14)));
    }
    const auto t0 = Clock::now();
    // Processed along a space-filling curve, each result written to its start's slot (the output does not
    // depend on the order): the starts come in the input's order, random for a Poisson-disk sampling of a
    // mesh, and the projection's nearest-sample and surface queries run several times faster on a coherent
    // batch (benchmark/README.md, end to end).
    std::vector<std::size_t> order;  // its sort polls too (~100 ms at 10^6 starts), reporting p0
    if (!internal::spatial_order(starts, h, internal::sub_progress(callback, 0.0, 0.0), order)) return false;
    auto body = [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k)
        results[order[k]] = internal::Projected_start(projector.project_converged(starts[order[k]]));
    };
    const bool ok = parameters.parallel ? internal::chunked_for<CGAL::Parallel_tag>(starts.size(), body, callback, 64)
                                        : internal::chunked_for<CGAL::Sequential_tag>(starts.size(), body, callback, 64);
    report.projection_seconds += seconds_since(t0);
    report.number_of_candidates += starts.size();
    for (const internal::Projected_start& r : results) {
      report.number_of_projections += std::size_t(r.projections);
      if (r.status == Morphological_projection_status::not_converged) ++report.not_converged;
      if (r.status == Morphological_projection_status::wrong_side) ++report.wrong_side;
      if (r.status == Morphological_projection_status::undefined) ++report.undefined;
    }
    return ok;
  };

  internal::Poisson_disk_grid accepted(h);
  // Room for the expected output (1.3-1.7x the actual in the benchmarks; pages not written are not
  // faulted in): growing by push_back copied every point several times into fresh pages.
  const auto expected_points = std::size_t(estimate.points);
  output.reserve(expected_points);
  if (centers) centers->reserve(expected_points);
  accepted.reserve(expected_points);
  std::vector<std::size_t> front;
  // The serial selections poll every 16384 points (~2 ms), reporting `fraction`; false: cancelled.
  constexpr std::size_t between_polls = std::size_t(1) << 14;
  auto poll = [&](std::size_t i, double fraction) {
    return i % between_polls != 0 || !parameters.callback || parameters.callback(fraction);
  };
  // (Sequential: most results are accepted, so a parallel coverage test first would only repeat the grid's.)
  auto accept_results = [&](double fraction) {
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (!poll(i + 1, fraction)) return false;
      const internal::Projected_start& r = results[i];
      if (r.status != Morphological_projection_status::converged || !accepted.try_insert(r.point)) continue;
      front.push_back(output.size());
      output.push_back(r.point, r.normal);
      if (centers) centers->push_back(r.center);
    }
    report.selection_seconds += seconds_since(t0);
    return true;
  };
  auto finish_rate = [&]() {
    report.projections_per_second =
        report.projection_seconds > 0 ? double(report.number_of_projections) / report.projection_seconds : 0;
  };
  auto cancelled = [&]() {
    output = Oriented_point_cloud();
    if (centers) centers->clear();
    report.status = Morphology_status::cancelled;
    report.message = "cancelled by the callback";
    finish_rate();
    return report;
  };

  if (!poll(0, 0.0)) return cancelled();  // the projector's set-up is behind us
  // 1. The input samples, thinned to the spacing, offset by the element's support point along their normal.
  {
    const auto t0 = Clock::now();
    internal::Poisson_disk_grid thinning(h);
    std::vector<Vector3> starts;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (!poll(i + 1, 0.0)) return cancelled();
      if (thinning.try_insert(samples.points[i])) starts.push_back(projector.offset_seed(i));
    }
    report.selection_seconds += seconds_since(t0);
    if (!project_all(starts, 0.0, 0.5) || !accept_results(0.5)) return cancelled();
  }

  // 2. Grow over what the offsets missed: rings of six candidates around every newly accepted point.
  const double ring = 1.5 * h;
  const double two_pi = 2 * std::acos(-1.0);
  const int max_rounds = 100000;
  std::vector<Vector3> ring_points;
  std::vector<unsigned char> ring_free;
  std::vector<Vector3> starts;  // kept across the rounds, as the rings' buffers are: no regrowth each round
  while (!front.empty() && report.rounds < max_rounds) {
    ++report.rounds;
    const auto t0 = Clock::now();
    // The ring points and their test against the accepted points in parallel; then, in order, the uncovered
    // ones thinned among themselves (most ring points are covered).
    const double done = 1 - std::pow(0.8, report.rounds - 1), next = 1 - std::pow(0.8, report.rounds);
    ring_points.resize(6 * front.size());
    ring_free.assign(6 * front.size(), 0);
    const bool tested = run(front.size(), 0.5 + 0.5 * done, [&](std::size_t b, std::size_t e) {
      for (std::size_t f = b; f < e; ++f) {
        const std::size_t a = front[f];
        const Vector3& p = output.points[a];
        const Vector3& n = output.normals[a];
        const Vector3 t1 = (std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY()).cross(n).normalized();
        const Vector3 t2 = n.cross(t1);
        const double phase =
            double(internal::splitmix64(parameters.random_seed ^ (std::uint64_t(a) * 0x9E3779B97F4A7C15ull)) >> 11) *
            (1.0 / 9007199254740992.0) * (two_pi / 6);
        for (std::size_t k = 0; k < 6; ++k) {
          const double t = phase + double(k) * two_pi / 6;
          const Vector3 y = p + ring * (std::cos(t) * t1 + std::sin(t) * t2);
          ring_points[6 * f + k] = y;
          ring_free[6 * f + k] = accepted.is_covered(y) ? 0 : 1;
        }
      }
    });
    if (!tested) return cancelled();
    internal::Poisson_disk_grid proposed(0.75 * h);
    starts.clear();
    for (std::size_t j = 0; j < ring_points.size(); ++j) {
      if (!poll(j + 1, 0.5 + 0.5 * done)) return cancelled();
      if (ring_free[j] && proposed.try_insert(ring_points[j])) starts.push_back(ring_points[j]);
    }
    front.clear();
    report.selection_seconds += seconds_since(t0);
    if (starts.empty()) break;
    if (!project_all(starts, 0.5 + 0.5 * done, 0.5 + 0.5 * next) || !accept_results(0.5 + 0.5 * next))
      return cancelled();
  }
  if (parameters.callback && !parameters.callback(1.0)) return cancelled();

  report.number_of_points = output.size();
  finish_rate();
  if (output.empty()) {
    report.status = Morphology_status::empty_result;
    report.message = side == Morphology_side::erosion
                         ? "the erosion is empty: the element does not fit anywhere inside the shape"
                         : "the dilation produced no point (no projection converged)";
  }
  return report;
}

}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_INTERNAL_MORPHOLOGY_SAMPLING_IMPL_H
