#include "collide_variants.h"
#include "tldi_workspace.h"

#include <pmorph/collision/collide.h>
#include <pmorph/internal/sub_progress.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

namespace pmorph {

namespace {

using internal::Compression_variant;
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

/// The surface estimates of one layer, each compressed by rho: the layer's centre (the paper's test) and,
/// with `stack_surfaces`, the span from the centre of its front cylinder group to the centre of its back
/// group (Sec. 4.2's maximal balls from the entry and from the exit), its ends compressed by rho about
/// themselves. A stacked layer is what a grazing ray through a silhouette fold or a thin part makes: it
/// enters the surface near the front of the stack and leaves it near the back, with the solid in between,
/// so an estimate of the other cloud anywhere in that span is an interpenetration (the two ends alone miss
/// a thin sliver of one model inside the other: the benchmark's remaining false negatives). Where all of
/// a layer's cylinders overlap, the span shrinks to the compressed centre. `hull` spans the estimates and
/// orders the layers.
struct Surfaces {
  Interval part[2];
  int count = 1;
  Interval hull;
};

Surfaces surfaces(const Peeled_layer& layer, double rho, bool stack_surfaces) {
  Surfaces s;
  s.part[0] = compress(layer, rho);
  s.hull = s.part[0];
  if (stack_surfaces) {
    const double front = 0.5 * (layer.near_depth + layer.front_far), front_half = 0.5 * (layer.front_far - layer.near_depth);
    const double back = 0.5 * (layer.back_near + layer.far_depth), back_half = 0.5 * (layer.far_depth - layer.back_near);
    // min / max: the blended group centres are ordered front to back in practice, not by construction.
    s.part[1] = Interval{std::min(front - rho * front_half, back - rho * back_half),
                         std::max(front + rho * front_half, back + rho * back_half)};
    s.count = 2;
    s.hull.near_depth = std::min(s.hull.near_depth, s.part[1].near_depth);
    s.hull.far_depth = std::max(s.hull.far_depth, s.part[1].far_depth);
  }
  return s;
}

bool overlap(const Surfaces& a, const Surfaces& b) {
  for (int x = 0; x < a.count; ++x)
    for (int y = 0; y < b.count; ++y)
      if (overlap(a.part[x], b.part[y])) return true;
  return false;
}

/// Smallest gap between the estimates of two layers that do not overlap.
double gap(const Surfaces& a, const Surfaces& b) {
  double best = std::numeric_limits<double>::infinity();
  for (int x = 0; x < a.count; ++x)
    for (int y = 0; y < b.count; ++y) best = std::min(best, gap(a.part[x], b.part[y]));
  return best;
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
  source.normals = cloud.normals.empty() ? nullptr : &cloud.normals;
  source.transform = cloud.transform.data();
  return source;
}

/// What one tile contributes to a result (reduced in tile order: deterministic).
struct Tile_result {
  std::vector<std::uint32_t> colliding;
  double distance = std::numeric_limits<double>::infinity();
  std::uint64_t labels = 0;
  std::size_t shared = 0, early = 0, layers_a = 0, layers_b = 0, built_a = 0, built_b = 0;
};

/// `a` is rasterized by the call, unless it is null and `fixed_a` holds its tiles from an earlier call.
std::vector<Collision_result> collide_parts(const Splat_cloud* a, const internal::Fixed_splat_cloud* fixed_a,
                                           const std::vector<const Splat_cloud*>& parts, bool labelled,
                                           const Camera& camera, const Collision_options& options,
                                           const std::vector<Compression_variant>& variants) {
  const Camera_view view(camera);
  if (fixed_a && (fixed_a->width != camera.width || fixed_a->height != camera.height))
    throw Parameter_error("camera: not the one the fixed cloud was rasterized with");
  for (const Compression_variant& v : variants)
    if (const double rho = v.compression_factor; !(rho >= 0) || !std::isfinite(rho)) throw Parameter_error("compression_factor: must be finite and >= 0");
  if (labelled && parts.size() > 64) throw Parameter_error("collide_many: at most 64 small clouds per pass");
  if (a) a->validate("cloud A");
  std::vector<internal::Splat_source> b_sources;
  std::vector<std::uint64_t> part_base{0};
  for (std::size_t k = 0; k < parts.size(); ++k) {
    parts[k]->validate(labelled ? "small cloud " + std::to_string(k) : std::string("cloud B"));
    b_sources.push_back(source_of(*parts[k]));
    part_base.push_back(part_base.back() + parts[k]->points.size());
  }
  const internal::Fragment_labels labels{part_base.data(), labelled ? parts.size() : 0};
  Tldi_workspace local_workspace;
  internal::Tldi_workspace_impl& ws = (options.workspace ? *options.workspace : local_workspace).impl();

  // Both clouds projected and counted per tile; only the tiles both touch are binned (the early rejection
  // of whole screen regions: elsewhere no pixel can see both clouds, so no fragment is ever made there).
  // Progress: projections 0-30 % (A then B), binnings 30-40 %, the query 40-100 %.
  const Progress_callback& callback = options.callback;
  auto cancelled = [] { return Operation_cancelled("collide: cancelled"); };
  if (callback && !callback(0.0)) throw cancelled();
  const double a_share = a ? 0.5 : 0.0;  // of each pass: a fixed A is not rasterized again
  const auto build_start = std::chrono::steady_clock::now();
  internal::Splat_tiles& fb = ws.b;
  if (a && !ws.a.project(view, {source_of(*a)}, options.parallel, internal::sub_progress(callback, 0.0, 0.3 * a_share)))
    throw cancelled();
  const internal::Splat_tiles& fa = a ? ws.a : fixed_a->tiles;
  if (!fb.project(view, b_sources, options.parallel, internal::sub_progress(callback, 0.3 * a_share, 0.3)))
    throw cancelled();
  const std::size_t tile_count = fa.tile_count();
  ws.active.assign(tile_count, 0);
  std::vector<std::uint32_t> shared_tiles;
  for (std::size_t t = 0; t < tile_count; ++t)
    if (fa.tile_touches(t) && fb.tile_touches(t)) {
      ws.active[t] = 1;
      shared_tiles.push_back(std::uint32_t(t));
    }
  if (a && !ws.a.bin(&ws.active, options.parallel, internal::sub_progress(callback, 0.3, 0.3 + 0.1 * a_share)))
    throw cancelled();
  if (!fb.bin(&ws.active, options.parallel, internal::sub_progress(callback, 0.3 + 0.1 * a_share, 0.4)))
    throw cancelled();
  const double build_ms = milliseconds_since(build_start);
  const int w = camera.width;

  // One sweep answers every variant: each shared tile's fragment lists and each pixel's layers are made
  // once and compared under every (compression factor, solid) variant still undecided (a variant is
  // settled once it found a collision and not every pixel is wanted). For a single variant this is the
  // plain query.
  const std::size_t variant_count = variants.size();
  bool peel_once = options.early_rejection;
  for (const Compression_variant& v : variants) peel_once = peel_once || v.solid;
  std::vector<std::vector<Tile_result>> tile_results(variant_count, std::vector<Tile_result>(shared_tiles.size()));
  const auto found = std::make_unique<std::atomic<bool>[]>(variant_count);
  for (std::size_t v = 0; v < variant_count; ++v) found[v] = false;
  std::atomic<std::size_t> settled{0};
  auto all_settled = [&] { return !options.all_colliding_pixels && settled.load(std::memory_order_relaxed) == variant_count; };
  const auto query_start = std::chrono::steady_clock::now();

  // Two sorted, internally disjoint interval lists: advance the one ending first; adjacent pairs in depth
  // order are all compared, so the smallest gap is found too.
  auto merge = [&](double rho, bool stack_surfaces, auto&& next_a, auto&& next_b, bool& hit, std::uint64_t& hit_labels, double& best) {
    Peeled_layer la, lb;
    bool has_a = next_a(la), has_b = next_b(lb);
    while (has_a && has_b) {
      const Surfaces ia = surfaces(la, rho, stack_surfaces), ib = surfaces(lb, rho, stack_surfaces);
      if (overlap(ia, ib)) {
        hit = true;
        if (!labelled) return;
        hit_labels |= lb.labels;
      } else {
        best = std::min(best, gap(ia, ib));
      }
      if (ia.hull.far_depth <= ib.hull.far_depth)
        has_a = next_a(la);
      else
        has_b = next_b(lb);
    }
  };
  auto peel_all = [](const internal::Tile_fragments& f, int i, int j, internal::Fragment_labels l,
                     std::vector<Peeled_layer>& out) {
    out.clear();
    Layer_peeler peeler(f.begin(i, j), f.end(i, j), l);
    Peeled_layer layer;
    while (peeler.next(layer)) out.push_back(layer);
  };
  // One variant at one pixel whose layers are in s.layers_a / s.layers_b when `peel_once`.
  auto query_variant = [&](internal::Tile_scratch& s, const internal::Tile_fragments& ta,
                           const internal::Tile_fragments& tb, int i, int j, double factor, std::size_t v,
                           Tile_result& tr) {
    const double rho = variants[v].compression_factor;
    const bool solid = variants[v].solid;
    const bool stack_surfaces = variants[v].stack_surfaces;
    ++tr.shared;
    double best = std::numeric_limits<double>::infinity();
    bool hit = false;
    std::uint64_t hit_labels = 0;
    std::size_t na = 0, nb = 0;
    bool decided = false;
    if (peel_once) {
      // Sec. 6.2: the front layer of each cloud against the back layer of the other. The back layer is
      // the last one peeled front to back, so the early answer is the full test's answer; the layers stay
      // in `layers_a/layers_b` and are reused when the test does not decide ("already computed layers").
      const std::vector<Peeled_layer>& layers_a = s.layers_a;
      const std::vector<Peeled_layer>& layers_b = s.layers_b;
      na = layers_a.size();
      nb = layers_b.size();
      const Surfaces ia = surfaces(layers_a.front(), rho, stack_surfaces);
      const Surfaces ib = surfaces(layers_b.front(), rho, stack_surfaces);
      const Surfaces ia_back = surfaces(layers_a.back(), rho, stack_surfaces);
      const Surfaces ib_back = surfaces(layers_b.back(), rho, stack_surfaces);
      if (solid && !labelled && (inside(layers_b, layers_a, rho) || inside(layers_a, layers_b, rho))) {
        hit = decided = true;
      } else if (options.early_rejection) {
        if (!labelled && (overlap(ia, ib_back) || overlap(ib, ia_back))) {
          hit = decided = true;
        } else if (ia.hull.near_depth > ib_back.hull.far_depth) {  // all of A behind all of B here
          best = gap(ia, ib_back);
          decided = true;
        } else if (ib.hull.near_depth > ia_back.hull.far_depth) {
          best = gap(ib, ia_back);
          decided = true;
        }
      }
      if (decided && options.early_rejection) ++tr.early;
      if (!decided) {
        std::size_t ka = 0, kb = 0;
        merge(
            rho, stack_surfaces, [&](Peeled_layer& l) { return ka < layers_a.size() ? (l = layers_a[ka++], true) : false; },
            [&](Peeled_layer& l) { return kb < layers_b.size() ? (l = layers_b[kb++], true) : false; }, hit,
            hit_labels, best);
      }
    } else {
      // Layers of both clouds on demand, merged in depth order: each layer of B meets only the layers of
      // A it lies between, and the pixel stops at its first overlap.
      Layer_peeler pa(ta.begin(i, j), ta.end(i, j)), pb(tb.begin(i, j), tb.end(i, j), labels);
      merge(
          rho, stack_surfaces, [&](Peeled_layer& l) { return pa.next(l) ? (++na, true) : false; },
          [&](Peeled_layer& l) { return pb.next(l) ? (++nb, true) : false; }, hit, hit_labels, best);
    }
    na = std::min<std::size_t>(na, UINT16_MAX);
    nb = std::min<std::size_t>(nb, UINT16_MAX);
    tr.layers_a = std::max(tr.layers_a, na);
    tr.layers_b = std::max(tr.layers_b, nb);
    tr.built_a += na;
    tr.built_b += nb;
    tr.labels |= hit_labels;
    tr.distance = std::min(tr.distance, double(float(best * factor)));
    if (hit) {
      tr.colliding.push_back(std::uint32_t(std::size_t(j) * w + i));
      if (!found[v].exchange(true, std::memory_order_relaxed)) settled.fetch_add(1, std::memory_order_relaxed);
    }
  };
  auto query_tiles = [&](std::size_t begin, std::size_t end) {
    internal::Tile_scratch& scratch = ws.local();
    for (std::size_t k = begin; k < end; ++k) {
      for (std::size_t v = 0; v < variant_count; ++v) tile_results[v][k] = Tile_result();
      if (all_settled()) continue;
      if (a) fa.fragments(shared_tiles[k], scratch.a);
      const internal::Tile_fragments& ta = a ? scratch.a : fixed_a->fragments[shared_tiles[k]];
      const internal::Tile_fragments& tb = scratch.b;
      fb.fragments(shared_tiles[k], scratch.b);
      for (int j = ta.y0; j < ta.y1 && !all_settled(); ++j)
        for (int i = ta.x0; i < ta.x1 && !all_settled(); ++i) {
          if (ta.empty(i, j) || tb.empty(i, j)) continue;
          if (peel_once) {
            peel_all(ta, i, j, {}, scratch.layers_a);
            peel_all(tb, i, j, labels, scratch.layers_b);
          }
          const double factor = view.ray_length_factor(i, j);
          for (std::size_t v = 0; v < variant_count; ++v)
            if (options.all_colliding_pixels || !found[v].load(std::memory_order_relaxed))
              query_variant(scratch, ta, tb, i, j, factor, v, tile_results[v][k]);
        }
    }
  };
  const Progress_callback query_progress = internal::sub_progress(callback, 0.4, 1.0);
  if (!(options.parallel
            ? internal::chunked_for<CGAL::Parallel_if_available_tag>(shared_tiles.size(), query_tiles, query_progress, 1)
            : internal::chunked_for<CGAL::Sequential_tag>(shared_tiles.size(), query_tiles, query_progress, 1)))
    throw cancelled();
  const double query_ms = milliseconds_since(query_start);

  std::vector<Collision_result> results;
  for (std::size_t v = 0; v < variant_count; ++v) {
    Collision_result result;
    result.build_ms = build_ms;
    result.query_ms = query_ms;
    result.points_drawn_a = fa.points_drawn();
    result.points_drawn_b = fb.points_drawn();
    double distance = std::numeric_limits<double>::infinity();
    std::uint64_t colliding_labels = 0;
    for (const Tile_result& tr : tile_results[v]) {
      result.shared_pixels += tr.shared;
      result.early_decided_pixels += tr.early;
      result.colliding_pixels.insert(result.colliding_pixels.end(), tr.colliding.begin(), tr.colliding.end());
      colliding_labels |= tr.labels;
      distance = std::min(distance, tr.distance);
      result.layers_a = std::max(result.layers_a, tr.layers_a);
      result.layers_b = std::max(result.layers_b, tr.layers_b);
      result.layers_built_a += tr.built_a;
      result.layers_built_b += tr.built_b;
    }
    std::sort(result.colliding_pixels.begin(), result.colliding_pixels.end());
    result.collides = !result.colliding_pixels.empty();
    if (result.collides)
      result.distance = 0.0;
    else if (result.shared_pixels > 0 && std::isfinite(distance))
      result.distance = distance;
    if (labelled)
      for (std::size_t k = 0; k < parts.size(); ++k) result.colliding_parts.push_back((colliding_labels >> k) & 1);
    result.peak_bytes = ws.memory_bytes();
    for (const Tile_result& tr : tile_results[v]) result.peak_bytes += tr.colliding.capacity() * sizeof(std::uint32_t);
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace

Collision_result collide(const Splat_cloud& a, const Splat_cloud& b, const Camera& camera,
                         const Collision_options& options) {
  return collide_parts(&a, nullptr, {&b}, false, camera, options, {{options.compression_factor, options.solid, options.stack_surfaces}}).front();
}

std::vector<Collision_result> collide_for_each_compression(const Splat_cloud& a, const Splat_cloud& b,
                                                           const Camera& camera, const std::vector<double>& factors,
                                                           const Collision_options& options) {
  std::vector<Compression_variant> variants;
  variants.reserve(factors.size());
  for (double rho : factors) variants.push_back({rho, options.solid, options.stack_surfaces});
  return collide_parts(&a, nullptr, {&b}, false, camera, options, variants);
}

Collision_result collide_many(const Splat_cloud& large, const std::vector<Splat_cloud>& small, const Camera& camera,
                              const Collision_options& options) {
  std::vector<const Splat_cloud*> parts;
  parts.reserve(small.size());
  for (const Splat_cloud& cloud : small) parts.push_back(&cloud);
  return collide_parts(&large, nullptr, parts, true, camera, options, {{options.compression_factor, options.solid, options.stack_surfaces}})
      .front();
}

namespace internal {
std::vector<Collision_result> collide_for_each_variant(const Splat_cloud& a, const Splat_cloud& b, const Camera& camera,
                                                       const std::vector<Compression_variant>& variants,
                                                       const Collision_options& options) {
  return collide_parts(&a, nullptr, {&b}, false, camera, options, variants);
}

Fixed_splat_cloud::Fixed_splat_cloud(const Splat_cloud& cloud, const Camera& camera, bool parallel)
    : width(camera.width), height(camera.height) {
  const Camera_view view(camera);
  cloud.validate("cloud A");
  tiles.project(view, {source_of(cloud)}, parallel);
  tiles.bin(nullptr, parallel);
  fragments.resize(tiles.tile_count());
  auto make = [&](std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t)
      if (tiles.tile_touches(t)) tiles.fragments(t, fragments[t]);
  };
  if (parallel)
    chunked_for<CGAL::Parallel_if_available_tag>(fragments.size(), make, {}, 1);
  else
    chunked_for<CGAL::Sequential_tag>(fragments.size(), make, {}, 1);
}

std::vector<Collision_result> collide_for_each_variant(const Fixed_splat_cloud& a, const Splat_cloud& b,
                                                       const Camera& camera,
                                                       const std::vector<Compression_variant>& variants,
                                                       const Collision_options& options) {
  return collide_parts(nullptr, &a, {&b}, false, camera, options, variants);
}
}  // namespace internal

}  // namespace pmorph
