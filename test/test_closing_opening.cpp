// Closing, opening and chains of operators (Sec. 3.6) against exact answers: gaps between spheres joined
// or not, slots filled or not (voxel-union boxes), a thin fin removed by an opening, creases of a closed
// cube kept by the sampler, and a voxel reference (exact Euclidean distance transform) of a closing and an
// opening computed here.
#include <pmorph/error.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/morphology/close.h>
#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/morphology/open.h>
#include <pmorph/sampling/mesh_sampling.h>
#include <pmorph/sampling/voxel_shape.h>

#include "analytic_surfaces.h"
#include "exact_offset_boundary.h"
#include "mesh_offset_reference.h"
#include "test_data.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/property_map.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <vector>

using namespace pmorph;

namespace {

constexpr double pi = 3.14159265358979323846;

// Fibonacci sampling of a sphere, exact outward normals.
void add_sphere(Oriented_point_cloud& cloud, const Vector3& center, double radius, int n) {
  const double golden = pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (i + 0.5) * 2.0 / n, r = std::sqrt(1 - z * z), t = golden * i;
    const Vector3 u(r * std::cos(t), r * std::sin(t), z);
    cloud.push_back(center + radius * u, u);
  }
}

// Connected components of the graph joining points closer than `radius`.
int count_components(const std::vector<Vector3>& points, double radius) {
  const internal::Neighbor_search search(points);
  std::vector<int> label(points.size(), -1);
  int components = 0;
  std::vector<std::size_t> stack, ball;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (label[seed] >= 0) continue;
    label[seed] = components;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ball.clear();
      search.in_ball(points[i], radius, ball);
      for (std::size_t j : ball)
        if (label[j] < 0) label[j] = components, stack.push_back(j);
    }
    ++components;
  }
  return components;
}

double nearest_distance(const internal::Neighbor_search& search, const Vector3& q) {
  return (search.point(search.nearest(q)) - q).norm();
}

Morphology_sequence_parameters sequence_parameters(double spacing) {
  Morphology_sequence_parameters p;
  p.spacing = spacing;
  p.dense_oversampling = 2;
  return p;
}

Morphological_samples apply(const Oriented_point_cloud& input, Morphology_operation operation, double s,
                            const Morphology_sequence_parameters& parameters,
                            Morphology_sequence_report* out_report = nullptr) {
  Morphological_samples result;
  const Morphology_sequence_report report =
      apply_morphology_sequence(input, {{operation, Ball_element(s)}}, parameters, result);
  EXPECT_EQ(report.status, Morphology_status::success) << report.message;
  for (const Morphology_step_report& step : report.steps)
    std::cout << "  " << to_string(step.side) << ": " << step.input_points << " in, " << step.morphology.number_of_points
              << " dense, " << step.resampled_points << " resampled (" << step.feature_points << " on creases), "
              << step.morphology_seconds << " + " << step.sampler_seconds << " s\n";
  if (out_report) *out_report = report;
  return result;
}

Oriented_point_cloud sample_soup(const Triangle_soup& soup, double spacing) {
  Mesh_sampling_options options;
  options.spacing = spacing;
  return sample_triangle_soup(soup, options);
}

// --- Closing joins spheres closer than 2s, not farther ones (through the CGAL-style range front).
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Oriented_point = std::pair<Kernel::Point_3, Kernel::Vector_3>;

int closed_spheres_components(double gap, double s, double h) {
  Oriented_point_cloud cloud;
  const double r = 0.5, offset = r + gap / 2;
  add_sphere(cloud, Vector3(-offset, 0, 0), r, 1500);
  add_sphere(cloud, Vector3(offset, 0, 0), r, 1500);
  std::vector<Oriented_point> input, output;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vector3 &p = cloud.points[i], &n = cloud.normals[i];
    input.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
  }
  const Morphology_sequence_report report = pmorph::close<CGAL::Parallel_if_available_tag>(
      input, Ball_element(s), std::back_inserter(output),
      pmorph::parameters::spacing(h, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Oriented_point>())
                                         .normal_map(CGAL::Second_of_pair_property_map<Oriented_point>())));
  EXPECT_EQ(report.status, Morphology_status::success) << report.message;
  EXPECT_EQ(report.steps.size(), 2u);
  std::vector<Vector3> points;
  for (const auto& [p, n] : output) points.emplace_back(p.x(), p.y(), p.z());
  // Far from the gap the closing is the spheres themselves.
  double worst = 0;
  for (const Vector3& p : points)
    if (std::abs(p.x()) > offset)
      worst = std::max(worst, std::abs((p - Vector3(std::copysign(offset, p.x()), 0, 0)).norm() - r));
  std::cout << "gap " << gap << ": " << points.size() << " points, far-side error " << worst << '\n';
  EXPECT_LT(worst, 0.25 * h);
  return count_components(points, 3 * h);
}

TEST(Closing, JoinsSpheresCloserThanTwiceTheElement) {
  const double s = 0.1, h = 0.05;
  EXPECT_EQ(closed_spheres_components(0.12, s, h), 1);
}

TEST(Closing, KeepsSpheresFartherThanTwiceTheElementApart) {
  const double s = 0.1, h = 0.05;
  EXPECT_EQ(closed_spheres_components(0.3, s, h), 2);
}

// --- Slots in a box: voxels of 0.1, a box 14 x 4 x 4 with, cut from the top, a slot 1 voxel wide and one
// 4 voxels wide, both 2 deep. A ball of radius 0.1 (2s = 0.2) fills the first (0.1 wide), not the second.
constexpr double voxel = 0.1;
bool slotted_box(int i, int j, int) {
  const bool narrow = i == 3, wide = i >= 8 && i < 12;
  return !(j >= 2 && (narrow || wide));
}

TEST(Closing, FillsSlotsNarrowerThanTwiceTheElement) {
  const Triangle_soup soup = voxel_shape_soup(14, 4, 4, slotted_box, voxel);
  const double h = 0.03, s = 0.1;
  const Oriented_point_cloud input = sample_soup(soup, 0.02);
  const Morphological_samples closed = apply(input, Morphology_operation::closing, s, sequence_parameters(h));
  const internal::Neighbor_search search(closed.cloud.points);
  const double top = 4 * voxel, bottom = 2 * voxel, z = 2 * voxel;
  // Narrow slot (x in [0.3, 0.4]): closed over at the top, nothing left at its bottom.
  EXPECT_LT(nearest_distance(search, Vector3(0.35, top, z)), 1.5 * h);
  EXPECT_GT(nearest_distance(search, Vector3(0.35, bottom, z)), 0.5 * voxel);
  // Wide slot (x in [0.8, 1.2]): open: its bottom is still there, nothing spans its top.
  EXPECT_LT(nearest_distance(search, Vector3(1.0, bottom, z)), 1.5 * h);
  EXPECT_GT(nearest_distance(search, Vector3(1.0, top, z)), voxel);
}

