// Speed of the morphological sampler Σ on a 1M-point dense sampling of a dilated cube (a cube dilated by a
// cube: 12 creases, 8 corners; element centres known exactly), with 1 and 2 threads.
// Anchor in the same run: CGAL::grid_simplify_point_set at cell size σ_p on the same points, the cheapest
// decimation CGAL offers (no blue noise, no features), to put the sampler's cost in proportion.
//
//   cmake --build build --target bench_sampler && ./build/benchmark/bench_sampler [points] [repeats]
#include <pmorph/sampling/morphological_sampler.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/grid_simplify_point_set.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

using pmorph::Morphological_samples;
using pmorph::Vector3;

// Jittered grid on the six faces of [-A, A]^3 = [-a, a]^3 ⊕ [-s, s]^3, about `target` points.
Morphological_samples dilated_cube(double a, double s, std::size_t target) {
  const double A = a + s;
  const int m = int(std::ceil(std::sqrt(double(target) / 6)));
  const double h = 2 * A / m;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-0.3 * h, 0.3 * h);
  Morphological_samples d;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2)
      for (int u = 0; u < m; ++u)
        for (int v = 0; v < m; ++v) {
          Vector3 p, n = Vector3::Zero();
          p[axis] = side * A;
          p[(axis + 1) % 3] = std::clamp(-A + (u + 0.5) * h + jitter(rng), -A, A);
          p[(axis + 2) % 3] = std::clamp(-A + (v + 0.5) * h + jitter(rng), -A, A);
          n[axis] = side;
          d.cloud.push_back(p, n);
          d.centroids.push_back(p.cwiseMax(Vector3::Constant(-a)).cwiseMin(Vector3::Constant(a)));
        }
  return d;
}

// Best wall time of `repeats` runs, and the process CPU time (all threads) of that run: on a shared machine
// the CPU time shows the work done, the wall time what a user waits.
template <typename F>
double best_seconds(int repeats, F&& f, double& cpu) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall < best) best = wall, cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t target = argc > 1 ? std::size_t(std::atoll(argv[1])) : 1000000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 2;
  const double a = 0.46, s = 0.04;
  Morphological_samples dense = dilated_cube(a, s, target);
  const std::size_t n = dense.size();
  // Dense spacing 1/4 of σ_p: a dense sampling of a dilation a few times finer than the target spacing.
  const double dense_spacing = 2 * (a + s) / std::ceil(std::sqrt(double(target) / 6));
  const double spacing = 4 * dense_spacing;
  std::printf("dense input: %zu points (dilated cube), dense spacing %.5f, sigma_p %.5f, sigma_c %.3f\n", n,
              dense_spacing, spacing, 2 * spacing);
  std::printf("%-46s %7s %8s %8s %8s %12s %8s\n", "run", "threads", "wall s", "CPU s", "output", "input pts/s",
              "ratio");

  using K = CGAL::Simple_cartesian<double>;
  std::vector<K::Point_3> points;
  points.reserve(n);
  for (const Vector3& p : dense.cloud.points) points.emplace_back(p.x(), p.y(), p.z());
  std::size_t grid_out = 0;
  double anchor_cpu = 0;
  const double anchor = best_seconds(repeats, [&] {
    std::vector<K::Point_3> copy = points;
    auto end = CGAL::grid_simplify_point_set(copy, spacing);
    grid_out = std::size_t(end - copy.begin());
  }, anchor_cpu);
  std::printf("%-46s %7d %8.3f %8.3f %8zu %12.3g %8.2f\n", "anchor: CGAL::grid_simplify_point_set(sigma_p)", 1,
              anchor, anchor_cpu, grid_out, double(n) / anchor, 1.0);

  for (bool features : {true, false})
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      Morphological_samples out;
      double cpu = 0;
      const double t = best_seconds(repeats, [&] {
        out = pmorph::morphological_sample<CGAL::Parallel_tag>(dense, spacing,
                                                               pmorph::parameters::detect_features(features));
      }, cpu);
      std::printf("%-46s %7d %8.3f %8.3f %8zu %12.3g %8.2f\n",
                  features ? "Sigma (features + 6D blue noise)" : "Sigma, detect_features(false)", threads, t,
                  cpu, out.size(), double(n) / t, t / anchor);
    }
  return 0;
}
