// Dilation / erosion benchmark: accuracy against the exact mesh offset (fandisk), coverage, and the
// throughput of the morphological projection P_SE (the paper's Table 1 measure) with 1 and 2 threads.
//   ./build/benchmark/bench_morphology [accuracy|throughput|table1|all|sphere]
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/spatial_order.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "comparison_common.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

using namespace pmorph;
using Clock = std::chrono::steady_clock;
using pmorph_bench::cgal_data;
using pmorph_bench::percentile;

namespace {

void accuracy() {
  const Triangle_mesh mesh = read_triangle_mesh(cgal_data("meshes/fandisk.off"));
  const pmorph_test::Mesh_offset_reference reference(mesh);
  const double diagonal = reference.diagonal();
  Mesh_sampling_options options;
  options.spacing_fraction = 0.002;
  const Oriented_point_cloud input = sample_triangle_mesh(mesh, options);
  const auto surface = make_point_set_surface(Surface_kind::apss, input, Pss_parameters());
  const double s = 0.03 * diagonal, h = 0.003 * diagonal;
  std::printf("## Accuracy: fandisk, %zu samples (spacing 0.2 %%), APSS, ball s = 3 %%, spacing 0.3 %% of the diagonal\n\n",
              input.size());
  std::printf("| operation | points | RMS | p99 | max | coverage p99 / spacing | coverage max / spacing | P_SE | wall s | CPU s | P_SE per CPU-s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const bool closest : {true, false}) {
    for (Morphology_side side : {Morphology_side::dilation, Morphology_side::erosion}) {
      const double offset = side == Morphology_side::dilation ? s : -s;
      Morphology_sampling_parameters p;
      p.spacing = h;
      p.projection.closest_sample_ball = closest;
      Oriented_point_cloud out;
      const auto t0 = Clock::now();
      const std::clock_t c0 = std::clock();
      const Morphology_report rep = sample_morphology(*surface, Ball_element(s), side, p, out);
      const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
      std::vector<double> errors;
      double sum = 0;
      for (const Vector3& x : out.points) {
        const double e = std::abs(reference.signed_distance(x) - offset) / diagonal;
        errors.push_back(e);
        sum += e * e;
      }
      const std::vector<Vector3> ref = reference.offset_surface_points(input, offset, 2);
      const internal::Neighbor_search search(out.points);
      std::vector<double> coverage;
      for (const Vector3& r : ref) coverage.push_back((search.point(search.nearest(r)) - r).norm() / h);
      std::printf("| %s, %s | %zu | %.2e | %.2e | %.2e | %.2f | %.2f | %zu | %.1f | %.1f | %.0f |\n", to_string(side).c_str(),
                  closest ? "closest sample" : "mean shift",
                  out.size(), std::sqrt(sum / double(errors.size())), percentile(errors, 0.99), percentile(errors, 1.0),
                  percentile(coverage, 0.99), percentile(coverage, 1.0), rep.number_of_projections, seconds, cpu,
                  double(rep.number_of_projections) / cpu);
      std::fflush(stdout);
    }
  }
  std::printf("\n(errors relative to the bounding-box diagonal; goals: RMS <= 2e-4, p99 <= 1e-3, max <= 3e-3, "
              "coverage p99 <= 1.5)\n\n");
}

// A sampling of `mesh` with about `target` points: the spacing is calibrated on a coarse sampling
// (the count of a Poisson-disk sampling scales as 1 / spacing^2).
Oriented_point_cloud sample_to_count(const Triangle_mesh& mesh, std::size_t target) {
  Mesh_sampling_options options;
  options.spacing_fraction = 0.01;
  const std::size_t n0 = sample_triangle_mesh(mesh, options).size();
  options.spacing_fraction = 0.01 * std::sqrt(double(n0) / double(target));
  return sample_triangle_mesh(mesh, options);
}

// The octahedron as a point-sampled element: its 8 faces, 91 samples each, exact face normals.
Oriented_point_cloud sampled_octahedron() {
  Oriented_point_cloud octa;
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sz = -1; sz <= 1; sz += 2) {
        const Vector3 v0(sx, 0, 0), v1(0, sy, 0), v2(0, 0, sz);
        const Vector3 n = Vector3(sx, sy, sz).normalized();
        for (int i = 0; i <= 12; ++i)
          for (int j = 0; i + j <= 12; ++j) octa.push_back(v0 + (v1 - v0) * i / 12.0 + (v2 - v0) * j / 12.0, n);
      }
  return octa;
}

struct Timing {
  double wall = 0, cpu = 0;
};

// Runs body(i) for i in [0, n) on `threads` threads; wall-clock and process CPU time.
template <typename F>
Timing timed(std::size_t n, int threads, F&& body) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  internal::parallel_for_each_index<CGAL::Parallel_tag>(n, body);
  return {std::chrono::duration<double>(Clock::now() - t0).count(), double(std::clock() - c0) / CLOCKS_PER_SEC};
}