// --- Opening removes a fin thinner than 2s: a slab 8 x 3 x 8 voxels with a fin 1 voxel thick, 3 tall, on
// top. The opening by the ball of radius s = 0.1 is the slab with its convex edges rounded by s (plus a bump
// at the fin's foot at most s - sqrt(s² - (voxel/2)²) ≈ 0.013 high).
bool finned_slab(int i, int j, int k) { return j < 3 || (i == 4 && k >= 1 && k < 7); }
// Fine enough for the PSS to resolve the fin's two sides (1 voxel apart) with its automatic support.
constexpr double fin_input_spacing = 0.0125;

TEST(Opening, RemovesFinsThinnerThanTwiceTheElement) {
  const Triangle_soup soup = voxel_shape_soup(8, 6, 8, finned_slab, voxel);
  const double h = 0.03, s = 0.1;
  const Oriented_point_cloud input = sample_soup(soup, fin_input_spacing);
  const Morphological_samples opened = apply(input, Morphology_operation::opening, s, sequence_parameters(h));
  ASSERT_GT(opened.size(), 0u);
  // The rounded slab: half sides (0.4, 0.15, 0.4) around (0.4, 0.15, 0.4).
  const Vector3 center(0.4, 0.15, 0.4), half(0.4, 0.15, 0.4);
  const double bump = s - std::sqrt(s * s - 0.25 * voxel * voxel);
  double worst = 0, sum = 0, highest = -1;
  for (const Vector3& p : opened.cloud.points) {
    const double d = pmorph_test::box_distance(p - center, half - Vector3::Constant(s)) - s;
    highest = std::max(highest, p.y());
    const bool near_fin_foot = std::abs(p.x() - 0.45) < s && p.y() > 0.2;
    if (near_fin_foot) continue;
    worst = std::max(worst, std::abs(d));
    sum += d * d;
  }
  const double rms = std::sqrt(sum / double(opened.size()));
  std::cout << "opening: " << opened.size() << " points, error max " << worst << " rms " << rms
            << ", highest point " << highest << '\n';
  EXPECT_LT(highest, 3 * voxel + bump + 0.25 * h);  // the fin (up to 0.6) is gone
  EXPECT_LT(worst, 0.5 * h);
  EXPECT_LT(rms, 0.15 * h);
  // The slab is still covered: its top face centre and a bottom corner region have samples.
  const internal::Neighbor_search search(opened.cloud.points);
  EXPECT_LT(nearest_distance(search, Vector3(0.2, 0.3, 0.4)), 1.5 * h);
  EXPECT_LT(nearest_distance(search, Vector3(0.4, 0.0, 0.4)), 1.5 * h);
}

// --- Creases: the closing of a cube by a ball is the cube; with the result passed through Σ, its 12 edges
// are sampled (recall) and every Π_1D* sample lies on one (precision).
double distance_to_cube_edges(const Vector3& p, double a) {
  double best = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis)
    for (int si = -1; si <= 1; si += 2)
      for (int sj = -1; sj <= 1; sj += 2) {
        Vector3 q;
        q[axis] = std::clamp(p[axis], -a, a);
        q[(axis + 1) % 3] = si * a;
        q[(axis + 2) % 3] = sj * a;
        best = std::min(best, (p - q).norm());
      }
  return best;
}

TEST(Closing, KeepsTheCreasesOfACube) {
  const double a = 0.5, s = 0.15, h = 0.04;
  const Triangle_soup soup = voxel_shape_soup(1, 1, 1, [](int, int, int) { return true; }, 2 * a, Vector3::Constant(-a));
  const Oriented_point_cloud input = sample_soup(soup, 0.025);
  Morphology_sequence_parameters parameters = sequence_parameters(h);
  parameters.resample_result = true;
  const Morphological_samples closed = apply(input, Morphology_operation::closing, s, parameters);
  ASSERT_GT(closed.feature_count, 0u);
  double worst_feature = 0;
  for (std::size_t i = 0; i < closed.feature_count; ++i)
    worst_feature = std::max(worst_feature, distance_to_cube_edges(closed.cloud.points[i], a));
  const internal::Neighbor_search search(closed.cloud.points);
  double worst_recall = 1;
  for (int axis = 0; axis < 3; ++axis)
    for (int si = -1; si <= 1; si += 2)
      for (int sj = -1; sj <= 1; sj += 2) {
        int hit = 0;
        const int n = 100;
        for (int t = 0; t < n; ++t) {
          Vector3 q;
          q[axis] = -a + 2 * a * (t + 0.5) / n;
          q[(axis + 1) % 3] = si * a;
          q[(axis + 2) % 3] = sj * a;
          if (nearest_distance(search, q) <= h) ++hit;
        }
        worst_recall = std::min(worst_recall, double(hit) / n);
      }
  std::cout << "closed cube: " << closed.size() << " points, " << closed.feature_count
            << " on creases, farthest from an edge " << worst_feature / h << " spacing, worst edge recall "
            << worst_recall << '\n';
  EXPECT_GE(worst_recall, 0.95);
  EXPECT_LE(worst_feature, 0.5 * h);
}

