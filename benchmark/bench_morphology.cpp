// Dilation / erosion benchmark: accuracy against the exact mesh offset (fandisk), coverage, and the
// throughput of the morphological projection P_SE (the paper's Table 1 measure) with 1 and 2 threads.
//   ./build/benchmark/bench_morphology [accuracy|throughput|all]
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "../test/mesh_offset_reference.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <random>
#include <string>

using namespace pmorph;
using Clock = std::chrono::steady_clock;

namespace {

std::string data(const std::string& relative) { return std::string(PMORPH_CGAL_DATA_DIR) + "/" + relative; }

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::size_t(q * double(v.size() - 1))];
}

void accuracy() {
  const Triangle_mesh mesh = read_triangle_mesh(data("meshes/fandisk.off"));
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
  for (Morphology_side side : {Morphology_side::dilation, Morphology_side::erosion}) {
    const double offset = side == Morphology_side::dilation ? s : -s;
    Morphology_sampling_parameters p;
    p.spacing = h;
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
    std::printf("| %s | %zu | %.2e | %.2e | %.2e | %.2f | %.2f | %zu | %.1f | %.1f | %.0f |\n", to_string(side).c_str(),
                out.size(), std::sqrt(sum / double(errors.size())), percentile(errors, 0.99), percentile(errors, 1.0),
                percentile(coverage, 0.99), percentile(coverage, 1.0), rep.number_of_projections, seconds, cpu,
                double(rep.number_of_projections) / cpu);
    std::fflush(stdout);
  }
  std::printf("\n(errors relative to the bounding-box diagonal; goals: RMS <= 2e-4, p99 <= 1e-3, max <= 3e-3, "
              "coverage p99 <= 1.5)\n\n");
}

// P_SE throughput: single projections project(x) at points scattered around the surface (offsets uniform in
// [-2 s, 2 s] along the normal), as Table 1 counts them.
template <typename Element>
void throughput_row(const std::string& model, const Point_set_surface& surface, const Element& element,
                    const std::string& element_name, std::size_t queries) {
  const Morphological_projector<Element> projector(surface, element, Morphology_side::dilation);
  const Oriented_point_cloud& samples = surface.samples();
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
  std::uniform_real_distribution<double> offset(-2, 2);
  std::vector<Vector3> x(queries);
  for (Vector3& q : x) {
    const std::size_t i = pick(rng);
    q = samples.points[i] + offset(rng) * element.scale() * samples.normals[i];
  }
  std::vector<Vector3> out(queries);
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    internal::parallel_for_each_index<CGAL::Parallel_tag>(queries, [&](std::size_t i) { out[i] = projector.project(x[i]).point; });
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("| %s | %zu | %s | %d | %.0f | %.0f | %.0f |\n", model.c_str(), samples.size(), element_name.c_str(),
                threads, double(queries) / seconds, double(queries) / cpu, double(queries) / cpu * threads);
    std::fflush(stdout);
  }
}

void throughput() {
  std::printf("## Throughput of the morphological projection P_SE (project(x): fit + shift + projection)\n\n");
  // The machine is shared: wall-clock rates depend on the load, CPU-time rates (per CPU-second, and that
  // times the thread count: the rate with the threads' cores to ourselves) much less.
  std::printf("| model | points | element | threads | P_SE/s (wall) | P_SE per CPU-second | x threads |\n"
              "|---|---|---|---|---|---|---|\n");
  struct Model {
    const char* file;
    double spacing_fraction;
  };
  for (const Model& m : {Model{"meshes/fandisk.off", 0.0032}, Model{"meshes/fandisk.off", 0.001}}) {
    const Triangle_mesh mesh = read_triangle_mesh(data(m.file));
    Mesh_sampling_options options;
    options.spacing_fraction = m.spacing_fraction;
    const Oriented_point_cloud input = sample_triangle_mesh(mesh, options);
    const auto surface = make_point_set_surface(Surface_kind::apss, input, Pss_parameters());
    const pmorph_test::Mesh_offset_reference reference(mesh);
    const double s = 0.03 * reference.diagonal();
    throughput_row(m.file, *surface, Ball_element(s), "sphere", 200000);
    throughput_row(m.file, *surface, Cube_element(s), "cube", 50000);
    Oriented_point_cloud octa;  // a sampled octahedron as the point-sampled element
    for (int a = 0; a < 3; ++a)
      for (int sa = -1; sa <= 1; sa += 2)
        for (int i = 0; i <= 12; ++i)
          for (int j = 0; i + j <= 12; ++j) {
            Vector3 p = Vector3::Zero();
            p[a] = sa;
            Vector3 q = Vector3::Zero(), r = Vector3::Zero();
            q[(a + 1) % 3] = 1, r[(a + 2) % 3] = 1;
            for (int sq = -1; sq <= 1; sq += 2)
              for (int sr = -1; sr <= 1; sr += 2) {
                const Vector3 v0 = p, v1 = sq * q, v2 = sr * r;
                const Vector3 n = Vector3(sa * (a == 0) + sq * ((a + 1) % 3 == 0) + sr * ((a + 2) % 3 == 0),
                                          sa * (a == 1) + sq * ((a + 1) % 3 == 1) + sr * ((a + 2) % 3 == 1),
                                          sa * (a == 2) + sq * ((a + 1) % 3 == 2) + sr * ((a + 2) % 3 == 2)).normalized();
                if (a == 0) octa.push_back(v0 + (v1 - v0) * i / 12.0 + (v2 - v0) * j / 12.0, n);
              }
          }
    throughput_row(m.file, *surface, Point_sampled_element(octa, s), "points (octahedron, " + std::to_string(octa.size()) + " samples)", 5000);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  if (what == "accuracy" || what == "all") accuracy();
  if (what == "throughput" || what == "all") throughput();
  return 0;
}
