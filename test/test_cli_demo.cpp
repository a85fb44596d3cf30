// The README's first command ends in `pmorph demo`: check that it writes what it says, and that the
// dilation it writes is the ball dilation of the built-in bracket (exact distance to the bracket's mesh).
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/render/image.h>
#include <pmorph/sampling/voxel_shape.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
}  // namespace

TEST(CliDemo, WritesThePointSetsAndThePictureAndDilatesByTheBall) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pmorph_test_cli_demo";
  fs::remove_all(dir);
  const std::string command = std::string(PMORPH_CLI_PATH) + " demo --quiet --resolution 96 --output-dir " + dir.string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* name : {"bracket.ply", "bracket_dilated.ply", "bracket_eroded.ply", "bracket.png"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  const pmorph::Image picture = pmorph::read_png((dir / "bracket.png").string());
  EXPECT_EQ(picture.height, 96);
  EXPECT_EQ(picture.width, 3 * 96);

  const pmorph::Triangle_soup soup = pmorph::demo_bracket_soup();
  Triangles triangles;
  auto point = [&](std::size_t i) { const auto& v = soup.vertices[i]; return K::Point_3(v.x(), v.y(), v.z()); };
  for (const auto& t : soup.triangles) triangles.emplace_back(point(t[0]), point(t[1]), point(t[2]));
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();

  const pmorph::Oriented_point_cloud dilated = pmorph::read_point_cloud((dir / "bracket_dilated.ply").string());
  ASSERT_GT(dilated.size(), 1000u);
  // Every dilated point lies at the ball radius (0.08) from the bracket, up to the PSS approximation of its
  // sharp edges (the spacing is 0.01; bracket diagonal 1.35).
  double worst = 0;
  for (const auto& p : dilated.points) {
    const double d = std::sqrt(CGAL::to_double(tree.squared_distance(K::Point_3(p.x(), p.y(), p.z()))));
    worst = std::max(worst, std::abs(d - 0.08));
  }
  EXPECT_LT(worst, 0.01) << "largest deviation from the exact dilation";
  fs::remove_all(dir);
}
