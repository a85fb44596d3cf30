// Mesh sampling: area-uniform candidates with exact face normals, thinned by weighted sample elimination
// (Yuksel 2015) into a Poisson-disk set; or stratified samples along a space-filling order of the surface.
#include <pmorph/sampling/mesh_sampling.h>

#include <pmorph/internal/neighbor_search.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <tuple>

namespace pmorph {

namespace {

// Working memory of the sampler, for the budget's estimate: per candidate its position (24 bytes), triangle
// (8), weight (8), flag (1), two heap slots (16) and grid entry (point copy, two indices, cell share: ~40);
// per sample the output point and normal (48) and its triangle (8).
constexpr std::size_t bytes_per_candidate = 97;
constexpr std::size_t bytes_per_sample = 56;
// Candidates drawn between two polls of the callback (a few ms).
constexpr std::size_t candidates_between_polls = std::size_t(1) << 16;

/// Uniform double in [0, 1) from 53 random bits: the same on every standard library, unlike
/// std::uniform_real_distribution.
double unit_random(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

/// A binary max-heap over candidates whose keys (weights) can decrease. Candidates are named by their slot in
/// the neighbour grid (cell order), so that the neighbours a removal updates lie together in memory; each
/// entry holds its key and its tie-break (the original index), so a comparison reads no other array (the
/// elimination was bound by those cache misses: 680k samples took 41 CPU-s). The order of the pops is that of
/// the strict total order (weight, then original index), whatever the heap's layout.
class Max_heap {
 public:
  /// Heapifies the weights (in slot order), calling `poll()` every `candidates_between_polls` sift-downs (the
  /// heap of 10^7 candidates takes ~0.3 s).
  template <typename Poll>
  Max_heap(const std::vector<double>& weights, const internal::Neighbor_search& grid, Poll&& poll)
      : heap_(weights.size()), position_(weights.size()) {
    for (std::size_t k = 0; k < heap_.size(); ++k) {
      heap_[k] = {weights[k], std::uint32_t(k), std::uint32_t(grid.index_of_slot(k))};
      position_[k] = std::uint32_t(k);
    }
    for (std::size_t i = heap_.size() / 2; i-- > 0;) {
      if (i % candidates_between_polls == 0) poll();
      sift_down(i);
    }
  }
  std::size_t top() const { return heap_.front().slot; }
  void pop() {
    swap_entries(0, heap_.size() - 1);
    heap_.pop_back();
    if (!heap_.empty()) sift_down(0);
  }
  void decrease(std::size_t slot, double amount) {
    const std::size_t i = position_[slot];
    heap_[i].weight -= amount;
    sift_down(i);
  }

 private:
  struct Entry {
    double weight;
    std::uint32_t slot, index;
  };
  // Ties go to the smaller original index: the order never depends on anything but the data.
  static bool above(const Entry& a, const Entry& b) {
    return a.weight > b.weight || (a.weight == b.weight && a.index < b.index);
  }
  void swap_entries(std::size_t i, std::size_t j) {
    std::swap(heap_[i], heap_[j]);
    position_[heap_[i].slot] = std::uint32_t(i);
    position_[heap_[j].slot] = std::uint32_t(j);
  }
  void sift_down(std::size_t i) {
    for (;;) {
      std::size_t best = i;
      const std::size_t l = 2 * i + 1, r = l + 1;
      if (l < heap_.size() && above(heap_[l], heap_[best])) best = l;
      if (r < heap_.size() && above(heap_[r], heap_[best])) best = r;
      if (best == i) return;
      swap_entries(i, best);
      i = best;
    }
  }
  std::vector<Entry> heap_;
  std::vector<std::uint32_t> position_;
};

/// SplitMix64's finaliser: a well-mixed 64-bit hash, so that stratum i's jitter depends on (seed, i) only and
/// any thread can draw it.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// 21 bits of each coordinate interleaved: the Morton code of a point of the unit cube.
std::uint64_t morton(const Vector3& unit) {
  auto spread = [](double c) {
    std::uint64_t v = static_cast<std::uint64_t>(std::clamp(c, 0.0, 1.0) * double((1u << 21) - 1));
    v = (v | (v << 32)) & 0x1f00000000ffffull;
    v = (v | (v << 16)) & 0x1f0000ff0000ffull;
    v = (v | (v << 8)) & 0x100f00f00f00f00full;
    v = (v | (v << 4)) & 0x10c30c30c30c30c3ull;
    v = (v | (v << 2)) & 0x1249249249249249ull;
    return v;
  };
  return spread(unit.x()) | (spread(unit.y()) << 1) | (spread(unit.z()) << 2);
}

/// The point at fraction f in [0, 1) of the area of triangle (a, b, c) along a continuous space-filling curve
/// that enters at a and leaves at c: the triangle's 4-split into the corner at a, the centre, the corner at
/// b and the corner at c, each of a quarter of the area and entered where the previous one was left, taken
/// recursively. Area-preserving, so a uniform f gives a uniform point; a short interval of f gives a compact
/// patch. 20 levels: sub-triangles of 4^-20 of the area, whose centroid is taken.
Vector3 point_on_curve(Vector3 a, Vector3 b, Vector3 c, double f) {
  for (int level = 0; level < 20; ++level) {
    const Vector3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    f *= 4;
    const int quarter = std::min(3, static_cast<int>(f));
    f -= quarter;
    switch (quarter) {
      case 0: b = ab, c = ca; break;                  // (a, ab, ca): in at a, out at ca
      case 1: a = ca, b = bc, c = ab; break;          // centre (ca, bc, ab): in at ca, out at ab
      case 2: a = ab, c = bc; break;                  // (ab, b, bc): in at ab, out at bc
      default: a = bc, b = ca; break;                 // (bc, ca, c): in at bc, out at c
    }
  }
  return (a + b + c) / 3.0;
}

/// Stratified sampling: n samples, the i-th uniform in the i-th n-th of the area along the triangles in
/// Morton order of their centroids and, inside each, point_on_curve's order. Every index is independent
/// (hash-seeded jitter, binary search in the cumulative areas), hence parallel and deterministic.
template <typename Poll>
void stratified_samples(const Triangle_soup& soup, const std::vector<Vector3>& normals,
                        const std::vector<double>& cumulative, const Vector3& lo, const Vector3& hi, std::size_t n,
                        std::uint64_t seed, const Progress_callback& callback, Poll&& poll, Oriented_point_cloud& cloud,
                        Mesh_sampling_report& r) {
  const std::size_t nt = soup.triangles.size();
  const Vector3 extent = (hi - lo).cwiseMax(Vector3::Constant(1e-300));
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
  keyed.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    if (t % candidates_between_polls == 0 && t > 0) poll(0);
    if (cumulative[t] == (t == 0 ? 0.0 : cumulative[t - 1])) continue;  // zero-area: never sampled
    const auto& tri = soup.triangles[t];
    const Vector3 centroid = (soup.vertices[tri[0]] + soup.vertices[tri[1]] + soup.vertices[tri[2]]) / 3.0;
    keyed.emplace_back(morton((centroid - lo).cwiseQuotient(extent)), t);
  }
  poll(0);
  std::sort(keyed.begin(), keyed.end());  // (code, index): a total order, the same everywhere
  poll(0.1);
  // Cumulative area in that order. A triangle whose area is absorbed by the rounding of the sum gets an empty
  // interval, which upper_bound never returns; the others' intervals are [along[k - 1], along[k]).
  std::vector<double> along(keyed.size());
  double total = 0;
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    const std::size_t t = keyed[k].second;
    total += cumulative[t] - (t == 0 ? 0.0 : cumulative[t - 1]);
    along[k] = total;
  }
  const double stratum = total / double(n);
  cloud.points.resize(n);
  cloud.normals.resize(n);
  r.triangle_of_sample.resize(n);
  Progress_callback part;
  if (callback) part = [&](double f) { return callback(0.1 + 0.9 * f); };
  const bool completed = internal::chunked_for<CGAL::Parallel_if_available_tag>(
      n,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          const double jitter = double(mix(seed ^ mix(i)) >> 11) * 0x1.0p-53;
          // g in [0, total): the first k with along[k] > g has along[k - 1] <= g, a non-empty interval. Rounding
          // can give g = total for the last stratum: the last interval, at its end (f clamped below 1).
          const double g = std::min((double(i) + jitter) * stratum, total);
          const std::size_t k = std::min<std::size_t>(
              static_cast<std::size_t>(std::upper_bound(along.begin(), along.end(), g) - along.begin()),
              along.size() - 1);
          const double start = k == 0 ? 0.0 : along[k - 1];
          const double f = std::clamp((g - start) / (along[k] - start), 0.0, 1.0 - 0x1.0p-53);
          const std::size_t t = keyed[k].second;
          const auto& tri = soup.triangles[t];
          cloud.points[i] = point_on_curve(soup.vertices[tri[0]], soup.vertices[tri[1]], soup.vertices[tri[2]], f);
          cloud.normals[i] = normals[t];
          r.triangle_of_sample[i] = t;
        }
      },
      part, 4096);
  if (!completed) throw Operation_cancelled("mesh sampling cancelled");
}

