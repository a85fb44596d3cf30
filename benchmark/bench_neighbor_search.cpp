// CGAL's Kd_tree against pmorph's uniform grid (internal/neighbor_search.h) for the queries the point set
// surfaces make: 1M samples of a noisy unit sphere, fixed-radius balls holding about 30 samples (the PSS
// support) and 16/30 nearest neighbours (per-point radii, mean spacing). One thread, same queries.
//
//   cmake --build build --target bench_neighbor_search && ./build/benchmark/bench_neighbor_search [points]
#include <pmorph/internal/neighbor_search.h>

#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using pmorph::Vector3;
using K = CGAL::Simple_cartesian<double>;
using Traits = CGAL::Search_traits_3<K>;
using Tree = CGAL::Kd_tree<Traits>;
using Knn = CGAL::Orthogonal_k_neighbor_search<Traits>;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Counts the neighbours so that neither side can skip work; both counts must agree.
struct Counter {
  std::size_t count = 0;
  Counter& operator*() { return *this; }
  Counter& operator++() { return *this; }
  Counter operator++(int) { return *this; }
  template <typename T>
  Counter& operator=(const T&) {
    ++count;
    return *this;
  }
};
}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::size_t(std::atoll(argv[1])) : 1000000;
  const std::size_t m = 200000;
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::vector<Vector3> points(n);
  std::vector<K::Point_3> cgal_points(n);
  for (std::size_t i = 0; i < n; ++i) {
    points[i] = Vector3(g(rng), g(rng), g(rng)).normalized() + 0.005 * Vector3(g(rng), g(rng), g(rng));
    cgal_points[i] = K::Point_3(points[i].x(), points[i].y(), points[i].z());
  }
  std::vector<Vector3> queries(m);
  for (auto& q : queries) q = Vector3(g(rng), g(rng), g(rng)).normalized() * (1 + 0.01 * (rng() % 2 ? 1 : -1));
  const double radius = std::sqrt(30.0 * 4.0 / double(n));  // about 30 samples in the ball

  auto t0 = std::chrono::steady_clock::now();
  pmorph::internal::Neighbor_search grid(points);
  const double grid_build = since(t0);
  t0 = std::chrono::steady_clock::now();
  Tree tree(cgal_points.begin(), cgal_points.end());
  tree.build();
  const double tree_build = since(t0);

  std::printf("%zu points on a noisy unit sphere (noise 0.005), %zu queries 0.01 off the surface, one thread\n\n", n,
              m);
  std::printf("| query | Kd_tree | grid | grid speed-up |\n|---|---|---|---|\n");
  std::printf("| build | %.3f s | %.3f s (cell %.4f) | %.1fx |\n", tree_build, grid_build, grid.cell_size(),
              tree_build / grid_build);

  for (double r : {radius, 2 * radius}) {
    Counter tree_count, grid_count;
    t0 = std::chrono::steady_clock::now();
    for (const Vector3& q : queries)
      tree_count = tree.search(tree_count, CGAL::Fuzzy_sphere<Traits>(K::Point_3(q.x(), q.y(), q.z()), r, 0.0));
    const double tt = since(t0);
    t0 = std::chrono::steady_clock::now();
    for (const Vector3& q : queries) grid.for_each_in_ball(q, r, [&](std::size_t, double) { ++grid_count.count; });
    const double tg = since(t0);
    if (tree_count.count != grid_count.count) std::printf("MISMATCH %zu vs %zu\n", tree_count.count, grid_count.count);
    std::printf("| ball r = %.4f (%.1f in reach) | %.0f k/s | %.0f k/s | %.1fx |\n", r, double(grid_count.count) / double(m),
                double(m) / tt / 1e3, double(m) / tg / 1e3, tt / tg);
  }
  for (std::size_t k : {16, 30}) {
    double tree_sum = 0, grid_sum = 0;
    t0 = std::chrono::steady_clock::now();
    for (const Vector3& q : queries) {
      Knn search(tree, K::Point_3(q.x(), q.y(), q.z()), unsigned(k));
      tree_sum += std::sqrt((search.end() - 1)->second);
    }
    const double tt = since(t0);
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    t0 = std::chrono::steady_clock::now();
    for (const Vector3& q : queries) {
      grid.k_nearest(q, k, idx, d2);
      grid_sum += std::sqrt(d2.back());
    }
    const double tg = since(t0);
    if (std::abs(tree_sum - grid_sum) > 1e-9 * tree_sum) std::printf("MISMATCH %.17g vs %.17g\n", tree_sum, grid_sum);
    std::printf("| %zu nearest | %.0f k/s | %.0f k/s | %.1fx |\n", k, double(m) / tt / 1e3, double(m) / tg / 1e3, tt / tg);
  }
  return 0;
}
