// estimate_and_orient_normals (pmorph's grid neighbours + CGAL's jet fit + pmorph's MST orientation, which
// can be cancelled) against CGAL::jet_estimate_normals + CGAL::mst_orient_normals, and both against the true
// outward normals of a sphere, a torus and fandisk.
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "analytic_surfaces.h"
#include "test_data.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <tuple>
#include <vector>

using namespace pmorph;

namespace {

using Kernel = CGAL::Epick;

// CGAL's pipeline, as pmorph used it before (jet fit on 18 neighbours, MST on the same k).
std::vector<Vector3> cgal_normals(const std::vector<Vector3>& points, unsigned int k, std::size_t& unoriented) {
  using Item = std::tuple<Kernel::Point_3, Kernel::Vector_3, std::size_t>;
  std::vector<Item> items;
  for (std::size_t i = 0; i < points.size(); ++i)
    items.emplace_back(Kernel::Point_3(points[i].x(), points[i].y(), points[i].z()), Kernel::Vector_3(0, 0, 0), i);
  CGAL::Nth_of_tuple_property_map<0, Item> point_map;
  CGAL::Nth_of_tuple_property_map<1, Item> normal_map;
  CGAL::jet_estimate_normals<CGAL::Sequential_tag>(items, k, CGAL::parameters::point_map(point_map).normal_map(normal_map));
  const auto first_unoriented =
      CGAL::mst_orient_normals(items, k, CGAL::parameters::point_map(point_map).normal_map(normal_map));
  unoriented = std::size_t(items.end() - first_unoriented);
  std::vector<Vector3> normals(points.size());
  for (const Item& item : items) {
    const auto& n = std::get<1>(item);
    normals[std::get<2>(item)] = Vector3(n.x(), n.y(), n.z()).normalized();
  }
  return normals;
}

struct Comparison {
  double ours_consistent = 0, cgal_consistent = 0;  // fraction with n . truth > 0
  double same_line = 0;                              // fraction with |ours . cgal| >= 1 - 1e-9
  std::size_t ours_unoriented = 0, cgal_unoriented = 0;
};

Comparison compare(const Oriented_point_cloud& truth) {
  Oriented_point_cloud cloud;
  cloud.points = truth.points;
  Comparison c;
  c.ours_unoriented = estimate_and_orient_normals(cloud, 18);
  const std::vector<Vector3> cgal = cgal_normals(truth.points, 18, c.cgal_unoriented);
  const auto n = double(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0, 1e-12);
    c.ours_consistent += cloud.normals[i].dot(truth.normals[i]) > 0 ? 1 / n : 0;
    c.cgal_consistent += cgal[i].dot(truth.normals[i]) > 0 ? 1 / n : 0;
    c.same_line += std::abs(cloud.normals[i].dot(cgal[i])) >= 1 - 1e-9 ? 1 / n : 0;
  }
  return c;
}

void expect_as_good_as_cgal(const std::string& shape, const Oriented_point_cloud& truth) {
  const Comparison c = compare(truth);
  SCOPED_TRACE(shape);
  std::printf("%s, %zu points: consistent with the truth: pmorph %.5f, CGAL %.5f; same lines %.5f\n", shape.c_str(),
              truth.size(), c.ours_consistent, c.cgal_consistent, c.same_line);
  EXPECT_EQ(c.ours_unoriented, 0u);
  EXPECT_EQ(c.cgal_unoriented, 0u);
  EXPECT_GE(c.ours_consistent, 0.999);
  EXPECT_GE(c.cgal_consistent, 0.999);  // the reference itself meets the bar on this input
  // The same jet fit on the same neighbourhoods: the same lines, but where equidistant neighbours are
  // ordered differently by the two searches (the k-th nearest then differs).
  EXPECT_GE(c.same_line, 0.999);
}

// A jittered (u, v) sampling of the torus (R, r) about the z axis, outward normals.
Oriented_point_cloud sample_torus(double R, double r, int nu, int nv) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  Oriented_point_cloud c;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * (i + jitter(rng)) / nu, v = 2 * M_PI * (j + jitter(rng)) / nv;
      const Vector3 n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      c.push_back(Vector3(R * std::cos(u), R * std::sin(u), 0) + r * n, n);
    }
  return c;
}

TEST(NormalEstimation, SphereAsCgal) { expect_as_good_as_cgal("sphere", pmorph_test::sample_sphere(1, 8000)); }

TEST(NormalEstimation, TorusAsCgal) { expect_as_good_as_cgal("torus", sample_torus(1, 0.35, 150, 60)); }

// Sharp creases: the jet normals of points on them lean across the crease, so the truth there (the face
// normal of the face the sample came from) is met by sign only.
TEST(NormalEstimation, FandiskAsCgal) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const Triangle_soup soup = read_triangle_soup(path);
  // Outward face normals: the signed volume of a closed, consistently oriented mesh is positive.
  double volume = 0;
  for (const auto& t : soup.triangles)
    volume += soup.vertices[t[0]].dot(soup.vertices[t[1]].cross(soup.vertices[t[2]])) / 6;
  Mesh_sampling_options options;
  options.spacing_fraction = 0.008;  // at 0.012 (8 389 points) both orient only 72 %: MSTs cross the thin parts
  Oriented_point_cloud truth = sample_triangle_soup(soup, options);
  ASSERT_GT(truth.size(), 5000u);
  if (volume < 0)
    for (Vector3& n : truth.normals) n = -n;
  expect_as_good_as_cgal("fandisk", truth);
}

TEST(NormalEstimation, SmallCloudsAndDisconnectedParts) {
  // 3 to 5 points: a plane (the quadric needs 6); the normals of a planar patch are its normal.
  for (std::size_t n = 3; n <= 7; ++n) {
    Oriented_point_cloud plane;
    for (std::size_t i = 0; i < n; ++i) plane.points.emplace_back(std::cos(double(i)), std::sin(2.0 * double(i)), 0.5);
    EXPECT_EQ(estimate_and_orient_normals(plane, 18), 0u) << n;
    for (const Vector3& v : plane.normals) EXPECT_NEAR(v.z(), 1.0, 1e-9) << n;  // highest point: +z, propagated
  }
  // Two far apart spheres: the tree reaches the one with the highest point only.
  Oriented_point_cloud two = pmorph_test::sample_sphere(1, 500);
  for (const Vector3& p : pmorph_test::sample_sphere(1, 300).points) two.points.push_back(p + Vector3(10, 0, -5));
  two.normals.clear();
  EXPECT_EQ(estimate_and_orient_normals(two, 18), 300u);
}

}  // namespace