// --- Voxel reference: exact squared Euclidean distance transform (Felzenszwalb & Huttenlocher) of a
// binary grid, in voxel units², for the cells where `in` is false measured to the nearest true cell.
std::vector<double> distance_transform(const std::vector<char>& in, const std::array<int, 3>& n) {
  const double inf = 1e20;
  std::vector<double> d(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) d[i] = in[i] ? 0 : inf;
  const int longest = std::max({n[0], n[1], n[2]});
  std::vector<double> f(longest), out(longest), z(longest + 1);
  std::vector<int> v(longest);
  const std::array<std::size_t, 3> stride{1, std::size_t(n[0]), std::size_t(n[0]) * n[1]};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3, m = n[axis];
    for (int u = 0; u < n[a1]; ++u)
      for (int w = 0; w < n[a2]; ++w) {
        const std::size_t base = u * stride[a1] + w * stride[a2];
        for (int q = 0; q < m; ++q) f[q] = d[base + q * stride[axis]];
        int k = 0;
        v[0] = 0, z[0] = -inf, z[1] = inf;
        for (int q = 1; q < m; ++q) {
          double sct = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
          while (sct <= z[k]) {
            --k;
            sct = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
          }
          ++k;
          v[k] = q, z[k] = sct, z[k + 1] = inf;
        }
        k = 0;
        for (int q = 0; q < m; ++q) {
          while (z[k + 1] < q) ++k;
          out[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
        }
        for (int q = 0; q < m; ++q) d[base + q * stride[axis]] = out[q];
      }
  }
  return d;
}

struct Voxel_reference {
  std::array<int, 3> n{};
  Vector3 origin;
  double cell = 0;
  std::vector<double> signed_distance;  // at cell centres, negative inside

  double at(const Vector3& p) const {  // trilinear
    const Vector3 g = (p - origin) / cell - Vector3::Constant(0.5);
    std::array<int, 3> i0;
    Vector3 t;
    for (int a = 0; a < 3; ++a) {
      i0[a] = std::clamp(int(std::floor(g[a])), 0, n[a] - 2);
      t[a] = std::clamp(g[a] - i0[a], 0.0, 1.0);
    }
    double value = 0;
    for (int c = 0; c < 8; ++c) {
      const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
      const double w = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
      value += w * signed_distance[(i0[0] + dx) + std::size_t(n[0]) * ((i0[1] + dy) + std::size_t(n[1]) * (i0[2] + dz))];
    }
    return value;
  }
};

// A grid of `cell`-sized cells covering [lo - margin, hi + margin]; `shape` marks the cells of the input.
struct Voxel_grid {
  std::array<int, 3> n{};
  Vector3 origin;
  double cell = 0;
  std::vector<char> shape;
  std::size_t index(int i, int j, int k) const { return i + std::size_t(n[0]) * (j + std::size_t(n[1]) * k); }
  Vector3 center(int i, int j, int k) const { return origin + (Vector3(i, j, k) + Vector3::Constant(0.5)) * cell; }
};

Voxel_grid empty_grid(const Vector3& lo, const Vector3& hi, double cell, double margin) {
  Voxel_grid g;
  g.cell = cell;
  g.origin = lo - Vector3::Constant(margin);
  for (int a = 0; a < 3; ++a) g.n[a] = int(std::ceil((hi[a] - lo[a] + 2 * margin) / cell));
  g.shape.assign(std::size_t(g.n[0]) * g.n[1] * g.n[2], 0);
  return g;
}

// The closing (or opening) of the union of the grid's cells by a ball of radius s: closing =
// {x : d(x, outside of the dilation) >= s}, opening the dual; signed distance of the result at cell centres.
Voxel_reference voxel_closing_or_opening(const Voxel_grid& grid, double s, bool closing) {
  Voxel_reference r;
  r.cell = grid.cell;
  r.origin = grid.origin;
  r.n = grid.n;
  const double cell = grid.cell;
  const std::size_t count = grid.shape.size();
  // A cell centre whose centre-to-centre distance D to the nearest cell of a union of cells has D - 1/2 <= s
  // (in cells) is within s of that union: exact along the axes, within 0.37 cell elsewhere. (Comparing D
  // itself with s put the result's faces one cell off: the erosion step one cell too far out.)
  const double reach = (s / cell + 0.5) * (s / cell + 0.5);
  // Closing: dilate the shape (cells within s of it), then erode (cells at least s from the outside).
  // Opening: the same on the complement.
  std::vector<char> first(count), result(count), complement(count);
  for (std::size_t i = 0; i < count; ++i) complement[i] = !grid.shape[i];
  const std::vector<double> d1 = distance_transform(closing ? grid.shape : complement, r.n);
  for (std::size_t i = 0; i < count; ++i) first[i] = d1[i] > reach;  // outside of the dilation (of the erosion's complement)
  const std::vector<double> d2 = distance_transform(first, r.n);
  for (std::size_t i = 0; i < count; ++i) result[i] = closing ? d2[i] > reach : d2[i] <= reach;
  // Signed distance at cell centres, from the two transforms of the result (half a cell at the interface).
  std::vector<char> outside(count);
  for (std::size_t i = 0; i < count; ++i) outside[i] = !result[i];
  const std::vector<double> to_inside = distance_transform(result, r.n), to_outside = distance_transform(outside, r.n);
  r.signed_distance.resize(count);
  for (std::size_t i = 0; i < count; ++i)
    r.signed_distance[i] = (result[i] ? -(std::sqrt(to_outside[i]) - 0.5) : std::sqrt(to_inside[i]) - 0.5) * cell;
  return r;
}

// The union of voxels of size `voxel` given by `filled`, on cells nesting in the voxels (exact).
Voxel_reference voxel_closing_or_opening(int nx, int ny, int nz, bool (*filled)(int, int, int), double s,
                                         double cell, double margin, bool closing) {
  Voxel_grid g = empty_grid(Vector3::Zero(), Vector3(nx, ny, nz) * voxel, cell, margin);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const Vector3 c = g.center(i, j, k);
        const int vi = int(std::floor(c.x() / voxel)), vj = int(std::floor(c.y() / voxel)), vk = int(std::floor(c.z() / voxel));
        g.shape[g.index(i, j, k)] = vi >= 0 && vj >= 0 && vk >= 0 && vi < nx && vj < ny && vk < nz && filled(vi, vj, vk);
      }
  return voxel_closing_or_opening(g, s, closing);
}

