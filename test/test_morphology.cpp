// Dilation and erosion (Sec. 3.3-3.4) against closed-form results: every output point is checked with the
// exact distance function of the expected shape, and the expected surface must be covered.
#include <pmorph/morphology/morphological_projection.h>
#include <pmorph/morphology/morphology_sampling.h>

#include <pmorph/internal/neighbor_search.h>

#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "analytic_surfaces.h"
#include "mesh_offset_reference.h"
#include "test_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <random>

using namespace pmorph;
using pmorph_test::Analytic_surface;

namespace {

struct Check {
  double max_error = 0, rms_error = 0, max_normal_angle_cos = 1, coverage_max = 0;
};

// Every output point against the signed distance `f` of the exact result (0 on it, gradient = normal);
// `reference` points sampled on the exact result must each have an output point nearby.
Check check(const Oriented_point_cloud& out, const std::function<double(const Vector3&)>& f,
            const std::vector<Vector3>& reference) {
  Check c;
  double sum = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double e = std::abs(f(out.points[i]));
    c.max_error = std::max(c.max_error, e);
    sum += e * e;
    const double h = 1e-6;
    Vector3 g;
    for (int a = 0; a < 3; ++a) {
      Vector3 p = out.points[i], m = out.points[i];
      p[a] += h;
      m[a] -= h;
      g[a] = (f(p) - f(m)) / (2 * h);
    }
    if (g.norm() > 0.5) c.max_normal_angle_cos = std::min(c.max_normal_angle_cos, g.normalized().dot(out.normals[i]));
  }
  c.rms_error = out.size() ? std::sqrt(sum / double(out.size())) : 0;
  if (!out.empty()) {
    const internal::Neighbor_search search(out.points);
    for (const Vector3& r : reference)
      c.coverage_max = std::max(c.coverage_max, (search.point(search.nearest(r)) - r).norm());
  }
  return c;
}

// Reference points on a surface given by its closest-point map, from many directions around it.
std::vector<Vector3> reference_points(const std::function<Vector3(const Vector3&)>& closest, double radius, int n) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  std::vector<Vector3> r;
  for (int i = 0; i < n; ++i) r.push_back(closest(radius * Vector3(g(rng), g(rng), g(rng)).normalized()));
  return r;
}

Vector3 box_closest(const Vector3& y, const Vector3& half) {
  Vector3 c;
  pmorph_test::box_distance(y, half, &c);
  return c;
}

Morphology_sampling_parameters sampling(double spacing, bool parallel = true) {
  Morphology_sampling_parameters p;
  p.spacing = spacing;
  p.parallel = parallel;
  return p;
}

}  // namespace

TEST(Morphology, SphereDilatedAndErodedByABallIsASphere) {
  const double R = 1.0, s = 0.3, h = 0.04;
  const Analytic_surface sphere(Analytic_surface::sphere, Vector3(R, R, R), pmorph_test::sample_sphere(R, 6000), 0.1);
  for (Morphology_side side : {Morphology_side::dilation, Morphology_side::erosion}) {
    const double r = side == Morphology_side::dilation ? R + s : R - s;
    Oriented_point_cloud out;
    const Morphology_report rep = sample_morphology(sphere, Ball_element(s), side, sampling(h), out);
    ASSERT_EQ(rep.status, Morphology_status::success) << rep.message;
    const Check c = check(out, [&](const Vector3& x) { return x.norm() - r; },
                          reference_points([&](const Vector3& y) { return Vector3(r * y.normalized()); }, 1, 3000));
    // The centre refinement stops once B changes by less than about 1e-4 x the input spacing (0.04 here).
    EXPECT_LT(c.max_error, 5e-6) << to_string(side);
    EXPECT_GT(c.max_normal_angle_cos, 0.9999);
    EXPECT_LT(c.coverage_max, 2 * h);
    EXPECT_GT(rep.number_of_projections, out.size());
    // Poisson-disk output: no two points closer than the spacing.
    const internal::Neighbor_search search(out.points);
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    double closest = 1e9;
    for (const Vector3& p : out.points) {
      search.k_nearest(p, 2, idx, d2);
      closest = std::min(closest, std::sqrt(d2[1]));
    }
    EXPECT_GE(closest, h * (1 - 1e-9));
  }
}

TEST(Morphology, ErosionThatConsumesTheShapeIsEmpty) {
  const Analytic_surface sphere(Analytic_surface::sphere, Vector3(1, 1, 1), pmorph_test::sample_sphere(1, 3000), 0.1);
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(sphere, Ball_element(1.3), Morphology_side::erosion, sampling(0.08), out);
  EXPECT_EQ(rep.status, Morphology_status::empty_result);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(rep.message.empty());
}