// The two query sets of Table 1's measure: the dilation's dense seeds p_i + b*(n_i) (what the sampler
// projects first) and points offset uniformly in [-2 s, 2 s] along the normal of random samples. Both are
// put in Morton order (as project_points does for the PSS): a batch is processed along the surface.
struct Query_sets {
  std::vector<Vector3> seeds, offsets, offsets_unsorted;
};

Query_sets make_queries(const Oriented_point_cloud& samples, double s, std::size_t n) {
  Query_sets q;
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
  std::uniform_real_distribution<double> offset(-2, 2);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = pick(rng), j = pick(rng);
    q.seeds.push_back(samples.points[i] + s * samples.normals[i].normalized());
    q.offsets_unsorted.push_back(samples.points[j] + offset(rng) * s * samples.normals[j].normalized());
  }
  auto sorted = [&](const std::vector<Vector3>& v) {
    std::vector<Vector3> out;
    for (std::size_t k : internal::spatial_order(v, s)) out.push_back(v[k]);
    return out;
  };
  q.offsets = sorted(q.offsets_unsorted);
  q.seeds = sorted(q.seeds);
  return q;
}

// FNV-1a over the bytes of the projected points and normals: equal hashes = bit-identical outputs (across
// thread counts and versions).
std::uint64_t output_hash(const std::vector<Vector3>& points, const std::vector<Vector3>& normals, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&](const Vector3& v) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t k = 0; k < sizeof(double) * 3; ++k) h = (h ^ bytes[k]) * 1099511628211ull;
  };
  for (std::size_t i = 0; i < n; ++i) mix(points[i]), mix(normals[i]);
  return h;
}

void print_rate(const std::string& model, std::size_t points, const std::string& element, const std::string& queries,
                int threads, std::size_t n, const Timing& t, double anchor_cpu_rate, std::uint64_t hash) {
  const double cpu_rate = double(n) / t.cpu;
  char ratio[32] = "";
  if (anchor_cpu_rate > 0) std::snprintf(ratio, sizeof ratio, "%.2fx", cpu_rate / anchor_cpu_rate);
  std::printf("| %s | %zu | %s | %s | %d | %.3g | %.3g | %s | %.2f | %016llx |\n", model.c_str(), points, element.c_str(),
              queries.c_str(), threads, double(n) / t.wall, cpu_rate, ratio, t.cpu,
              static_cast<unsigned long long>(hash));
  std::fflush(stdout);
}

// P_SE rate (project(x): one fit + shift + projection) for one element on both query sets, 1 and 2
// threads; `reference_cpu_rate` (per query set) gives the ratio column.
template <typename Element>
std::vector<double> throughput_rows(const std::string& model, const Point_set_surface& surface, const Element& element,
                                    const std::string& name, const Query_sets& q, std::size_t n,
                                    const Morphological_projection_parameters& parameters,
                                    const std::vector<double>& reference_cpu_rate = {}, bool with_unsorted = false) {
  const auto t0 = Clock::now();
  const Morphological_projector<Element> projector(surface, element, Morphology_side::dilation, parameters);
  const double setup = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<double> rates;
  std::vector<Vector3> out(n), normals(n);
  struct Set {
    const char* label;
    const std::vector<Vector3>* queries;
  };
  std::vector<Set> sets = {{"seeds p+s n", &q.seeds}, {"offsets +-2s", &q.offsets}};
  if (with_unsorted) sets.push_back({"offsets +-2s, random order", &q.offsets_unsorted});
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::vector<Vector3>& x = *sets[k].queries;
    const std::size_t m = std::min(n, x.size());
    double cpu_rate = 0;
    for (int threads : {1, 2}) {
      const Timing t = timed(m, threads, [&](std::size_t i) {
        const Morphological_projection r = projector.project(x[i]);
        out[i] = r.point, normals[i] = r.normal;
      });
      print_rate(model, surface.samples().size(), name, sets[k].label, threads, m, t,
                 k < reference_cpu_rate.size() ? reference_cpu_rate[k] : 0, output_hash(out, normals, m));
      if (threads == 1) cpu_rate = double(m) / t.cpu;
    }
    rates.push_back(cpu_rate);
  }
  std::printf("|  |  | (%s: projector set-up %.2f s wall) |  |  |  |  |  |  |  |\n", name.c_str(), setup);
  return rates;
}

// The rate table's header; the last column is the CPU rate over that of `anchor` (1 thread, same queries).
std::string rate_header(const std::string& anchor) {
  return "| model | points | element | queries | threads | P_SE/s (wall) | P_SE per CPU-second | CPU rate / " + anchor +
         " | CPU s | output hash |\n|---|---|---|---|---|---|---|---|---|---|\n";
}

// Only the sphere's closest-sample path (for profiling and quick re-measurements).
void throughput_sphere() {
  pmorph_bench::print_load();
  std::printf("\n%s", rate_header("mean shift").c_str());
  const Triangle_mesh mesh = read_triangle_mesh(cgal_data("meshes/fandisk.off"));
  const Oriented_point_cloud input = sample_to_count(mesh, 1200000);
  const auto surface = make_point_set_surface(Surface_kind::apss, input, Pss_parameters());
  const double s = 0.03 * pmorph_test::Mesh_offset_reference(mesh).diagonal();
  const Query_sets q = make_queries(input, s, 1000000);
  for (int repeat = 0; repeat < 3; ++repeat)
    throughput_rows("fandisk", *surface, Ball_element(s), "sphere, closest sample", q, 1000000, {});
  std::printf("\n");
  pmorph_bench::print_load();
}