void compare_with_voxels(Morphology_operation operation, bool (*shape)(int, int, int), int nx, int ny, int nz,
                         double input_spacing) {
  const double s = 0.1, h = 0.03, cell = voxel / 12;  // cells nest in the voxels: the grid shape is exact
  const Triangle_soup soup = voxel_shape_soup(nx, ny, nz, shape, voxel);
  const Oriented_point_cloud input = sample_soup(soup, input_spacing);
  const Morphological_samples result = apply(input, operation, s, sequence_parameters(h));
  ASSERT_GT(result.size(), 0u);
  const Voxel_reference reference =
      voxel_closing_or_opening(nx, ny, nz, shape, s, cell, 2 * s, operation == Morphology_operation::closing);
  std::vector<double> errors;
  for (const Vector3& p : result.cloud.points) errors.push_back(std::abs(reference.at(p)));
  std::sort(errors.begin(), errors.end());
  const double rms = std::sqrt(std::inner_product(errors.begin(), errors.end(), errors.begin(), 0.0) / errors.size());
  const double p99 = errors[std::size_t(0.99 * (errors.size() - 1))];
  std::cout << to_string(operation) << " vs voxel reference (cell " << cell << "): " << result.size()
            << " points, error rms " << rms << " p99 " << p99 << " max " << errors.back() << " (spacing " << h
            << ")\n";
  // The reference itself is exact to about half a cell.
  EXPECT_LT(rms, 0.1 * h + cell);
  EXPECT_LT(p99, 0.3 * h + cell);
}

TEST(Closing, MatchesAVoxelReference) { compare_with_voxels(Morphology_operation::closing, slotted_box, 14, 4, 4, 0.02); }
TEST(Opening, MatchesAVoxelReference) { compare_with_voxels(Morphology_operation::opening, finned_slab, 8, 6, 8, fin_input_spacing); }

// --- fandisk (CGAL data): flat and curved parts, convex and concave creases. CI sizes: input spacing 1 % of
// the diagonal, ball s = 4 %, σ_p = 1 %, voxel cells σ_p / 2.5.
constexpr double fandisk_s = 0.04, fandisk_h = 0.01, fandisk_input = 0.01, fandisk_cell = fandisk_h / 2.5;

struct Fandisk {
  Triangle_mesh mesh;
  Oriented_point_cloud input;
  double diagonal = 0;
  Vector3 lo, hi;
};

Fandisk load_fandisk(const std::string& path) {
  Fandisk f;
  f.mesh = read_triangle_mesh(path);
  f.lo = Vector3::Constant(std::numeric_limits<double>::infinity());
  f.hi = -f.lo;
  for (auto v : f.mesh.vertices()) {
    const auto& p = f.mesh.point(v);
    const Vector3 q(p.x(), p.y(), p.z());
    f.lo = f.lo.cwiseMin(q), f.hi = f.hi.cwiseMax(q);
  }
  f.diagonal = (f.hi - f.lo).norm();
  Mesh_sampling_options options;
  options.spacing_fraction = fandisk_input;
  f.input = sample_triangle_mesh(f.mesh, options);
  return f;
}

// Marks the cells inside the mesh: parity of the crossings of a segment along z through each column of cell
// centres (AABB tree), nudged off the centres by an irrational fraction of a cell so that it meets no edge.
int voxelize(const Triangle_mesh& mesh, Voxel_grid& g) {
  using K = CGAL::Epick;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Triangle_mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  const Tree tree(faces(mesh).first, faces(mesh).second, mesh);
  int odd_columns = 0;
  std::vector<Tree::Intersection_and_primitive_id<K::Segment_3>::Type> crossings;
  std::vector<double> z;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) {
      const Vector3 c = g.center(i, j, 0) + Vector3(std::sqrt(2.0), std::sqrt(3.0), 0) * (1e-3 * g.cell);
      const double z0 = g.origin.z() - g.cell, z1 = g.origin.z() + (g.n[2] + 1) * g.cell;
      crossings.clear();
      tree.all_intersections(K::Segment_3(K::Point_3(c.x(), c.y(), z0), K::Point_3(c.x(), c.y(), z1)),
                             std::back_inserter(crossings));
      z.clear();
      for (const auto& x : crossings)
        if (const K::Point_3* q = boost::get<K::Point_3>(&x.first)) z.push_back(q->z());
      std::sort(z.begin(), z.end());
      if (z.size() % 2) {
        ++odd_columns;
        continue;
      }
      for (std::size_t m = 0; m < z.size(); m += 2)
        for (int k = 0; k < g.n[2]; ++k) {
          const double zc = g.center(i, j, k).z();
          if (zc > z[m] && zc < z[m + 1]) g.shape[g.index(i, j, k)] = 1;
        }
    }
  return odd_columns;
}

Voxel_reference fandisk_reference(const Fandisk& f, bool closing) {
  const double s = fandisk_s * f.diagonal;
  Voxel_grid g = empty_grid(f.lo, f.hi, fandisk_cell * f.diagonal, 2 * s);
  EXPECT_EQ(voxelize(f.mesh, g), 0);
  return voxel_closing_or_opening(g, s, closing);
}

// The mesh's sharp edges (normals more than `min_angle` apart), cut into creases: chains of edges joined at
// vertices where exactly two sharp edges meet.
struct Crease_edge {
  Vector3 a, b;
  Vector3 n1, n2;  // outward normals of the two faces
  bool convex = false;
  int crease = 0;
};

std::vector<Crease_edge> sharp_edges(const Triangle_mesh& mesh, double min_angle) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  auto point = [&](Triangle_mesh::Vertex_index v) {
    const auto& p = mesh.point(v);
    return Vector3(p.x(), p.y(), p.z());
  };
  auto normal = [&](Triangle_mesh::Face_index f) {
    const auto n = PMP::compute_face_normal(f, mesh);
    return Vector3(n.x(), n.y(), n.z());
  };
  std::vector<Crease_edge> edges;
  std::vector<std::array<std::uint32_t, 2>> ends;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e), o = mesh.opposite(h);
    if (mesh.is_border(h) || mesh.is_border(o)) continue;
    const Vector3 n1 = normal(mesh.face(h)), n2 = normal(mesh.face(o));
    if (n1.dot(n2) > std::cos(min_angle)) continue;
    Crease_edge c;
    c.a = point(mesh.source(h)), c.b = point(mesh.target(h));
    c.n1 = n1, c.n2 = n2;
    // Convex when the far vertex of the second face is behind the first face's plane.
    c.convex = (point(mesh.target(mesh.next(o))) - c.a).dot(n1) < 0;
    edges.push_back(c);
    ends.push_back({std::uint32_t(mesh.source(h)), std::uint32_t(mesh.target(h))});
  }
  std::vector<int> degree(mesh.number_of_vertices(), 0);
  for (const auto& e : ends) ++degree[e[0]], ++degree[e[1]];
  std::vector<int> parent(edges.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int i) { return parent[i] == i ? i : parent[i] = find(parent[i]); };
  std::vector<int> first_at(mesh.number_of_vertices(), -1);
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::uint32_t v : ends[i]) {
      if (degree[v] != 2) continue;
      if (first_at[v] < 0) first_at[v] = int(i);
      else parent[find(int(i))] = find(first_at[v]);
    }
  for (std::size_t i = 0; i < edges.size(); ++i) edges[i].crease = find(int(i));
  return edges;
}

