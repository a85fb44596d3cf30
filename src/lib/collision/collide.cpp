#include "layer_peeling.h"

#include <pmorph/collision/collide.h>
#include <pmorph/internal/parallel.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

namespace pmorph {

namespace {

using internal::Layer_peeler;
using internal::Peeled_layer;

struct Interval {
  double near_depth, far_depth;
};

/// Sec. 6.1: the layer's thickness compressed by rho about its centre (the surface estimate).
Interval compress(const Peeled_layer& layer, double rho) {
  const double centre = 0.5 * (layer.near_depth + layer.far_depth);
  const double half = 0.5 * (layer.far_depth - layer.near_depth) * rho;
  return Interval{centre - half, centre + half};
}

bool overlap(const Interval& a, const Interval& b) {
  return a.near_depth <= b.far_depth && b.near_depth <= a.far_depth;
}

double gap(const Interval& a, const Interval& b) {
  return a.far_depth < b.near_depth ? b.near_depth - a.far_depth : a.near_depth - b.far_depth;
}

/// pmorph's addition for closed clouds (`solid`): some layer of `inner` lies strictly inside a span
/// [entry, exit] of `outer` (its layers paired front to back). Only used when `outer` has an even number of
/// layers at the pixel, i.e. the ray provably enters and leaves it; grazing rays give no answer.
bool inside(const std::vector<Peeled_layer>& inner, const std::vector<Peeled_layer>& outer, double rho) {
  if (outer.size() % 2 != 0) return false;
  for (const Peeled_layer& layer : inner) {
    const Interval l = compress(layer, rho);
    for (std::size_t k = 0; k + 1 < outer.size(); k += 2)
      if (compress(outer[k], rho).far_depth < l.near_depth && l.far_depth < compress(outer[k + 1], rho).near_depth)
        return true;
  }
  return false;
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

internal::Splat_source source_of(const Splat_cloud& cloud) {
  internal::Splat_source source;
  source.points = &cloud.points;
  source.radii = cloud.radii.empty() ? nullptr : &cloud.radii;
  source.radius = cloud.radius;
  source.transform = cloud.transform.data();
  return source;
}

std::vector<Collision_result> collide_parts(const Splat_cloud& a, const std::vector<const Splat_cloud*>& parts,
                                           bool labelled, const Camera& camera, const Collision_options& options,
                                           const std::vector<double>& rhos) {
  const Camera_view view(camera);
  for (double rho : rhos)
    if (!(rho >= 0) || !std::isfinite(rho)) throw Parameter_error("compression_factor: must be finite and >= 0");
  if (labelled && parts.size() > 64) throw Parameter_error("collide_many: at most 64 small clouds per pass");
  a.validate("cloud A");
  std::vector<internal::Splat_source> b_sources;
  std::vector<std::uint64_t> part_base{0};
  for (std::size_t k = 0; k < parts.size(); ++k) {
    parts[k]->validate(labelled ? "small cloud " + std::to_string(k) : std::string("cloud B"));
    b_sources.push_back(source_of(*parts[k]));
    part_base.push_back(part_base.back() + parts[k]->points.size());
  }
  const internal::Fragment_labels labels{part_base.data(), labelled ? parts.size() : 0};

  const auto build_start = std::chrono::steady_clock::now();
  const internal::Fragment_buffer fa = internal::rasterize_splats(view, {source_of(a)}, options.parallel);
  const internal::Fragment_buffer fb = internal::rasterize_splats(view, b_sources, options.parallel);
  const double build_ms = milliseconds_since(build_start);
  std::vector<Collision_result> results;
  for (double rho : rhos) {
    Collision_result result;
    result.build_ms = build_ms;
    result.points_drawn_a = fa.points_drawn;
    result.points_drawn_b = fb.points_drawn;

    const auto query_start = std::chrono::steady_clock::now();
    const int w = camera.width;
    // Only the pixels both clouds can touch: the intersection of their screen rectangles.
    const int rx0 = std::max(fa.x0, fb.x0), ry0 = std::max(fa.y0, fb.y0);
    const int rx1 = std::min(fa.x1, fb.x1), ry1 = std::min(fa.y1, fb.y1);
    const std::size_t rw = rx1 > rx0 ? std::size_t(rx1 - rx0) : 0;
    const std::size_t pixels = ry1 > ry0 ? rw * std::size_t(ry1 - ry0) : 0;
    auto image_pixel = [&](std::size_t r) { return (ry0 + r / rw) * std::size_t(w) + rx0 + r % rw; };
    // Per-pixel state, each pixel writing only its own slots (deterministic with any schedule).
    std::vector<std::uint8_t> state(pixels, 0);  // bit 0 colliding, bit 1 shared, bit 2 decided early
    std::vector<float> pixel_gap(pixels, std::numeric_limits<float>::infinity());
    std::vector<std::uint16_t> built_a(pixels, 0), built_b(pixels, 0);
    std::vector<std::uint64_t> pixel_labels(labelled ? pixels : 0, 0);
    std::atomic<bool> found{false};

    auto peel_all = [](const internal::Fragment_buffer& f, std::size_t p, internal::Fragment_labels l,
                       std::vector<Peeled_layer>& out) {
      out.clear();
      Layer_peeler peeler(f.begin(p), f.end(p), l);
      Peeled_layer layer;
      while (peeler.next(layer)) out.push_back(layer);
    };
    // Two sorted, internally disjoint interval lists: advance the one ending first; adjacent pairs in depth
    // order are all compared, so the smallest gap is found too.
    auto merge = [&](auto&& next_a, auto&& next_b, std::size_t p, double& best) {
      Peeled_layer la, lb;
      bool has_a = next_a(la), has_b = next_b(lb);
      while (has_a && has_b) {
        const Interval ia = compress(la, rho), ib = compress(lb, rho);
        if (overlap(ia, ib)) {
          state[p] |= 1;
          if (!labelled) return;
          pixel_labels[p] |= lb.labels;
        } else {
          best = std::min(best, gap(ia, ib));
        }
        if (ia.far_depth <= ib.far_depth)
          has_a = next_a(la);
        else
          has_b = next_b(lb);
      }
    };
    auto query = [&](std::size_t begin, std::size_t end) {
      if (!options.all_colliding_pixels && found.load(std::memory_order_relaxed)) return;
      std::vector<Peeled_layer> layers_a, layers_b;
      for (std::size_t p = begin; p < end; ++p) {
        const std::size_t pixel = image_pixel(p);
        if (fa.begin(pixel) == fa.end(pixel) || fb.begin(pixel) == fb.end(pixel)) continue;
        state[p] |= 2;
        const double factor = view.ray_length_factor(int(pixel % w), int(pixel / w));
        double best = std::numeric_limits<double>::infinity();
        if (options.early_rejection || options.solid) {
          // Sec. 6.2: the front layer of each cloud against the back layer of the other. The back layer is
          // the last one peeled front to back, so the early answer is the full test's answer; the layers stay
          // in `layers_a/layers_b` and are reused when the test does not decide ("already computed layers").
          peel_all(fa, pixel, {}, layers_a);
          peel_all(fb, pixel, labels, layers_b);
          built_a[p] = std::uint16_t(std::min<std::size_t>(layers_a.size(), UINT16_MAX));
          built_b[p] = std::uint16_t(std::min<std::size_t>(layers_b.size(), UINT16_MAX));
          const Interval ia = compress(layers_a.front(), rho), ib = compress(layers_b.front(), rho);
          const Interval ia_back = compress(layers_a.back(), rho), ib_back = compress(layers_b.back(), rho);
          bool decided = false;
          if (options.solid && !labelled && (inside(layers_b, layers_a, rho) || inside(layers_a, layers_b, rho))) {
            state[p] |= 1;
            decided = true;
          } else if (options.early_rejection) {
            if (!labelled && (overlap(ia, ib_back) || overlap(ib, ia_back))) {
              state[p] |= 1;
              decided = true;
            } else if (ia.near_depth > ib_back.far_depth) {  // all of A behind all of B here
              best = ia.near_depth - ib_back.far_depth;
              decided = true;
            } else if (ib.near_depth > ia_back.far_depth) {
              best = ib.near_depth - ia_back.far_depth;
              decided = true;
            }
          }
          if (decided) {
            if (options.early_rejection) state[p] |= 4;
            pixel_gap[p] = float(best * factor);
            if (state[p] & 1) found = true;
            continue;
          }
          std::size_t ka = 0, kb = 0;
          merge(
              [&](Peeled_layer& l) { return ka < layers_a.size() ? (l = layers_a[ka++], true) : false; },
              [&](Peeled_layer& l) { return kb < layers_b.size() ? (l = layers_b[kb++], true) : false; }, p, best);
        } else {
          // Layers of both clouds on demand, merged in depth order: each layer of B meets only the layers of
          // A it lies between, and the pixel stops at its first overlap.
          Layer_peeler pa(fa.begin(pixel), fa.end(pixel)), pb(fb.begin(pixel), fb.end(pixel), labels);
          std::uint16_t na = 0, nb = 0;
          merge([&](Peeled_layer& l) { return pa.next(l) ? (++na, true) : false; },
                [&](Peeled_layer& l) { return pb.next(l) ? (++nb, true) : false; }, p, best);
          built_a[p] = na;
          built_b[p] = nb;
        }
        pixel_gap[p] = float(best * factor);
        if (state[p] & 1) found = true;
      }
    };
    if (options.parallel)
      internal::chunked_for<CGAL::Parallel_if_available_tag>(pixels, query, {}, 2048);
    else
      internal::chunked_for<CGAL::Sequential_tag>(pixels, query, {}, 2048);

    double distance = std::numeric_limits<double>::infinity();
    std::uint64_t colliding_labels = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
      if (!(state[p] & 2)) continue;
      ++result.shared_pixels;
      if (state[p] & 4) ++result.early_decided_pixels;
      if (state[p] & 1) result.colliding_pixels.push_back(std::uint32_t(image_pixel(p)));
      if (labelled) colliding_labels |= pixel_labels[p];
      distance = std::min(distance, double(pixel_gap[p]));
      result.layers_a = std::max<std::size_t>(result.layers_a, built_a[p]);
      result.layers_b = std::max<std::size_t>(result.layers_b, built_b[p]);
      result.layers_built_a += built_a[p];
      result.layers_built_b += built_b[p];
    }
    result.collides = !result.colliding_pixels.empty();
    if (result.collides)
      result.distance = 0.0;
    else if (result.shared_pixels > 0 && std::isfinite(distance))
      result.distance = distance;
    if (labelled)
      for (std::size_t k = 0; k < parts.size(); ++k) result.colliding_parts.push_back((colliding_labels >> k) & 1);
    result.query_ms = milliseconds_since(query_start);
    result.peak_bytes = fa.memory_bytes() + fb.memory_bytes() +
                        pixels * (sizeof(std::uint8_t) + sizeof(float) + 2 * sizeof(std::uint16_t)) +
                        pixel_labels.size() * sizeof(std::uint64_t);
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace

Collision_result collide(const Splat_cloud& a, const Splat_cloud& b, const Camera& camera,
                         const Collision_options& options) {
  return collide_parts(a, {&b}, false, camera, options, {options.compression_factor}).front();
}

std::vector<Collision_result> collide_for_each_compression(const Splat_cloud& a, const Splat_cloud& b,
                                                           const Camera& camera, const std::vector<double>& factors,
                                                           const Collision_options& options) {
  return collide_parts(a, {&b}, false, camera, options, factors);
}

Collision_result collide_many(const Splat_cloud& large, const std::vector<Splat_cloud>& small, const Camera& camera,
                              const Collision_options& options) {
  std::vector<const Splat_cloud*> parts;
  for (const Splat_cloud& cloud : small) parts.push_back(&cloud);
  return collide_parts(large, parts, true, camera, options, {options.compression_factor}).front();
}

}  // namespace pmorph
