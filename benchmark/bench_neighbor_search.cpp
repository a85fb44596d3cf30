// CGAL's Kd_tree against pmorph's uniform grid (internal/neighbor_search.h) for the queries the point set
// surfaces make: 1M samples of a noisy unit sphere, fixed-radius balls of the PSS support (about 30 samples
// of the surface in reach) and 16/30 nearest neighbours (per-point radii, mean spacing). One thread, same queries.
//
//   cmake --build build --target bench_neighbor_search && ./build/benchmark/bench_neighbor_search [points]
#include <pmorph/internal/neighbor_search.h>

#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <boost/iterator/function_output_iterator.hpp>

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
  // Where the PSS fits are made once a projection has started: on the (noisy) surface.
  for (auto& q : queries) q = Vector3(g(rng), g(rng), g(rng)).normalized() + 0.005 * Vector3(g(rng), g(rng), g(rng));
  const double radius = std::sqrt(30.0 * 4.0 / double(n));  // about 30 samples in the ball

  auto t0 = std::chrono::steady_clock::now();
  pmorph::internal::Neighbor_search grid(points);
  const double grid_build = since(t0);
  t0 = std::chrono::steady_clock::now();
  Tree tree(cgal_points.begin(), cgal_points.end());
  tree.build();
  const double tree_build = since(t0);

  std::printf("%zu points on a noisy unit sphere (noise 0.005), %zu queries on the noisy surface, random order, one thread\n\n", n,
              m);
  std::printf("| query | Kd_tree | grid | grid speed-up |\n|---|---|---|---|\n");
  std::printf("| build | %.3f s | %.3f s (cell %.4f) | %.1fx |\n", tree_build, grid_build, grid.cell_size(),
              tree_build / grid_build);

  for (double r : {radius, 2 * radius}) {
    // Both sides count the points found, so neither can skip work; the counts must agree.
    std::size_t tree_count = 0, grid_count = 0;
    struct Count {  // copy-assignable, unlike a lambda
      std::size_t* c;
      void operator()(const K::Point_3&) const { ++*c; }
    };
    auto counter = boost::make_function_output_iterator(Count{&tree_count});
    t0 = std::chrono::steady_clock::now();
    for (const Vector3& q : queries)
      tree.search(counter, CGAL::Fuzzy_sphere<Traits>(K::Point_3(q.x(), q.y(), q.z()), r, 0.0));
    const double tt = since(t0);
    t0 = std::chrono::steady_clock::now();
    for (const Vector3& q : queries) grid.for_each_in_ball(q, r, [&](std::size_t, double) { ++grid_count; });
    const double tg = since(t0);
    if (tree_count != grid_count) std::printf("MISMATCH %zu vs %zu\n", tree_count, grid_count);
    std::printf("| ball r = %.4f (%.1f in reach) | %.0f k/s | %.0f k/s | %.1fx |\n", r, double(grid_count) / double(m),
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