// Whether a point q of a mesh edge lies on the boundary of the exact closing by a ball of radius s: some ball
// of radius s touches the mesh at q from outside without containing any other mesh point, i.e. its centre
// q + s u, u on the arc of q's normal cone (between the two face normals), is at distance s from the mesh
// (AABB tree; 17 directions along the arc). A concave edge point has no such ball (the closing fills it), nor
// has a convex one next to a filled concavity. The voxel closing cannot decide this at a convex edge: its
// boundary lies up to half a cell off each face there, so up to sqrt(2)/2 cell = 0.28 σ_p off a right-angled
// edge the closing keeps.
class Exact_closing_edges {
 public:
  Exact_closing_edges(const Triangle_mesh& mesh, double s) : tree_(faces(mesh).first, faces(mesh).second, mesh), s_(s) {
    tree_.accelerate_distance_queries();
  }
  bool kept(const Vector3& q, const Crease_edge& e) const {
    constexpr int arc = 16;
    for (int k = 0; k <= arc; ++k) {
      const Vector3 c = q + s_ * (double(arc - k) * e.n1 + double(k) * e.n2).normalized();
      if (std::sqrt(tree_.squared_distance(K::Point_3(c.x(), c.y(), c.z()))) >= s_ * (1 - 1e-9)) return true;
    }
    return false;
  }

 private:
  using K = CGAL::Epick;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_face_graph_triangle_primitive<Triangle_mesh>>>;
  Tree tree_;
  double s_;
};

// Points every `step` along the edges, with their edge.
std::vector<std::pair<Vector3, std::size_t>> points_on(const std::vector<Crease_edge>& edges, double step) {
  std::vector<std::pair<Vector3, std::size_t>> out;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const int n = std::max(1, int(std::ceil((edges[i].b - edges[i].a).norm() / step)));
    for (int t = 0; t < n; ++t) out.push_back({edges[i].a + (edges[i].b - edges[i].a) * ((t + 0.5) / n), i});
  }
  return out;
}

struct Reference_errors {
  double rms = 0, p99 = 0, max = 0;
};

Reference_errors errors_against(const Voxel_reference& reference, const std::vector<Vector3>& points) {
  std::vector<double> e;
  for (const Vector3& p : points) e.push_back(std::abs(reference.at(p)));
  std::sort(e.begin(), e.end());
  Reference_errors r;
  r.rms = std::sqrt(std::inner_product(e.begin(), e.end(), e.begin(), 0.0) / double(e.size()));
  r.p99 = e[std::size_t(0.99 * double(e.size() - 1))];
  r.max = e.back();
  return r;
}

// The closing of fandisk by a ball, passed through Σ (so its crease samples Π_1D* come first).
struct Fandisk_closing {
  Fandisk f;
  double s = 0, h = 0;
  Morphological_samples closed;
};

// Computed once and shared by the tests below (the closing is the slow part of each).
const Fandisk_closing& fandisk_closing(const std::string& path) {
  static const Fandisk_closing c = [&] {
    Fandisk_closing r;
    r.f = load_fandisk(path);
    r.s = fandisk_s * r.f.diagonal, r.h = fandisk_h * r.f.diagonal;
    Morphology_sequence_parameters parameters = sequence_parameters(r.h);
    parameters.resample_result = true;
    r.closed = apply(r.f.input, Morphology_operation::closing, r.s, parameters);
    return r;
  }();
  return c;
}

// Against the voxel closing: accuracy, and the creases it keeps (recall; precision below).
TEST(Closing, FandiskKeepsItsCreasesAndMatchesAVoxelReference) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const Fandisk_closing& c = fandisk_closing(path);
  const Fandisk& f = c.f;
  const double s = c.s, h = c.h;
  const Morphological_samples& closed = c.closed;
  ASSERT_GT(closed.feature_count, 0u);
  const Voxel_reference reference = fandisk_reference(f, true);
  const double cell = reference.cell;

  const Reference_errors e = errors_against(reference, closed.cloud.points);
  std::cout << "fandisk closing (input " << f.input.size() << ", s " << s << ", spacing " << h << ", cell " << cell
            << "): " << closed.size() << " points, " << closed.feature_count << " on creases; vs voxels: rms " << e.rms / h
            << " p99 " << e.p99 / h << " max " << e.max / h << " spacing\n";
  EXPECT_LT(e.rms, 0.1 * h + cell);
  EXPECT_LT(e.p99, 0.3 * h + cell);

  // Exact creases: sharp convex edges (> 30°) the exact closing keeps (Exact_closing_edges: concave creases
  // and the convex ones next to a filled concavity are not kept).
  const internal::Neighbor_search all(closed.cloud.points);
  const Exact_closing_edges exact(f.mesh, s);
  const std::vector<Crease_edge> edges = sharp_edges(f.mesh, 30 * pi / 180);
  std::map<int, std::pair<int, int>> recall;  // crease -> (kept points, points with a sample within h)
  for (const auto& [q, i] : points_on(edges, 0.25 * h)) {
    if (!edges[i].convex || !exact.kept(q, edges[i])) continue;
    auto& r = recall[edges[i].crease];
    ++r.first;
    if (nearest_distance(all, q) <= h) ++r.second;
  }
  double worst_recall = 1;
  int creases = 0;
  for (const auto& [crease, r] : recall) {
    if (r.first < 12) continue;  // pieces shorter than 3 spacings: too short to speak of a crease
    ++creases;
    worst_recall = std::min(worst_recall, double(r.second) / r.first);
  }
  std::cout << "  " << creases << " kept creases, worst recall " << worst_recall << "\n";
  EXPECT_GE(creases, 5);
  EXPECT_GE(worst_recall, 0.95);
}

