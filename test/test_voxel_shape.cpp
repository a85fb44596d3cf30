#include <pmorph/sampling/voxel_shape.h>

#include <pmorph/error.h>

#include <Eigen/Geometry>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <gtest/gtest.h>

#include <cmath>

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

double signed_volume(const pmorph::Triangle_soup& soup) {
  double v = 0;
  for (const auto& t : soup.triangles)
    v += soup.vertices[t[0]].dot(soup.vertices[t[1]].cross(soup.vertices[t[2]])) / 6.0;
  return v;
}

Mesh to_mesh(const pmorph::Triangle_soup& soup) {
  std::vector<K::Point_3> points;
  for (const auto& p : soup.vertices) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& t : soup.triangles) polygons.push_back({t[0], t[1], t[2]});
  CGAL::Polygon_mesh_processing::merge_duplicate_points_in_polygon_soup(points, polygons);
  Mesh mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  return mesh;
}
}  // namespace

TEST(VoxelShape, SingleVoxelIsAnOutwardUnitCube) {
  auto soup = pmorph::voxel_shape_soup(1, 1, 1, [](int, int, int) { return true; }, 2.0);
  EXPECT_EQ(soup.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(soup), 8.0, 1e-12);  // positive: outward orientation
}

TEST(VoxelShape, DemoBracketVolumeAndInsideTests) {
  auto soup = pmorph::demo_bracket_soup();
  // Voxel count from the definition: base 8*4*2 - notch 3, upright 3*4*4 - slot 1*4*3.
  const double voxel = 0.125, expected = (64 - 3 + 48 - 12) * voxel * voxel * voxel;
  EXPECT_NEAR(signed_volume(soup), expected, 1e-12);
  Mesh mesh = to_mesh(soup);
  ASSERT_TRUE(CGAL::is_closed(mesh));
  CGAL::Side_of_triangle_mesh<Mesh, K> side(mesh);
  // Centre of a base voxel (inside), centre of the slot and of the notch (outside).
  auto at = [&](double i, double j, double k) { return K::Point_3((i - 4) * voxel, (j - 3) * voxel, (k - 2) * voxel); };
  EXPECT_EQ(side(at(0.5, 0.5, 0.5)), CGAL::ON_BOUNDED_SIDE);
  EXPECT_EQ(side(at(1.5, 4.5, 2.5)), CGAL::ON_UNBOUNDED_SIDE);
  EXPECT_EQ(side(at(5.5, 1.5, 0.5)), CGAL::ON_UNBOUNDED_SIDE);
  EXPECT_EQ(side(at(5.5, 0.5, 0.5)), CGAL::ON_BOUNDED_SIDE);
}

TEST(VoxelShape, RejectsBadDimensions) {
  EXPECT_THROW(pmorph::voxel_shape_soup(0, 1, 1, [](int, int, int) { return true; }), pmorph::Parameter_error);
  EXPECT_THROW(pmorph::voxel_shape_soup(1, 1, 1, [](int, int, int) { return true; }, -1.0), pmorph::Parameter_error);
}
