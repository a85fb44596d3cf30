// Closing / opening benchmark (issue 4 §4, first goal): ball closing and opening of fandisk against an exact
// reference, with error RMS / p99 and coverage.
//   ./build/benchmark/bench_closing_opening [spacing% [s% [input% [delta%]]]]   (defaults 0.3 3 0.2 0.1)
//
// The reference. With D = {d_I <= s} the dilation and E = {d_I <= -s} the erosion of the mesh I by the ball,
//   closing C = E(D):  ∂C = {x in D : d(x, ∂D) = s},     opening O = D(E):  ∂O = {x not in E : d(x, ∂E) = s},
// and d(., ∂D) - s (resp. d(., ∂E) - s) is the distance to ∂C inside C (resp. to ∂O outside E): it has unit
// gradient, so it is the exact error of a point there, and a lower bound elsewhere in D (resp. outside E).
// ∂D (∂E) is sampled exactly and densely (spacing delta) by test/exact_offset_boundary.h: points f + s u for
// mesh points f and every direction u of f's outer (inner) normal cone, kept when their distance to the mesh
// is s. Distances to that sampling exceed the true ones by at most about delta² / (4 s) (4e-6 of the
// diagonal at the defaults). Coverage: the points y + s (f - y) / |f - y| of ∂C
// (∂O), y the sample of ∂D (∂E) nearest to a mesh point f, to the nearest output point.
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "../test/exact_offset_boundary.h"
#include "comparison_common.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

using namespace pmorph;
using Clock = std::chrono::steady_clock;
using pmorph_bench::cgal_data;
using pmorph_bench::percentile;

int main(int argc, char** argv) {
  const double spacing_fraction = (argc > 1 ? std::atof(argv[1]) : 0.3) / 100;
  const double s_fraction = (argc > 2 ? std::atof(argv[2]) : 3) / 100;
  const double input_fraction = (argc > 3 ? std::atof(argv[3]) : 0.2) / 100;
  const double delta_fraction = (argc > 4 ? std::atof(argv[4]) : 0.1) / 100;
  const Triangle_mesh mesh = read_triangle_mesh(cgal_data("meshes/fandisk.off"));
  const pmorph_test::Mesh_offset_reference reference(mesh);
  const double diagonal = reference.diagonal();
  Mesh_sampling_options options;
  options.spacing_fraction = input_fraction;
  const Oriented_point_cloud input = sample_triangle_mesh(mesh, options);
  const double s = s_fraction * diagonal, h = spacing_fraction * diagonal, delta = delta_fraction * diagonal;
  // Mesh points for the coverage reference: a Poisson-disk sampling at delta.
  Mesh_sampling_options fine;
  fine.spacing = delta;
  const Oriented_point_cloud mesh_points = sample_triangle_mesh(mesh, fine);
  std::printf("## fandisk, %zu input samples (spacing %.2f %%), APSS, ball s = %.2f %%, sigma_p = %.2f %% of the diagonal, "
              "reference spacing %.2f %%\n\n",
              input.size(), 100 * input_fraction, 100 * s_fraction, 100 * spacing_fraction, 100 * delta_fraction);
  std::printf("| operation | points | RMS | p99 | max | coverage p99 / sigma_p | coverage max / sigma_p | reference samples | wall s | CPU s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (Morphology_operation operation : {Morphology_operation::closing, Morphology_operation::opening}) {
    const bool closing = operation == Morphology_operation::closing;
    Morphology_sequence_parameters parameters;
    parameters.spacing = h;
    parameters.dense_oversampling = 1.5;
    Morphological_samples result;
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    const Morphology_sequence_report report =
        apply_morphology_sequence(input, {{operation, Ball_element(s)}}, parameters, result);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (report.status != Morphology_status::success) {
      std::printf("| %s | failed: %s |\n", to_string(operation).c_str(), report.message.c_str());
      continue;
    }
    const std::vector<Vector3> boundary = pmorph_test::exact_offset_boundary(
        mesh, s, closing ? pmorph_test::Offset_side::outward : pmorph_test::Offset_side::inward, delta);
    const internal::Neighbor_search near_boundary(boundary);
    std::vector<double> errors;
    for (const Vector3& x : result.cloud.points) {
      const double to_boundary = (near_boundary.point(near_boundary.nearest(x)) - x).norm();
      const double sd = reference.signed_distance(x);
      // Closing: x must be in D (sd <= s); opening: outside E (sd > -s). Otherwise it is at least s away.
      const bool right_side = closing ? sd <= s : sd > -s;
      errors.push_back((right_side ? std::abs(to_boundary - s) : to_boundary + s) / diagonal);
    }
    double sum = 0;
    for (double e : errors) sum += e * e;
    const internal::Neighbor_search near_result(result.cloud.points);
    std::vector<double> coverage;
    for (const Vector3& f : mesh_points.points) {
      const Vector3 y = near_boundary.point(near_boundary.nearest(f));
      const Vector3 x = y + s * (f - y).normalized();
      coverage.push_back((near_result.point(near_result.nearest(x)) - x).norm() / h);
    }
    std::printf("| %s | %zu | %.2e | %.2e | %.2e | %.2f | %.2f | %zu | %.1f | %.1f |\n", to_string(operation).c_str(),
                result.size(), std::sqrt(sum / double(errors.size())), percentile(errors, 0.99),
                *std::max_element(errors.begin(), errors.end()), percentile(coverage, 0.99),
                *std::max_element(coverage.begin(), coverage.end()), boundary.size(), seconds, cpu);
    std::fflush(stdout);
  }
  std::printf("\nGoals: RMS <= 3.0e-04, p99 <= 1.5e-03 (of the diagonal), coverage p99 <= 1.5 sigma_p.\n");
  return 0;
}