void throughput() {
  std::printf("## Throughput of the morphological projection P_SE on a 1.2M-point fandisk (s = 3 %%)\n\n");
  pmorph_bench::print_load();
  std::printf("\n%s", rate_header("mean shift").c_str());
  const Triangle_mesh mesh = read_triangle_mesh(cgal_data("meshes/fandisk.off"));
  const Oriented_point_cloud input = sample_to_count(mesh, 1200000);
  const auto surface = make_point_set_surface(Surface_kind::apss, input, Pss_parameters());
  const pmorph_test::Mesh_offset_reference reference(mesh);
  const double s = 0.03 * reference.diagonal();
  const Query_sets q = make_queries(input, s, 1000000);
  Morphological_projection_parameters mean_shift;
  mean_shift.closest_sample_ball = false;
  const std::vector<double> anchor =
      throughput_rows("fandisk", *surface, Ball_element(s), "sphere, mean shift (Eq. 10)", q, 40000, mean_shift);
  throughput_rows("fandisk", *surface, Ball_element(s), "sphere, closest sample", q, 1000000, {}, anchor, true);
  throughput_rows("fandisk", *surface, Cube_element(s), "cube", q, 20000, {}, anchor);
  throughput_rows("fandisk", *surface, Point_sampled_element(sampled_octahedron(), s), "points (octahedron, 728)", q,
                  2000, {}, anchor);

  // P^inf as the sampler runs it (iterations + polish on the PSS), on the seeds.
  std::printf("\n### Converged projections P^inf (project_converged) of the seeds, same input\n\n");
  std::printf("| element | threads | P^inf/s (wall) | P^inf per CPU-second | P_SE per P^inf | converged |\n|---|---|---|---|---|---|\n");
  for (const bool closest : {false, true}) {
    Morphological_projection_parameters p;
    p.closest_sample_ball = closest;
    const Morphological_projector<Ball_element> projector(*surface, Ball_element(s), Morphology_side::dilation, p);
    const std::size_t n = closest ? 100000 : 10000;
    std::vector<Morphological_projection> r(n);
    for (int threads : {1, 2}) {
      const Timing t = timed(n, threads, [&](std::size_t i) { r[i] = projector.project_converged(q.seeds[i]); });
      std::size_t pse = 0, ok = 0;
      for (const auto& x : r) pse += std::size_t(x.projections), ok += x.status == Morphological_projection_status::converged;
      std::printf("| sphere, %s | %d | %.3g | %.3g | %.2f | %.2f %% |\n", closest ? "closest sample" : "mean shift",
                  threads, double(n) / t.wall, double(n) / t.cpu, double(pse) / double(n), 100.0 * double(ok) / double(n));
      std::fflush(stdout);
    }
  }
  std::printf("\n");
  pmorph_bench::print_load();
}

// The paper's Table 1 on CGAL data models sampled to its sizes (75k ... 1.2M points), s = 3 % of the
// diagonal, queries: the dilation's seeds and offsets; the cube and the point-sampled element against the
// sphere of the same run (the machine is shared: only same-run ratios compare).
void table1() {
  std::printf("## Table 1 on CGAL data models (s = 3 %% of the diagonal)\n\n");
  pmorph_bench::print_load();
  std::printf("\n%s", rate_header("sphere").c_str());
  struct Model {
    const char* file;
    std::size_t points;
  };
  for (const Model& m : {Model{"meshes/hand.off", 75000}, Model{"meshes/man.off", 79000},
                         Model{"meshes/armadillo.off", 255000}, Model{"meshes/elephant.off", 400000},
                         Model{"meshes/bunny00.off", 880000}, Model{"meshes/lion.off", 1100000},
                         Model{"meshes/fandisk.off", 1200000}}) {
    const Triangle_mesh mesh = read_triangle_mesh(cgal_data(m.file));
    const Oriented_point_cloud input = sample_to_count(mesh, m.points);
    const auto surface = make_point_set_surface(Surface_kind::apss, input, Pss_parameters());
    const pmorph_test::Mesh_offset_reference reference(mesh);
    const double s = 0.03 * reference.diagonal();
    const Query_sets q = make_queries(input, s, 300000);
    const std::string name = std::string(m.file).substr(7);
    const std::vector<double> sphere = throughput_rows(name, *surface, Ball_element(s), "sphere", q, 300000, {});
    throughput_rows(name, *surface, Cube_element(s), "cube", q, 10000, {}, sphere);
    throughput_rows(name, *surface, Point_sampled_element(sampled_octahedron(), s), "points (octahedron)", q, 1000, {},
                    sphere);
  }
  std::printf("\n");
  pmorph_bench::print_load();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  if (what == "accuracy" || what == "all") accuracy();
  if (what == "throughput" || what == "all") throughput();
  if (what == "table1" || what == "all") table1();
  if (what == "sphere") throughput_sphere();
  return 0;
}