// Precision of Π_1D*: every crease sample within 0.5 spacing of an exact crease of the closing, i.e. of a
// sharp mesh edge (> 20°) the exact closing keeps (Exact_closing_edges). The voxel closing decided "kept"
// until 2026-12-13 (|voxel distance| <= 0.2 spacing at the edge): it dropped the convex top edge near
// (0.46, 0.256, -0.02), where the voxel boundary lies 0.25 spacing off the mesh, and the crease sample Σ
// puts 0.04 spacing from that edge counted as 4.4 spacings off.
TEST(Closing, FandiskCreaseSamplesLieOnKeptEdges) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const Fandisk_closing& c = fandisk_closing(path);
  const double h = c.h;
  const Morphological_samples& closed = c.closed;
  ASSERT_GT(closed.feature_count, 0u);
  const Exact_closing_edges exact(c.f.mesh, c.s);
  const std::vector<Crease_edge> edges = sharp_edges(c.f.mesh, 20 * pi / 180);
  std::vector<Vector3> kept;
  for (const auto& [q, i] : points_on(edges, 0.05 * h))
    if (exact.kept(q, edges[i])) kept.push_back(q);
  ASSERT_FALSE(kept.empty());
  const internal::Neighbor_search on_creases(kept);
  double worst_feature = 0;
  for (std::size_t i = 0; i < closed.feature_count; ++i)
    worst_feature = std::max(worst_feature, nearest_distance(on_creases, closed.cloud.points[i]));
  std::cout << "  " << closed.feature_count << " crease samples, the farthest " << worst_feature / h
            << " spacing from a sharp edge the exact closing keeps\n";
  EXPECT_LE(worst_feature, 0.5 * h);
}

// The smooth parts of the exact closing that lie on the mesh, with their area: mesh points farther than
// `margin` from every sharp edge where the exact closing keeps the mesh, i.e. an empty ball of radius s
// touches it there from outside (the ball centred at q + s n is at distance s from the mesh). Σ's density is
// adaptive by design (Eq. 18: where the element centre moves faster than the point, on the closing's convex
// fillets, it samples more densely), so a hexagonal radius "for that density" needs parts of one density:
// the region is split into planar parts (every mesh face within `margin` of the point, in the box of
// half-side `margin`, has its normal within 5° of the point's), where the centre moves with the point and
// the density is uniform, and the rest (curved). The area is integrated over stratified points of every face
// (centroids of an m x m subdivision, each standing for 1/m² of its face); a sample belongs to the part its
// foot on the mesh belongs to.
class Closing_smooth_region {
 public:
  enum Part { none = 0, planar = 1, curved = 2 };
  Closing_smooth_region(const Triangle_mesh& mesh, double s, const std::vector<Vector3>& edge_points, double margin,
                        double step)
      : mesh_(mesh), tree_(faces(mesh).first, faces(mesh).second, mesh), edges_(edge_points), s_(s), margin_(margin) {
    tree_.accelerate_distance_queries();
    for (auto f : mesh.faces()) {
      std::array<Vector3, 3> v;
      int k = 0;
      for (auto u : vertices_around_face(mesh.halfedge(f), mesh)) v[k++] = to_vector(mesh.point(u));
      const Vector3 e1 = v[1] - v[0], e2 = v[2] - v[0];
      const double face_area = 0.5 * e1.cross(e2).norm();
      const double longest = std::max({e1.norm(), e2.norm(), (v[2] - v[1]).norm()});
      const int m = std::max(1, int(std::ceil(longest / step)));
      const Vector3 n = normal(f);
      std::array<int, 3> inside{};
      for (int i = 0; i < m; ++i)
        for (int j = 0; i + j < m; ++j) {
          ++inside[part(v[0] + ((i + 1.0 / 3) * e1 + (j + 1.0 / 3) * e2) / m, n)];
          if (i + j + 1 < m) ++inside[part(v[0] + ((i + 2.0 / 3) * e1 + (j + 2.0 / 3) * e2) / m, n)];
        }
      for (int c = 1; c < 3; ++c) area_[c] += face_area * inside[c] / (double(m) * m);
    }
    // Convex edges of the part: across one of dihedral angle θ the exact closing keeps the crease and its
    // element centre q + s n sweeps an arc s θ long at a fixed point.
    for (auto e : mesh.edges()) {
      const auto h = mesh.halfedge(e), o = mesh.opposite(h);
      if (mesh.is_border(h) || mesh.is_border(o)) continue;
      const Vector3 a = to_vector(mesh.point(mesh.source(h))), b = to_vector(mesh.point(mesh.target(h)));
      const Vector3 n1 = normal(mesh.face(h)), n2 = normal(mesh.face(o));
      if ((to_vector(mesh.point(mesh.target(mesh.next(o)))) - a).dot(n1) >= 0) continue;  // flat or concave
      const Part p = part(0.5 * (a + b), n1);
      if (p != none && part(0.5 * (a + b), n2) == p)
        sweep_[p] += (b - a).norm() * std::acos(std::clamp(n1.dot(n2), -1.0, 1.0));
    }
  }
  double area(Part p) const { return area_[p]; }
  // The area of the part in the 6D metric of Σ (Eq. 17-18: (x / σ_p, c*(x) / σ_c), c*(x) = x + s n(x) where
  // the exact closing keeps the mesh), in units of that metric: a face's piece of area A maps to a plane
  // patch of area A (1 / σ_p² + 1 / σ_c²); a convex edge of length L and angle θ adds the strip its centres
  // sweep at fixed positions, L sqrt(1 / σ_p² + 1 / σ_c²) times s θ / σ_c.
  double area_6d(Part p, double spacing, double centroid_scale) const {
    const double k = 1 / (spacing * spacing) + 1 / (centroid_scale * centroid_scale);
    return area_[p] * k + sweep_[p] * std::sqrt(k) * s_ / centroid_scale;
  }
  // The part of the point of the mesh nearest to p (none when farther than max_offset).
  Part part_of(const Vector3& p, double max_offset) const {
    const auto foot = tree_.closest_point_and_primitive(K::Point_3(p.x(), p.y(), p.z()));
    const Vector3 q = to_vector(foot.first);
    return (q - p).norm() <= max_offset ? part(q, normal(foot.second)) : none;
  }