TEST(Morphology, CubeDilatedByABallIsARoundedBox) {
  const Vector3 half(1, 1, 1);
  const double s = 0.3, h = 0.04;
  const Analytic_surface cube(Analytic_surface::box, half, pmorph_test::sample_box(half, 0.03), 0.1);
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(cube, Ball_element(s), Morphology_side::dilation, sampling(h), out);
  ASSERT_EQ(rep.status, Morphology_status::success) << rep.message;
  const auto closest = [&](const Vector3& y) {
    const Vector3 c = box_closest(y, half);
    return Vector3(c + s * (y - c).normalized());
  };
  const Check c = check(out, [&](const Vector3& x) { return pmorph_test::rounded_box_distance(x, half, s); },
                        reference_points(closest, 3, 4000));
  EXPECT_LT(c.max_error, 2e-3);
  EXPECT_LT(c.rms_error, 5e-4);
  EXPECT_GT(c.max_normal_angle_cos, 0.99);
  EXPECT_LT(c.coverage_max, 2 * h);
}

TEST(Morphology, CubeDilatedByACubeIsACube) {
  const Vector3 half(1, 1, 1);
  const double s = 0.3, h = 0.04;
  const Analytic_surface cube(Analytic_surface::box, half, pmorph_test::sample_box(half, 0.03), 0.1);
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(cube, Cube_element(s), Morphology_side::dilation, sampling(h), out);
  ASSERT_EQ(rep.status, Morphology_status::success) << rep.message;
  const Vector3 big = half + Vector3::Constant(s);
  const Check c = check(out, [&](const Vector3& x) { return pmorph_test::box_distance(x, big); },
                        reference_points([&](const Vector3& y) { return box_closest(y, big); }, 3, 4000));
  EXPECT_LT(c.max_error, 1e-3);
  EXPECT_LT(c.coverage_max, 2 * h);
}

// S + cube(s) = cube(s) + S: the box of half side s rounded by R. Each output point is classified by the
// part of the cube that touches the sphere there (exact closest feature of the box: 1 face, 2 an edge, 3 a
// vertex); per class, the largest position error, the worst normal (cosine to the exact normal) and the
// largest error of the support function along the output normal u: a point y of the sum with normal u has
// y . u = h(u) = R |u|_2 + s |u|_1.
struct Contact_check {
  double max_error[4] = {0, 0, 0, 0}, min_normal_cos[4] = {1, 1, 1, 1}, max_support_error[4] = {0, 0, 0, 0};
  int count[4] = {0, 0, 0, 0};
};

Contact_check sphere_dilated_by_a_cube(double R, double s, double h) {
  const Analytic_surface sphere(Analytic_surface::sphere, Vector3(R, R, R), pmorph_test::sample_sphere(R, 6000), 0.1);
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(sphere, Cube_element(s), Morphology_side::dilation, sampling(h), out);
  EXPECT_EQ(rep.status, Morphology_status::success) << rep.message;
  const Vector3 half = Vector3::Constant(s);
  Contact_check c;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vector3& y = out.points[i];
    const Vector3& u = out.normals[i];
    const int k = int((y.cwiseAbs().array() > s).count());
    const Vector3 exact = (y - box_closest(y, half)).normalized();
    c.max_error[k] = std::max(c.max_error[k], std::abs(pmorph_test::rounded_box_distance(y, half, R)));
    c.min_normal_cos[k] = std::min(c.min_normal_cos[k], exact.dot(u));
    c.max_support_error[k] = std::max(c.max_support_error[k], std::abs(y.dot(u) - (R * u.norm() + s * u.lpNorm<1>())));
    ++c.count[k];
  }
  for (int k = 1; k <= 3; ++k)
    std::printf("contact %s: %d points, max error %.2e, worst normal cos %.6f, max support error %.2e\n",
                k == 1 ? "face" : k == 2 ? "edge" : "vertex", c.count[k], c.max_error[k], c.min_normal_cos[k],
                c.max_support_error[k]);
  return c;
}

// One dilation for both tests below.
const Contact_check& sphere_dilated_by_a_cube() {
  static const Contact_check c = sphere_dilated_by_a_cube(1.0, 0.3, 0.04);
  return c;
}

TEST(Morphology, SphereDilatedByACubeHasTheSpheresNormalsAtTheCubesVertices) {
  // Where a cube's vertex touches the sphere, the result's normal is the sphere's there, not the cube's
  // (sub)gradient, which is off by up to 55 degrees.
  const Contact_check& c = sphere_dilated_by_a_cube();
  ASSERT_GT(c.count[1], 100);
  ASSERT_GT(c.count[3], 100);
  EXPECT_LT(c.max_error[3], 1e-4);
  EXPECT_GT(c.min_normal_cos[3], 0.999);
  EXPECT_LT(c.max_error[1], 1e-3);
  EXPECT_GT(c.min_normal_cos[1], 0.999);
}

