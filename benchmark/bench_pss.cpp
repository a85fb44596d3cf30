// Projections per second of the four point set surfaces on the input (1M noisy sphere samples),
// failure rates, and RMS projection errors on a noisy sphere and torus.
//
//   cmake --build build --target bench_pss && ./build/benchmark/bench_pss [points=1000000] [model...]
//
// Models (spss, apss, rimls, imls; all when none is given) restrict both tables, e.g. `apss rimls` to
// compare two models in one run.
#include <pmorph/error.h>
#include <pmorph/pss/project_points.h>

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <random>
#include <string>
#include <vector>

using pmorph::Vector3;

namespace {

pmorph::Oriented_point_cloud noisy_sphere(std::size_t n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  pmorph::Oriented_point_cloud c;
  c.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3 v = Vector3(g(rng), g(rng), g(rng)).normalized();
    c.push_back(v + noise * Vector3(g(rng), g(rng), g(rng)), v);
  }
  return c;
}

pmorph::Oriented_point_cloud noisy_torus(std::size_t n, double noise, unsigned seed) {
  const double R = 1, r = 0.4;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), accept(0, R + r);
  pmorph::Oriented_point_cloud c;
  while (c.size() < n) {
    const double u = angle(rng), v = angle(rng);
    if (accept(rng) > R + r * std::cos(v)) continue;
    const Vector3 nn(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
    c.push_back(Vector3(R * std::cos(u), R * std::sin(u), 0) + r * nn + noise * Vector3(g(rng), g(rng), g(rng)), nn);
  }
  return c;
}

double torus_distance(const Vector3& x) { return std::hypot(std::hypot(x.x(), x.y()) - 1.0, x.z()) - 0.4; }

struct Run {
  double rate = 0, failed = 0, too_far = 0, unstable = 0, unconverged = 0, rms = 0, iterations = 0, last_step = 0;
};

template <typename Distance>
Run run(const pmorph::Point_set_surface& s, const std::vector<Vector3>& queries, int threads, Distance&& distance) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  std::vector<pmorph::Surface_projection> out;
  out.reserve(queries.size());
  const auto t0 = std::chrono::steady_clock::now();
  pmorph::project_points<CGAL::Parallel_tag>(queries, s, std::back_inserter(out));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Run r;
  r.rate = double(queries.size()) / seconds;
  double se = 0;
  for (const auto& p : out) {
    // Failed: too far (no sample within the support of the query) or an unstable fit (Ponca's UNDEFINED and
    // UNSTABLE), counted apart. Unconverged: the budget ran out.
    if (p.status == pmorph::Projection_status::too_far) ++r.too_far;
    if (p.status == pmorph::Projection_status::unstable) ++r.unstable;
    if (p.status == pmorph::Projection_status::not_converged) ++r.unconverged;
    se += std::pow(distance(p.point), 2);
    r.iterations += p.iterations;
  }
  r.too_far /= double(out.size());
  r.unstable /= double(out.size());
  r.failed = r.too_far + r.unstable;
  r.unconverged /= double(out.size());
  r.iterations /= double(out.size());
  r.rms = std::sqrt(se / double(out.size()));
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 1000000;
  std::vector<pmorph::Surface_kind> kinds;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: bench_pss [points=1000000] [spss|apss|rimls|imls ...] (all models when none is given)\n");
      return 0;
    }
    if (a.find_first_not_of("0123456789") == std::string::npos) {
      n = std::size_t(std::atoll(a.c_str()));
      continue;
    }
    try {
      kinds.push_back(pmorph::surface_kind_from_string(a, "model"));
    } catch (const pmorph::Parameter_error& e) {
      std::fprintf(stderr, "bench_pss: %s\n", e.what());
      return 2;
    }
  }
  if (kinds.empty())
    kinds = {pmorph::Surface_kind::spss, pmorph::Surface_kind::apss, pmorph::Surface_kind::rimls,
             pmorph::Surface_kind::imls};
  const double noise = 0.005, offset = 0.01;
  // Support holding 30 samples on average: pi h^2 n / (4 pi) = 30.
  const double h = std::sqrt(30.0 * 4.0 / double(n));
  const auto cloud = noisy_sphere(n, noise, 1);
  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  std::vector<Vector3> queries(n);
  for (auto& q : queries) {
    const Vector3 v = Vector3(g(rng), g(rng), g(rng)).normalized();
    q = v * (1 + (rng() % 2 ? offset : -offset));
  }
  std::printf("Sphere: %zu samples, noise %.3f, %zu queries %.2f off the surface, support %.5f (30 samples in reach),\n"
              "at most 5 fits per projection, tolerance 1e-7 x support\n\n",
              n, noise, queries.size(), offset, h);
  std::printf("| model | threads | projections/s | failed (too far / unstable fit) | budget out (step > 1e-7 h) | mean fits | RMS to the unit sphere |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  pmorph::Pss_parameters prm;
  prm.scale = h;
  prm.max_iterations = 5;
  for (auto kind : kinds) {
    const auto s = pmorph::make_point_set_surface(kind, cloud, prm);
    for (int threads : {1, 2}) {
      const Run r = run(*s, queries, threads, [](const Vector3& x) { return x.norm() - 1; });
      std::printf("| %s | %d | %.0f | %.3f %% (%.3f / %.3f) | %.2f %% | %.2f | %.2e |\n", pmorph::to_string(kind).c_str(),
                  threads, r.rate, 100 * r.failed, 100 * r.too_far, 100 * r.unstable, 100 * r.unconverged,
                  r.iterations, r.rms);
    }
  }
  // Accuracy with the default (automatic) scale and iteration budget on smaller clouds.
  const std::size_t m = 100000;
  std::printf("\nRMS projection error, %zu samples, noise %.3f, default parameters, %zu queries %.2f off:\n\n", m, noise,
              m / 10, offset);
  std::printf("| model | sphere RMS | torus (R 1, r 0.4) RMS | sphere failed / budget out | torus failed / budget out |\n"
              "|---|---|---|---|---|\n");
  const auto sphere = noisy_sphere(m, noise, 3), torus = noisy_torus(m, noise, 4);
  std::vector<Vector3> sq, tq;
  const auto sphere_exact = noisy_sphere(m / 10, 0, 5), torus_exact = noisy_torus(m / 10, 0, 6);
  for (std::size_t i = 0; i < m / 10; ++i) {
    const double o = i % 2 ? offset : -offset;
    sq.push_back(sphere_exact.points[i] + o * sphere_exact.normals[i]);
    tq.push_back(torus_exact.points[i] + o * torus_exact.normals[i]);
  }
  for (auto kind : kinds) {
    const auto ss = pmorph::make_point_set_surface(kind, sphere, {});
    const auto ts = pmorph::make_point_set_surface(kind, torus, {});
    const Run a = run(*ss, sq, 2, [](const Vector3& x) { return x.norm() - 1; });
    const Run b = run(*ts, tq, 2, torus_distance);
    std::printf("| %s | %.2e | %.2e | %.2f / %.2f %% | %.2f / %.2f %% |\n", pmorph::to_string(kind).c_str(), a.rms, b.rms,
                100 * a.failed, 100 * a.unconverged, 100 * b.failed, 100 * b.unconverged);
  }
  return 0;
}