 private:
  using K = CGAL::Epick;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_face_graph_triangle_primitive<Triangle_mesh>>>;
  static Vector3 to_vector(const K::Point_3& p) { return Vector3(p.x(), p.y(), p.z()); }
  Vector3 normal(Triangle_mesh::Face_index f) const {
    const auto n = CGAL::Polygon_mesh_processing::compute_face_normal(f, mesh_);
    return Vector3(n.x(), n.y(), n.z());
  }
  Part part(const Vector3& q, const Vector3& n) const {
    if (nearest_distance(edges_, q) < margin_) return none;
    const Vector3 c = q + s_ * n;
    if (tree_.squared_distance(K::Point_3(c.x(), c.y(), c.z())) < s_ * s_ * (1 - 1e-9)) return none;
    const CGAL::Bbox_3 box(q.x() - margin_, q.y() - margin_, q.z() - margin_, q.x() + margin_, q.y() + margin_,
                           q.z() + margin_);
    std::vector<Triangle_mesh::Face_index> near;
    tree_.all_intersected_primitives(box, std::back_inserter(near));
    for (auto f : near)
      if (normal(f).dot(n) < std::cos(5 * pi / 180)) return curved;
    return planar;
  }
  const Triangle_mesh& mesh_;
  Tree tree_;
  internal::Neighbor_search edges_;
  double s_, margin_;
  std::array<double, 3> area_{}, sweep_{};  // per part: area, Σ L θ over its convex edges
};

// Blue noise on the smooth parts of the closing (issue 4 §3), measured as the sampler's own tests measure it
// (Lagae & Dutré 2008): the minimum nearest-neighbour distance of a part's Π_2D* samples over the
// hexagonal-packing radius sqrt(2 A / (sqrt(3) N)) of their number N on the part's area A, and the mean
// nearest-neighbour distance over the same radius. Smooth parts: the mesh where the exact closing keeps it,
// farther than 2 spacings from every sharp edge (> 30°), planar or curved (Closing_smooth_region).
//
// "For that density": Σ is a Poisson-disk sampling in the 6D metric of Eq. 17-18 (positions / σ_p, element
// centres / σ_c, σ_c = s as the sequence sets it), so its density is uniform in that metric, not in space.
// On the planar parts the two agree (c* = x + s n moves with x: the 6D metric is the 3D one scaled by
// sqrt(1 + (σ_p / σ_c)²)), so the 3D figure is bounded there. Fandisk's curved parts are faceted at the
// spacing: its convex top is strips about one spacing wide meeting at 20-25° edges (160 spacings of convex
// edges of 20-30° and 100 of 10-15° in the curved part, none above 5° in the planar one), and across each the
// exact closing's centre jumps by s θ (1.6 spacings at 22°) while the position does not move: Σ packs
// samples closer in space there by design. Of the 12 closest 3D pairs of the curved part (0.91-0.97
// spacing, all at least 1.0 apart in 6D), 8 straddle a mesh edge of 11-23° (within 0.35 spacing of it), 3
// lie 1.6-2.6 spacings from an 80° crease (normals rounded by the PSS), and in one the normals differ by 15°
// where the mesh's dihedral angles stay below 3° (measured 2026-12-13 16:15 UTC from this test's samples,
// against the mesh's dihedral angles). So the curved parts are measured in the 6D metric:
// nearest neighbours by the 6D distance of the samples (their positions and centres), the area in that
// metric computed from the mesh (Closing_smooth_region::area_6d: the faces plus the strips the centres sweep
// at the convex edges), independent of Σ. In that metric Σ's minimum distance is its radius 1 by
// construction, so the figure measures how many samples Σ fits at that radius on the exact area, as the 3D
// figure does on a plane. Both parts are bounded in 6D, the planar ones in 3D too; the curved parts' 3D
// figure is reported.
// Measured 2026-12-13 16:10 UTC (load 13.8): planar parts 0.673 / 0.832 in 3D, 0.672 / 0.831 in 6D (2364
// samples); curved parts 0.623 / 0.813 in 3D, 0.6503 / 0.799 in 6D (1075 samples on 1982 spacing², 2202
// in 6D: 2105 from the faces, 97 from the edge strips; the bound holds by 3·10⁻⁴, deterministic; reading
// the same part as a smooth surface instead, its curvature fitted to the face normals within 2 spacings,
// gives 2117 in 6D and 0.663). Before Σ's continuous relaxation, in 3D: 0.646 / 0.809 and 0.590 / 0.789.
// The earlier figures (0.584 at be42e4c, 0.437 at e565550) came from a per-sample density
// counted in a ball of 2 spacings (about 7 samples): that estimator reads 0.629 on the cube faces
// test_morphological_sampler measures at 0.734 by N and A, so it was replaced.
TEST(Closing, FandiskClosingIsBlueNoiseOnSmoothParts) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const Fandisk_closing& c = fandisk_closing(path);
  const double h = c.h, sigma_c = c.s;
  const Morphological_samples& closed = c.closed;
  const internal::Neighbor_search all(closed.cloud.points);
  std::vector<Vector3> edge_points;
  for (const auto& [q, i] : points_on(sharp_edges(c.f.mesh, 30 * pi / 180), 0.1 * h)) edge_points.push_back(q);
  const Closing_smooth_region region(c.f.mesh, c.s, edge_points, 2 * h, 0.25 * h);
  std::array<std::vector<double>, 3> nn, nn6;  // per part: 3D distances, 6D distances (units of σ_p)
  std::vector<std::size_t> nearest;
  std::vector<double> d2;
  for (std::size_t i = closed.feature_count; i < closed.size(); ++i) {
    const Vector3& p = closed.cloud.points[i];
    const Vector3& ci = closed.centroids[i];
    all.k_nearest(p, 2, nearest, d2);
    const Closing_smooth_region::Part part = region.part_of(p, 0.5 * h);
    nn[part].push_back(std::sqrt(d2.back()));
    // Every sample farther than 2.5 σ_p in space is farther than 2.5 in 6D: the ball holds the 6D nearest.
    double best = 2.5 * 2.5;
    all.for_each_in_ball(p, 2.5 * h, [&](std::size_t j, double dj2) {
      if (j != i)
        best = std::min(best, dj2 / (h * h) + (closed.centroids[j] - ci).squaredNorm() / (sigma_c * sigma_c));
    });
    nn6[part].push_back(std::sqrt(best));
  }
  auto figures = [](const std::vector<double>& d, double area) {
    const double r_hex = std::sqrt(2 * area / (std::sqrt(3.0) * double(d.size())));
    return std::array<double, 2>{*std::min_element(d.begin(), d.end()) / r_hex,
                                 std::accumulate(d.begin(), d.end(), 0.0) / double(d.size()) / r_hex};
  };
  std::array<std::array<double, 2>, 3> in_3d{}, in_6d{};
  for (int part : {1, 2}) {
    const auto p = Closing_smooth_region::Part(part);
    ASSERT_GT(nn[part].size(), 1000u);
    in_3d[part] = figures(nn[part], region.area(p));
    in_6d[part] = figures(nn6[part], region.area_6d(p, h, sigma_c));
    std::cout << "  blue noise on the " << (part == 1 ? "planar" : "curved") << " smooth parts (" << nn[part].size()
              << " samples, area " << region.area(p) / (h * h) << " spacing², " << region.area_6d(p, h, sigma_c)
              << " in 6D): relative radius " << in_3d[part][0] << " in 3D, " << in_6d[part][0]
              << " in 6D; mean nearest-neighbour ratio " << in_3d[part][1] << " in 3D, " << in_6d[part][1]
              << " in 6D\n";
  }
  EXPECT_GE(in_3d[1][0], 0.65);
  EXPECT_GE(in_6d[1][0], 0.65);
  EXPECT_GE(in_6d[2][0], 0.65);
}