// Where a cube's edge touches the sphere, B_c(x) is flat to first order along the edge: the centre must be
// placed along it by the curvature (where the sphere's normal is in the edge's normal cone) and the point
// on the edge, where the result is the rounded box's cylinder (before, the centre stopped up to ~0.05 off
// and the point ended on a face of a misplaced cube: errors 4e-3 and face normals).
TEST(Morphology, SphereDilatedByACubeAtTheCubesEdges) {
  const Contact_check& c = sphere_dilated_by_a_cube();
  ASSERT_GT(c.count[2], 100);
  EXPECT_LT(c.max_error[2], 2e-3);
  EXPECT_GT(c.min_normal_cos[2], 0.99);
  EXPECT_LT(c.max_support_error[2], 2e-3);
}

// project_converged() from arbitrary queries (not the sampler's offset seeds) with a cube: many end
// not_converged (2000 queries, |q| in [0.3, 2] around the unit sphere, s = 0.3, on a draft of the edge fix:
// dilation 35 %, erosion 94 %; 3 % of the dilation queries by the P^inf budget, the others because the
// polish's six rounds did not settle, nearly always with the four-mode table full) and those points lie up
// to 0.02 (dilation) and 0.07 (erosion) off the result. The status is what tells them apart: every point
// reported converged must be on the exact result. The sampler starts from offset seeds and keeps only
// converged points.
TEST(Morphology, ConvergedStatusOfArbitraryCubeQueriesIsTrustworthy) {
  const double R = 1.0, s = 0.3;
  const Analytic_surface sphere(Analytic_surface::sphere, Vector3(R, R, R), pmorph_test::sample_sphere(R, 6000), 0.1);
  const Vector3 half = Vector3::Constant(s);
  for (Morphology_side side : {Morphology_side::dilation, Morphology_side::erosion}) {
    const Morphological_projector<Cube_element> projector(sphere, Cube_element(s), side);
    // The erosion is {x : every vertex of x + B in the sphere}: max over the vertices of |x + v| = R.
    const auto error = [&](const Vector3& x) {
      if (side == Morphology_side::dilation) return std::abs(pmorph_test::rounded_box_distance(x, half, R));
      double farthest = 0;
      for (int v = 0; v < 8; ++v)
        farthest = std::max(farthest, (x + Vector3(v & 1 ? s : -s, v & 2 ? s : -s, v & 4 ? s : -s)).norm());
      return std::abs(farthest - R);
    };
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> radius(0.3, 2.0);
    int counts[4] = {0, 0, 0, 0};
    double worst_converged = 0;
    for (int i = 0; i < 500; ++i) {
      const Vector3 q = radius(rng) * Vector3(g(rng), g(rng), g(rng)).normalized();
      const Morphological_projection r = projector.project_converged(q);
      ++counts[int(r.status)];
      if (r.status == Morphological_projection_status::converged) worst_converged = std::max(worst_converged, error(r.point));
    }
    std::printf("%s: converged %d, not_converged %d, undefined %d, wrong_side %d; worst converged error %.2e\n",
                to_string(side).c_str(), counts[0], counts[1], counts[2], counts[3], worst_converged);
    EXPECT_GT(counts[0], 0);
    EXPECT_LT(worst_converged, 1e-3);
  }
}

TEST(Morphology, CubeErodedByAnOctahedronIsASmallerCube) {
  // x + B inside the box iff the octahedron's vertices x +- s e_k are: |x_k| <= 1 - s.
  const Vector3 half(1, 1, 1);
  const double s = 0.3, h = 0.04;
  const Analytic_surface cube(Analytic_surface::box, half, pmorph_test::sample_box(half, 0.03), 0.1);
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(cube, Octahedron_element(s), Morphology_side::erosion, sampling(h), out);
  ASSERT_EQ(rep.status, Morphology_status::success) << rep.message;
  const Vector3 small = half - Vector3::Constant(s);
  const Check c = check(out, [&](const Vector3& x) { return pmorph_test::box_distance(x, small); },
                        reference_points([&](const Vector3& y) { return box_closest(y, small); }, 3, 4000));
  EXPECT_LT(c.max_error, 1e-3);
  EXPECT_LT(c.coverage_max, 2 * h);
}