/// Appends samples on the sharp edges (Mesh_sampling_options::sharp_edge_angle): each edge shared by exactly
/// two non-degenerate triangles whose normals make more than `angle` degrees, cut into pieces of at most h,
/// and its end vertices once each. Edges in the order of their sorted vertex indices: deterministic.
void append_sharp_edge_samples(const Triangle_soup& soup, const std::vector<Vector3>& normals,
                               const std::vector<double>& cumulative, double h, double angle,
                               Oriented_point_cloud& cloud, Mesh_sampling_report& r) {
  struct Side {
    std::size_t a, b, triangle;  // the edge's vertices with a < b
    bool operator<(const Side& o) const { return std::tie(a, b, triangle) < std::tie(o.a, o.b, o.triangle); }
  };
  std::vector<Side> sides;
  sides.reserve(3 * soup.triangles.size());
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    if (cumulative[t] == (t == 0 ? 0.0 : cumulative[t - 1])) continue;  // zero-area: no normal
    const auto& tri = soup.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::size_t u = tri[std::size_t(k)], v = tri[std::size_t((k + 1) % 3)];
      if (u != v) sides.push_back({std::min(u, v), std::max(u, v), t});
    }
  }
  std::sort(sides.begin(), sides.end());
  const double cos_angle = std::cos(angle * 3.14159265358979323846 / 180);
  constexpr auto no_triangle = std::size_t(-1);
  // Gathered apart, then appended at once: one reallocation of the surface samples' arrays.
  Oriented_point_cloud added;
  std::vector<std::size_t> added_triangles;
  std::vector<Vector3> vertex_normal(soup.vertices.size(), Vector3::Zero());
  std::vector<std::size_t> vertex_triangle(soup.vertices.size(), no_triangle);
  std::vector<std::size_t> sharp_vertices;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j].a == sides[i].a && sides[j].b == sides[i].b) ++j;
    const Side& e = sides[i];
    const Vector3 &n0 = normals[e.triangle], &n1 = normals[sides[i + 1 < j ? i + 1 : i].triangle];
    const Vector3 sum = n0 + n1;
    if (j == i + 2 && n0.dot(n1) < cos_angle && sum.norm() > 1e-6) {  // a fold back (180 deg) has no normal
      const Vector3 n = sum.normalized();
      const Vector3 &p = soup.vertices[e.a], &q = soup.vertices[e.b];
      const std::size_t pieces = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((q - p).norm() / h)));
      for (std::size_t k = 1; k < pieces; ++k) {
        added.push_back(p + (double(k) / double(pieces)) * (q - p), n);
        added_triangles.push_back(e.triangle);
      }
      for (const std::size_t v : {e.a, e.b}) {
        if (vertex_triangle[v] == no_triangle) sharp_vertices.push_back(v), vertex_triangle[v] = e.triangle;
        vertex_normal[v] += n;
      }
    }
    i = j;
  }
  std::sort(sharp_vertices.begin(), sharp_vertices.end());
  for (const std::size_t v : sharp_vertices) {
    const double l = vertex_normal[v].norm();
    added.push_back(soup.vertices[v], l > 0 ? Vector3(vertex_normal[v] / l) : normals[vertex_triangle[v]]);
    added_triangles.push_back(vertex_triangle[v]);
  }
  cloud.points.insert(cloud.points.end(), added.points.begin(), added.points.end());
  cloud.normals.insert(cloud.normals.end(), added.normals.begin(), added.normals.end());
  r.triangle_of_sample.insert(r.triangle_of_sample.end(), added_triangles.begin(), added_triangles.end());
  r.sharp_edge_samples = added.size();
}

}  // namespace