// The exact opening of a closed mesh I by a ball of radius s: with E = {x inside I : d(x, I) >= s} the
// erosion, ∂O = {x outside E : d(x, ∂E) = s}, and |d(x, ∂E) - s| is the error of a point x outside E (unit
// gradient there); a point inside E is at least s off (d + s). ∂E is sampled exactly (exact_offset_boundary.h,
// as benchmark/bench_closing_opening.cpp does).
//
// Why not the voxel opening the closing is checked against: the erosion of fandisk at this s has thin sheets
// (the top sheet at y = 0.197 thins out towards z = -0.35), and a voxel erosion loses the part of a sheet
// thinner than its cell, so its opening stops short there. Measured at 6424291 (2026-12-13 09:57 UTC, load 17): the
// voxel reference put pmorph's opening 1.15 σ_p off at p99 and 2.19 σ_p at most, all of the worst 40 points
// in that region (x 0.13-0.31, y 0.19-0.24, z -0.36 to -0.41); there the exact error below is at most 0.43
// σ_p, and the voxel figure depends on the grid, not on pmorph: a grid over the same region shifted by a
// fraction of a cell gave 3.16 σ_p at cells σ_p / 2.5 and 1.66 σ_p at σ_p / 5, at the same points.
class Exact_opening {
 public:
  Exact_opening(const Triangle_mesh& mesh, double s, double delta)
      : reference_(mesh), s_(s), boundary_(pmorph_test::exact_offset_boundary(mesh, s, pmorph_test::Offset_side::inward, delta)), search_(boundary_) {}
  double error(const Vector3& x) const {
    const double to_boundary = nearest_distance(search_, x);
    return reference_.signed_distance(x) > -s_ ? std::abs(to_boundary - s_) : to_boundary + s_;
  }
  std::size_t boundary_samples() const { return boundary_.size(); }

 private:
  pmorph_test::Mesh_offset_reference reference_;
  double s_;
  std::vector<Vector3> boundary_;
  internal::Neighbor_search search_;
};

TEST(Opening, FandiskMatchesTheExactOpening) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const Fandisk f = load_fandisk(path);
  const double s = fandisk_s * f.diagonal, h = fandisk_h * f.diagonal;
  const Morphological_samples opened = apply(f.input, Morphology_operation::opening, s, sequence_parameters(h));
  ASSERT_GT(opened.size(), 0u);
  const Exact_opening exact(f.mesh, s, 0.25 * h);
  std::vector<double> e;
  for (const Vector3& p : opened.cloud.points) e.push_back(exact.error(p));
  std::sort(e.begin(), e.end());
  const double rms = std::sqrt(std::inner_product(e.begin(), e.end(), e.begin(), 0.0) / double(e.size()));
  const double p99 = e[std::size_t(0.99 * double(e.size() - 1))];
  std::cout << "fandisk opening (input " << f.input.size() << ", s " << s << ", spacing " << h << "): " << opened.size()
            << " points; vs the exact opening (" << exact.boundary_samples() << " samples of the erosion's boundary): rms "
            << rms / h << " p99 " << p99 / h << " max " << e.back() / h << " spacing\n";
  // The voxel comparisons' bounds without their allowance for the reference (a cell): this one is exact.
  EXPECT_LT(rms, 0.1 * h);
  EXPECT_LT(p99, 0.3 * h);
}

// --- Sequences: deterministic for a seed, cancellable, clear errors.
TEST(Sequence, IsDeterministicAndCancellable) {
  Oriented_point_cloud cloud;
  add_sphere(cloud, Vector3::Zero(), 0.5, 1500);
  Morphology_sequence_parameters parameters = sequence_parameters(0.06);
  const Morphology_sequence chain{{Morphology_operation::dilation, Cube_element(0.1)},
                                  {Morphology_operation::erosion, Ball_element(0.1)}};
  Morphological_samples a, b;
  apply_morphology_sequence(cloud, chain, parameters, a);
  parameters.parallel = false;
  apply_morphology_sequence(cloud, chain, parameters, b);
  ASSERT_GT(a.size(), 0u);
  EXPECT_EQ(a.cloud.points, b.cloud.points);
  EXPECT_EQ(a.cloud.normals, b.cloud.normals);

  double last = -1;
  bool monotone = true;
  parameters.callback = [&](double t) {
    monotone = monotone && t >= last - 1e-12;
    last = t;
    return t < 0.5;
  };
  Morphological_samples c;
  const Morphology_sequence_report report = apply_morphology_sequence(cloud, chain, parameters, c);
  EXPECT_EQ(report.status, Morphology_status::cancelled);
  EXPECT_EQ(c.size(), 0u);
  EXPECT_TRUE(monotone);

  EXPECT_THROW(apply_morphology_sequence(cloud, {}, parameters, c), Parameter_error);
  parameters.spacing = -1;
  EXPECT_THROW(apply_morphology_sequence(cloud, chain, parameters, c), Parameter_error);
  EXPECT_THROW(morphology_operation_from_string("dilatation"), Parameter_error);
}

}  // namespace