TEST(Morphology, CubeDilatedByAnOctahedron) {
  // {x : L1 distance to the box <= s}: sum_k max(|x_k| - 1, 0) = s on the boundary.
  const Vector3 half(1, 1, 1);
  const double s = 0.3, h = 0.04;
  const Analytic_surface cube(Analytic_surface::box, half, pmorph_test::sample_box(half, 0.03), 0.1);
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(cube, Octahedron_element(s), Morphology_side::dilation, sampling(h), out);
  ASSERT_EQ(rep.status, Morphology_status::success) << rep.message;
  // The L1 distance is not Euclidean: compare with the Euclidean distance of each point to the exact
  // boundary, found by bisection along the ray from the centre (the set is star-shaped about it).
  const auto l1 = [&](const Vector3& x) { return (x.cwiseAbs() - half).cwiseMax(0.0).sum() - s; };
  const auto on_boundary = [&](const Vector3& dir) {
    double lo = 0, hi = 5;
    for (int i = 0; i < 80; ++i) {
      const double mid = (lo + hi) / 2;
      (l1(mid * dir) > 0 ? hi : lo) = mid;
    }
    return Vector3(lo * dir);
  };
  double max_error = 0;
  for (const Vector3& p : out.points) max_error = std::max(max_error, (on_boundary(p.normalized()) - p).norm());
  EXPECT_LT(max_error, 2e-3);
  const Check c = check(out, l1, reference_points([&](const Vector3& y) { return on_boundary(y.normalized()); }, 1, 4000));
  EXPECT_LT(c.coverage_max, 2 * h);
}

TEST(Morphology, DeterministicWithOneAndTwoThreads) {
  const Vector3 half(1, 1, 1);
  const Analytic_surface cube(Analytic_surface::box, half, pmorph_test::sample_box(half, 0.05), 0.15);
  Oriented_point_cloud a, b;
  sample_morphology(cube, Ball_element(0.2), Morphology_side::dilation, sampling(0.06, false), a);
  sample_morphology(cube, Ball_element(0.2), Morphology_side::dilation, sampling(0.06, true), b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i], b.points[i]);
    ASSERT_EQ(a.normals[i], b.normals[i]);
  }
}

TEST(Morphology, CallbackCancels) {
  const Analytic_surface sphere(Analytic_surface::sphere, Vector3(1, 1, 1), pmorph_test::sample_sphere(1, 3000), 0.1);
  Morphology_sampling_parameters p = sampling(0.03);
  p.callback = [](double) { return false; };
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(sphere, Ball_element(0.2), Morphology_side::dilation, p, out);
  EXPECT_EQ(rep.status, Morphology_status::cancelled);
  EXPECT_TRUE(out.empty());
}

// fandisk (sharp creases, concave and convex parts) sampled, dilated and eroded by a ball: every output point
// must be at distance s outside (inside) the mesh, and the exact offset surface must be covered.
TEST(Morphology, FandiskBallDilationAndErosionAgainstTheMesh) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const Triangle_mesh mesh = read_triangle_mesh(path);
  const pmorph_test::Mesh_offset_reference reference(mesh);
  const double diagonal = reference.diagonal();
  Mesh_sampling_options sampling_options;
  sampling_options.spacing_fraction = 0.006;
  const Oriented_point_cloud input = sample_triangle_mesh(mesh, sampling_options);
  const auto surface = make_point_set_surface(Surface_kind::apss, input, Pss_parameters());
  const double s = 0.04 * diagonal, h = 0.008 * diagonal;
  for (Morphology_side side : {Morphology_side::dilation, Morphology_side::erosion}) {
    const double offset = side == Morphology_side::dilation ? s : -s;
    Oriented_point_cloud out;
    const Morphology_report rep = sample_morphology(*surface, Ball_element(s), side, sampling(h), out);
    ASSERT_EQ(rep.status, Morphology_status::success) << rep.message;
    std::vector<double> errors;
    for (const Vector3& p : out.points) errors.push_back(std::abs(reference.signed_distance(p) - offset) / diagonal);
    std::sort(errors.begin(), errors.end());
    double sum = 0;
    for (double e : errors) sum += e * e;
    const double rms = std::sqrt(sum / double(errors.size()));
    const double p99 = errors[std::size_t(0.99 * double(errors.size() - 1))];
    RecordProperty(to_string(side) + "_rms", std::to_string(rms));
    std::printf("fandisk %s: %zu points, error / diagonal: RMS %.2e, p99 %.2e, max %.2e\n", to_string(side).c_str(),
                out.size(), rms, p99, errors.back());
    // CI size (input spacing 0.6 %, twice the benchmark's): bounds are the benchmark goals scaled by 2-3.
    EXPECT_LT(rms, 5e-4);
    EXPECT_LT(p99, 2e-3);
    EXPECT_LT(errors.back(), 6e-3);
    const std::vector<Vector3> ref = reference.offset_surface_points(input, offset, 2);
    ASSERT_GT(ref.size(), input.size() / 10);
    const internal::Neighbor_search search(out.points);
    double coverage = 0;
    for (const Vector3& r : ref) coverage = std::max(coverage, (search.point(search.nearest(r)) - r).norm());
    EXPECT_LT(coverage, 2 * h);
  }
}