Oriented_point_cloud sample_triangle_soup(const Triangle_soup& soup, const Mesh_sampling_options& options,
                                          Mesh_sampling_report* report) {
  Mesh_sampling_report local;
  Mesh_sampling_report& r = report ? *report : local;
  r = Mesh_sampling_report{};
  if (!(options.oversampling >= 1) || !std::isfinite(options.oversampling))
    throw Parameter_error("oversampling: must be at least 1, got " + std::to_string(options.oversampling));
  if (!(options.spacing >= 0) || !std::isfinite(options.spacing))
    throw Parameter_error("spacing: must be positive (or 0 for the default), got " + std::to_string(options.spacing));
  if (!(options.sharp_edge_angle >= 0 && options.sharp_edge_angle < 180))
    throw Parameter_error("sharp_edge_angle: must be in [0, 180) degrees, got " + std::to_string(options.sharp_edge_angle));
  if (options.spacing == 0 && !(options.spacing_fraction > 0 && std::isfinite(options.spacing_fraction)))
    throw Parameter_error("spacing_fraction: must be positive, got " + std::to_string(options.spacing_fraction));

  // Progress: candidates 0-10 %, their grid 10-20 %, the weights 20-50 %, the elimination 50-100 % (the
  // triangles' areas and the heap's construction, polled too, report the fraction where they start).
  auto poll = [&](double fraction) {
    if (options.callback && !options.callback(fraction)) throw Operation_cancelled("mesh sampling cancelled");
  };
  poll(0);
  // Triangle areas, normals and the bounding box of the used vertices.
  const std::size_t nt = soup.triangles.size();
  std::vector<double> cumulative(nt);
  std::vector<Vector3> normals(nt);
  Vector3 lo = Vector3::Constant(HUGE_VAL), hi = Vector3::Constant(-HUGE_VAL);
  double area = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (t % candidates_between_polls == 0 && t > 0) poll(0);
    const auto& tri = soup.triangles[t];
    for (std::size_t v : tri) {
      if (v >= soup.vertices.size())
        throw Input_error("triangle " + std::to_string(t) + ": vertex index " + std::to_string(v) + " out of range");
      const Vector3& p = soup.vertices[v];
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
        throw Input_error("vertex " + std::to_string(v) + ": non-finite coordinate");
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Vector3& a = soup.vertices[tri[0]];
    Vector3 cross = (soup.vertices[tri[1]] - a).cross(soup.vertices[tri[2]] - a);
    double twice_area = cross.norm();
    if (twice_area > 0 && std::isfinite(twice_area)) {
      normals[t] = cross / twice_area;
      area += 0.5 * twice_area;
    } else {
      ++r.degenerate_triangles;
    }
    cumulative[t] = area;
  }
  if (!(area > 0) || !std::isfinite(area)) throw Input_error("the mesh has no triangle of positive area");
  const double diagonal = (hi - lo).norm();
  const double h = options.spacing > 0 ? options.spacing : options.spacing_fraction * diagonal;
  if (!(h > 0)) throw Parameter_error("spacing: resolves to 0 (the mesh is flat in every direction?)");
  r.spacing = h;
  r.surface_area = area;

  // Hexagonal packing of spacing h: each sample covers sqrt(3)/2 h^2 of surface.
  const double target = 2.0 * area / (std::sqrt(3.0) * h * h);
  if (!(target <= double(options.max_points))) {
    // What the run would hold at its peak: per candidate its position, triangle, weight, flag, heap slots
    // and grid entry; per sample the output point, normal and triangle.
    // The stratified method has no candidates, only the samples.
    const bool stratified = options.method == Mesh_sampling_method::stratified;
    const double candidates = stratified ? 0.0 : std::max(1.0, options.oversampling) * target;
    const double bytes = candidates * double(bytes_per_candidate) + target * double(bytes_per_sample);
    char from[64] = "";
    if (!stratified) std::snprintf(from, sizeof from, " from %.3g candidates", candidates);
    char message[400];
    std::snprintf(message, sizeof message,
                  "max_points: spacing %g would give about %.3g samples%s (%.3g bytes, %.1f GB of working memory), "
                  "more than the budget of %zu points; raise max_points (pmorph --max-points) or use a larger "
                  "spacing",
                  h, target, from, bytes, bytes / 1e9, options.max_points);
    throw Parameter_error(message);
  }
  const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(target)));
  if (options.method == Mesh_sampling_method::stratified) {
    r.candidates = n;
    Oriented_point_cloud cloud;
    stratified_samples(soup, normals, cumulative, lo, hi, n, options.seed, options.callback, poll, cloud, r);
    if (options.sharp_edge_angle > 0)
      append_sharp_edge_samples(soup, normals, cumulative, h, options.sharp_edge_angle, cloud, r);
    poll(1.0);
    return cloud;
  }
  const std::size_t m = std::max(n, static_cast<std::size_t>(std::ceil(options.oversampling * double(n))));
  r.candidates = m;

  // 1. Candidates, uniform by area.
  std::mt19937_64 rng(options.seed);
  std::vector<Vector3> candidates(m);
  std::vector<std::size_t> triangle_of(m);
  for (std::size_t i = 0; i < m; ++i) {
    if (i % candidates_between_polls == 0) poll(0.1 * double(i) / double(m));
    double u = unit_random(rng) * area;
    std::size_t t = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    t = std::min(t, nt - 1);
    while (cumulative[t] == (t == 0 ? 0.0 : cumulative[t - 1])) --t;  // never a zero-area triangle
    const auto& tri = soup.triangles[t];
    double s = std::sqrt(unit_random(rng)), w = unit_random(rng);
    Vector3 p = (1 - s) * soup.vertices[tri[0]] + s * (1 - w) * soup.vertices[tri[1]] + s * w * soup.vertices[tri[2]];
    candidates[i] = p;
    triangle_of[i] = t;
  }

  // 2. Weighted sample elimination.
  const double two_r_max = h;
  const double two_r_min = two_r_max * 0.65 * (1.0 - std::pow(double(n) / double(m), 1.5));
  auto weight = [&](double d) {
    d = std::max(d, two_r_min);
    return std::pow(1.0 - d / two_r_max, 8);
  };
  // Cells of the query diameter: a ball query scans few rows of few cells.
  poll(0.1);
  Progress_callback grid_part;
  if (options.callback) grid_part = [&](double f) { return options.callback(0.1 + 0.1 * f); };
  const internal::Neighbor_search grid(candidates, two_r_max, grid_part);
  // Weights, flags and heap positions are kept in the grid's slot order (see Max_heap).
  auto for_each_neighbor = [&](std::size_t k, auto&& f) {
    grid.for_each_slot_in_ball(grid.slot_point(k), two_r_max, [&](std::size_t j, double d2) {
      if (j != k && d2 < two_r_max * two_r_max) f(j, std::sqrt(d2));
    });
  };
  std::vector<double> weights(m, 0.0);
  Progress_callback weights_part;
  if (options.callback) weights_part = [&](double f) { return options.callback(0.2 + 0.3 * f); };
  poll(0.1);
  // Each weight is summed in the grid's (deterministic) order, whatever thread computes it.
  bool completed = internal::parallel_for_each_index<CGAL::Parallel_if_available_tag>(
      m, [&](std::size_t k) { for_each_neighbor(k, [&](std::size_t, double d) { weights[k] += weight(d); }); }, weights_part);
  if (!completed) throw Operation_cancelled("mesh sampling cancelled");

  std::vector<char> alive(m, 1);
  Max_heap heap(weights, grid, [&] { poll(0.5); });
  for (std::size_t removed = 0, to_remove = m - n; removed < to_remove; ++removed) {
    const std::size_t k = heap.top();
    heap.pop();
    alive[k] = 0;
    for_each_neighbor(k, [&](std::size_t j, double d) {
      if (alive[j]) heap.decrease(j, weight(d));
    });
    // Every 1024 removals: up to ~20 us of CPU each early on, when the heaviest candidates have the most
    // neighbours (4096 gave gaps of 84 ms CPU at 200k samples).
    if (removed % 1024 == 0) poll(0.5 + 0.5 * double(removed) / double(to_remove));
  }

  Oriented_point_cloud cloud;
  cloud.reserve(n);
  r.triangle_of_sample.reserve(n);
  for (std::size_t i = 0; i < m; ++i) {
    if (!alive[grid.slot_of(i)]) continue;
    cloud.push_back(candidates[i], normals[triangle_of[i]]);
    r.triangle_of_sample.push_back(triangle_of[i]);
  }
  if (options.sharp_edge_angle > 0)
    append_sharp_edge_samples(soup, normals, cumulative, h, options.sharp_edge_angle, cloud, r);
  poll(1.0);
  return cloud;
}

}  // namespace pmorph
