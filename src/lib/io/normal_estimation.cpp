// Normal estimation for clouds read without normals: a jet fit per point (CGAL's Monge_via_jet_fitting, as in
// CGAL::jet_estimate_normals) on the k nearest neighbours found with pmorph's grid, then an orientation
// propagated along a minimum spanning tree (Hoppe et al. 1992, as CGAL::mst_orient_normals).
//
// Why not CGAL's two functions directly: they cannot be interrupted where they spend their time.
// jet_estimate_normals builds a kd-tree before its first report (about 1 s on a million points) and
// mst_orient_normals (CGAL 5.5) takes no callback at all (several seconds: a second kd-tree, the Riemannian
// graph, Boost's Prim and a breadth-first search). Here every stage polls the callback at least every few
// milliseconds (issue 6: a cancellation stops within 100 ms). The neighbourhoods are the same (the query
// and its k nearest), the jet fit is CGAL's, so the normals are CGAL's up to the order of equidistant
// neighbours (checked against CGAL in test_normal_estimation).
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/io/read_point_cloud.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Monge_via_jet_fitting.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <vector>

namespace pmorph {

namespace {

// Prim's loop polls the callback every this many heap pops (a few ms).
constexpr std::size_t pops_between_polls = 4096;

[[noreturn]] void cancelled() { throw Operation_cancelled("normal estimation cancelled"); }

/// The jet fit of CGAL::jet_estimate_normals (fitting degree 2, Monge degree 1) on `points`; a plane
/// (degree 1) when there are fewer than the 6 points a quadric needs (clouds of 3 to 5 points).
Vector3 jet_normal(const std::vector<CGAL::Epick::Point_3>& points) {
  using Monge_fit = CGAL::Monge_via_jet_fitting<CGAL::Epick>;
  Monge_fit fit;
  const std::size_t degree = points.size() >= 6 ? 2 : 1;
  const Monge_fit::Monge_form form = fit(points.begin(), points.end(), degree, 1);
  const auto n = form.normal_direction();
  return {n.x(), n.y(), n.z()};
}

/// Hoppe's propagation: a minimum spanning tree of the symmetric k-nearest-neighbour graph with weights
/// 1 - |n_i . n_j|, grown by Prim's algorithm from the point of largest z (its normal turned towards +z,
/// as CGAL does); each point joining the tree takes the sign that agrees with its parent's normal. Returns
/// how many points the tree could not reach (other connected components of the graph: their normals keep
/// the jet fit's sign, like CGAL's "unoriented" points).
std::size_t orient_along_mst(const std::vector<Vector3>& points, std::vector<Vector3>& normals,
                             const std::vector<std::uint32_t>& neighbors, std::size_t kk,
                             const Progress_callback& callback) {
  const std::size_t n = points.size();
  auto poll = [&](double f) {
    if (callback && !callback(f)) cancelled();
  };
  // Reverse edges: j lists i when j is among i's neighbours, so that the graph is symmetric (CGAL adds
  // (i, j) when either is a neighbour of the other). Progress: 0-10 % for this graph, 10-100 % for Prim.
  std::vector<std::uint32_t> reverse_start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % internal::Neighbor_search::points_between_polls == 0) poll(0.05 * double(i) / double(n));
    for (std::size_t a = 0; a < kk; ++a) ++reverse_start[neighbors[i * kk + a] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) reverse_start[i + 1] += reverse_start[i];
  std::vector<std::uint32_t> reverse(n * kk);
  {
    std::vector<std::uint32_t> fill(reverse_start.begin(), reverse_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (i % internal::Neighbor_search::points_between_polls == 0) poll(0.05 + 0.05 * double(i) / double(n));
      for (std::size_t a = 0; a < kk; ++a) reverse[fill[neighbors[i * kk + a]]++] = std::uint32_t(i);
    }
  }
  std::size_t top = 0;  // the first of the highest points, as CGAL's mst_find_source
  for (std::size_t i = 1; i < n; ++i)
    if (points[top].z() < points[i].z()) top = i;
  if (normals[top].z() < 0) normals[top] = -normals[top];

