// pmorph: the TLDI paper's collision benchmark (Sec. 7) with a k-d tree baseline in the same run.
#ifndef PMORPH_COLLISION_COLLISION_BENCHMARK_H
#define PMORPH_COLLISION_COLLISION_BENCHMARK_H

#include <pmorph/internal/parallel.h>

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace pmorph {

/// \ingroup PkgPmorphRef
struct Collision_benchmark_options {
  std::vector<std::string> models;  ///< triangle meshes; the points are their vertices unless `points` > 0
  std::size_t points = 0;           ///< > 0: that many points sampled uniformly by area on each model
  int distances = 31;               ///< d_i = 3 - 0.1 i, i < distances
  int steps = 30;                   ///< rotation steps about y and about z at each distance
  std::vector<double> compression_factors{1.0, 0.5, 0.25, 0.1, 0.05, 0.01, 0.005};
  int resolution = 1024;
  /// Oriented splats (Splat_cloud::normals, estimated by estimate_normals) instead of the paper's view-aligned
  /// cylinders (false). On by default: with the stack surfaces test it meets issue 5's accuracy goals. The
  /// timed frames (runtime, scaling) then use stack surfaces, as `pmorph collide` does by default.
  bool oriented_splats = true;
  bool baseline = true;             ///< the k-d tree rebuilt every frame, in the same run
  /// Frames timed per distance for the runtime (Table 2, Fig. 10), spread over its rotations, each a
  /// user's frame on all cores; the accuracy answers every case (cases in parallel, one thread each).
  int timed_frames = 30;
  /// Classify the surface test's wrong cases by ray casts against the exact meshes (misses CSV, table).
  bool diagnose_misses = true;
  /// Build-time scaling and the dynamic-frame comparison, on the first model sampled at these sizes.
  std::vector<std::size_t> scaling_sizes{36000, 173000, 544000, 1000000, 2000000};
  /// Table 3 and the noise study use a reduced pose grid (this many steps per rotation).
  int reduced_steps = 4;
  std::vector<int> table3_resolutions{256, 512, 1024};
  std::vector<double> table3_splat_scales{1.0, 3.0, 5.0};
  std::vector<double> noise_levels{0.0, 0.25, 0.5, 0.75, 1.0};  ///< sigma = n * mean radius
  /// Which parts to run: "accuracy" (Table 1, 2, Fig. 8, 10), "scaling", "table3", "noise".
  std::vector<std::string> parts{"accuracy", "scaling", "table3", "noise"};
  std::string output_directory = ".";  ///< CSV and PNG files go there
  std::uint64_t seed = 0;
  Progress_callback callback;
};

/// Runs the benchmark and prints its tables (markdown) on `out`; writes per-distance CSV files
/// (collision_accuracy_<model>.csv: distance, cases, collisions, FN, FP per rho for the paper's surface
/// test and for the solid mode, TLDI and k-d tree ms), the plots collision_fig8_accuracy.png and
/// collision_fig10_runtime.png, collision_misses_<model>.csv (every case any of the three tests gets wrong at the main
/// rho, with B's transform and, for the surface test's errors, what ray casts against the exact meshes show
/// at the pixels: see the CSV header), collision_scaling.csv and collision_noise.csv. The exact ground truth of each pose grid is
/// cached in collision_truth_<model>_<points>_<distances>x<steps>.txt and reused by later runs. Ground truth: exact triangle-triangle intersection of the two meshes
/// (a walk of two bounding-box hierarchies down to exact triangle pairs, poses in parallel) or containment of one in the other
/// (Side_of_triangle_mesh), i.e. CGAL::Polygon_mesh_processing::do_intersect plus the bounded-side test.
/// Throws Input_error for unreadable models.
void run_collision_benchmark(const Collision_benchmark_options& options, std::ostream& out);

}  // namespace pmorph

#endif  // PMORPH_COLLISION_COLLISION_BENCHMARK_H
