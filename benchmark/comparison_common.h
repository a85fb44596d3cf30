// Shared by the benchmarks (bench_openvdb, bench_table2, bench_morphology, bench_closing_opening): CGAL's data
// files, fandisk, its sampling, pmorph's public dilation / closing / opening on a CGAL::Point_set_3, timers,
// percentiles, the --write option, and the accuracy measures every method's output goes through in the same way.
#ifndef PMORPH_BENCHMARK_COMPARISON_COMMON_H
#define PMORPH_BENCHMARK_COMPARISON_COMMON_H

#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/morphology/close.h>
#include <pmorph/morphology/dilate.h>
#include <pmorph/morphology/open.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "../test/mesh_offset_reference.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Search_traits_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace pmorph_bench {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_set = CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3>;
using Vector3 = pmorph::Vector3;
using Clock = std::chrono::steady_clock;

inline std::string cgal_data(const std::string& relative) {
  return std::string(PMORPH_CGAL_DATA_DIR) + "/" + relative;
}

/// The element of rank floor(q (n - 1)) of `v` in increasing order (q = 0.99: the 99th percentile, q = 1:
/// the maximum); 0 for an empty `v`.
inline double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::size_t(q * double(v.size() - 1))];
}

/// The load average, printed beside the figures (the machine is shared).
inline void print_load() {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) std::printf("(load average at this point: %.2f %.2f %.2f)\n", load[0], load[1], load[2]);
  std::fflush(stdout);
}

/// Removes a trailing `--write DIR` from the command-line arguments and returns DIR ("" when absent): where
/// the comparison benchmarks write their outputs for `pmorph render`.
inline std::string take_write_option(std::vector<std::string>& args) {
  if (args.size() < 2 || args[args.size() - 2] != "--write") return {};
  std::string dir = args.back();
  args.resize(args.size() - 2);
  return dir;
}

/// Wall and process-CPU time of one measured call.
struct Timing {
  double wall = 0, cpu = 0;
};

template <typename F>
Timing timed(F&& f) {
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  f();
  return {std::chrono::duration<double>(Clock::now() - t0).count(), double(std::clock() - c0) / CLOCKS_PER_SEC};
}

inline Point_set to_point_set(const pmorph::Oriented_point_cloud& cloud) {
  Point_set points;
  points.add_normal_map();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vector3 &p = cloud.points[i], &n = cloud.normals[i];
    points.insert(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
  }
  return points;
}

using Oriented_points = std::vector<std::pair<Kernel::Point_3, Kernel::Vector_3>>;

inline pmorph::Oriented_point_cloud to_cloud(const Oriented_points& out) {
  pmorph::Oriented_point_cloud cloud;
  for (const auto& [p, n] : out) cloud.push_back({p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()});
  return cloud;
}

/// fandisk, its exact signed distance (AABB_tree + Side_of_triangle_mesh) and its diagonal.
struct Fandisk {
  pmorph::Triangle_mesh mesh = pmorph::read_triangle_mesh(cgal_data("meshes/fandisk.off"));
  pmorph_test::Mesh_offset_reference reference{mesh};
  double diagonal() const { return reference.diagonal(); }
  /// The default (Poisson-disk) sampling; with sharp_edge_angle > 0 the sharp edges sampled too.
  pmorph::Oriented_point_cloud sample(double spacing_fraction, double sharp_edge_angle = 0) const {
    pmorph::Mesh_sampling_options options;
    options.spacing_fraction = spacing_fraction;
    options.sharp_edge_angle = sharp_edge_angle;
    return pmorph::sample_triangle_mesh(mesh, options);
  }
};

/// RMS, 99th percentile and maximum of errors already divided by the diagonal.
struct Error_stats {
  std::size_t count = 0;
  double rms = 0, p99 = 0, max = 0;
};