  // Lazy Prim: an edge is pushed only when it improves the point's best known weight, and stale entries
  // (the point joined the tree since) are skipped when popped. The heap is reserved for 2 n entries: its
  // reallocation (a copy of the whole heap) was the longest pause between two polls. Sequential, with ties
  // broken by point then parent index: the tree, hence the result, is deterministic.
  struct Entry {
    double weight;
    std::uint32_t point, parent;
    bool operator>(const Entry& o) const {
      if (weight != o.weight) return weight > o.weight;
      if (point != o.point) return point > o.point;
      return parent > o.parent;
    }
  };
  std::vector<Entry> storage;
  storage.reserve(2 * n + 64);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap(std::greater<>(), std::move(storage));
  std::vector<char> in_tree(n, 0);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  heap.push({0.0, std::uint32_t(top), std::uint32_t(top)});
  std::size_t reached = 0, pops = 0;
  auto offer = [&](std::uint32_t v, std::uint32_t u) {
    if (u == v || in_tree[u]) return;
    const double weight = std::max(0.0, 1.0 - std::abs(normals[v].dot(normals[u])));
    if (!(weight < best[u])) return;
    best[u] = weight;
    heap.push({weight, u, v});
  };
  while (!heap.empty()) {
    if (++pops % pops_between_polls == 0) poll(0.1 + 0.9 * double(reached) / double(n));
    const Entry e = heap.top();
    heap.pop();
    if (in_tree[e.point]) continue;
    in_tree[e.point] = 1;
    ++reached;
    if (normals[e.parent].dot(normals[e.point]) < 0) normals[e.point] = -normals[e.point];
    for (std::size_t a = 0; a < kk; ++a) offer(e.point, neighbors[e.point * kk + a]);
    for (std::uint32_t r = reverse_start[e.point]; r < reverse_start[e.point + 1]; ++r) offer(e.point, reverse[r]);
  }
  return n - reached;
}

}  // namespace

std::size_t estimate_and_orient_normals(Oriented_point_cloud& cloud, unsigned int k, const Progress_callback& callback) {
  if (cloud.size() < 3) throw Input_error("cannot estimate normals of fewer than 3 points");
  if (k < 3) throw Parameter_error("normal_neighbors: at least 3 neighbours are needed, got " + std::to_string(k));
  const std::size_t n = cloud.size();
  // The query and its k nearest, as CGAL's neighbour query returns them.
  const std::size_t kk = std::min<std::size_t>(std::size_t(k) + 1, n);
  // Progress: the grid 0-5 %, the neighbours 5-25 %, the jet fit 25-70 %, the orientation 70-100 %.
  auto part = [&](double begin, double end) -> Progress_callback {
    if (!callback) return {};
    return [&callback, begin, end](double f) { return callback(begin + (end - begin) * f); };
  };
  if (callback && !callback(0.0)) cancelled();
  const internal::Neighbor_search grid(cloud.points, 0, part(0, 0.05));
  std::vector<std::uint32_t> neighbors(n * kk);
  if (!internal::chunked_for<CGAL::Parallel_if_available_tag>(
          n,
          [&](std::size_t b, std::size_t e) {
            thread_local std::vector<std::size_t> indices;
            thread_local std::vector<double> d2;
            for (std::size_t i = b; i < e; ++i) {
              grid.k_nearest(cloud.points[i], kk, indices, d2);
              std::copy(indices.begin(), indices.end(), neighbors.begin() + std::ptrdiff_t(i * kk));
            }
          },
          part(0.05, 0.25)))
    cancelled();
  std::vector<Vector3> normals(n);
  if (!internal::chunked_for<CGAL::Parallel_if_available_tag>(
          n,
          [&](std::size_t b, std::size_t e) {
            std::vector<CGAL::Epick::Point_3> local(kk);
            for (std::size_t i = b; i < e; ++i) {
              for (std::size_t a = 0; a < kk; ++a) {
                const Vector3& p = cloud.points[neighbors[i * kk + a]];
                local[a] = CGAL::Epick::Point_3(p.x(), p.y(), p.z());
              }
              const Vector3 v = jet_normal(local);
              const double length = v.norm();
              // A degenerate neighbourhood (all neighbours collinear) has no normal: keep an arbitrary unit
              // vector rather than a zero one, which every consumer would have to special-case.
              normals[i] = length > 0 && std::isfinite(length) ? Vector3(v / length) : Vector3(0, 0, 1);
            }
          },
          part(0.25, 0.7), 64))
    cancelled();
  const std::size_t unoriented = orient_along_mst(cloud.points, normals, neighbors, kk, part(0.7, 1.0));
  if (callback && !callback(1.0)) cancelled();
  cloud.normals = std::move(normals);
  return unoriented;
}

}  // namespace pmorph