inline Error_stats error_stats(std::vector<double> e) {
  Error_stats s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum = 0;
  for (double v : e) sum += v * v;
  std::sort(e.begin(), e.end());
  s.rms = std::sqrt(sum / double(e.size()));
  s.p99 = e[std::size_t(0.99 * double(e.size() - 1))];
  s.max = e.back();
  return s;
}

/// Dilation by a ball of radius s: |signed distance to the mesh - s| / diagonal at every point.
inline Error_stats dilation_error(const Fandisk& fandisk, const std::vector<Vector3>& points, double s) {
  std::vector<double> e;
  e.reserve(points.size());
  for (const Vector3& x : points) e.push_back(std::abs(fandisk.reference.signed_distance(x) - s) / fandisk.diagonal());
  return error_stats(std::move(e));
}

/// Nearest-point distances to a fixed set of points (CGAL Kd_tree).
class Nearest_distance {
 public:
  using Traits = CGAL::Search_traits_3<Kernel>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  explicit Nearest_distance(const std::vector<Vector3>& points) {
    for (const Vector3& p : points) tree_.insert(Kernel::Point_3(p.x(), p.y(), p.z()));
    tree_.build();
  }
  double operator()(const Vector3& x) const {
    const Search search(tree_, Kernel::Point_3(x.x(), x.y(), x.z()), 1);
    return std::sqrt(search.begin()->second);
  }

 private:
  Search::Tree tree_;
};

/// The boundary of the dilation (offset > 0) or erosion (offset < 0) of fandisk by a ball, sampled exactly:
/// p + offset n for the samples p of the mesh whose signed distance is exactly the offset (Mesh_offset_reference).
/// Closing = erosion of the dilation D, so a closing point x is exact when its distance to the boundary of D is
/// s; an opening point when its distance to the boundary of the erosion is s. Face offsets suffice for that
/// distance: where the nearest boundary point lies on a rounded part of the offset (convex creases of the
/// closing, concave ones of the opening) the face offsets of the samples next to the crease come within
/// (gap / 2)^2 / (2 s) of it, the bias of this reference (about 3e-5 of the diagonal at 0.2 % sampling).
class Offset_boundary_reference {
 public:
  Offset_boundary_reference(const Fandisk& fandisk, const pmorph::Oriented_point_cloud& fine_samples, double offset)
      : boundary_(fandisk.reference.offset_surface_points(fine_samples, offset, 0)), distance_(boundary_) {}
  std::size_t size() const { return boundary_.size(); }
  /// |distance to the offset boundary - s| / diagonal at every point.
  Error_stats error(const std::vector<Vector3>& points, double s, double diagonal) const {
    std::vector<double> e;
    e.reserve(points.size());
    for (const Vector3& x : points) e.push_back(std::abs(distance_(x) - s) / diagonal);
    return error_stats(std::move(e));
  }

 private:
  std::vector<Vector3> boundary_;
  Nearest_distance distance_;
};

/// p99 and max of the distance from points of the exact result to the nearest output point, in spacings.
inline std::pair<double, double> coverage(const std::vector<Vector3>& exact, const std::vector<Vector3>& output,
                                          double spacing) {
  const Nearest_distance nearest(output);
  std::vector<double> d;
  d.reserve(exact.size());
  for (const Vector3& r : exact) d.push_back(nearest(r) / spacing);
  std::sort(d.begin(), d.end());
  if (d.empty()) return {0, 0};
  return {d[std::size_t(0.99 * double(d.size() - 1))], d.back()};
}

inline std::vector<Vector3> positions(const Oriented_points& out) {
  std::vector<Vector3> p;
  p.reserve(out.size());
  for (const auto& [q, n] : out) p.emplace_back(q.x(), q.y(), q.z());
  return p;
}

inline std::string format_stats(const Error_stats& e) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "%.2e | %.2e | %.2e", e.rms, e.p99, e.max);
  return buffer;
}

}  // namespace pmorph_bench

#endif  // PMORPH_BENCHMARK_COMPARISON_COMMON_H
