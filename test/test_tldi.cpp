// TLDI construction and collision checked against analytic spheres and exact mesh intersection.
#include "test_data.h"

#include <pmorph/collision/collide.h>
#include <pmorph/collision/tldi.h>
#include <pmorph/error.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/property_map.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Polygon_mesh_processing/transform.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Aff_transformation_3.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace {

using pmorph::Vector3;
using Kernel = CGAL::Epick;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

pmorph::Splat_cloud sphere(const Vector3& centre, double radius, std::size_t n) {
  pmorph::Splat_cloud cloud;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (double(i) + 0.5) / double(n);
    const double r = std::sqrt(1.0 - y * y);
    cloud.points.push_back(centre + radius * Vector3(std::cos(golden * double(i)) * r, y, std::sin(golden * double(i)) * r));
  }
  pmorph::estimate_radii(cloud);
  return cloud;
}

pmorph::Camera camera(int resolution) {
  pmorph::Camera c;  // the paper's: eye (0,0,4) towards the origin, fov 90, near 1, far 6
  c.width = c.height = resolution;
  return c;
}

// Two spheres on the view axis, A in front: A's back pole and B's front pole are `gap` apart on the central
// ray (an odd resolution puts a pixel centre on it).
TEST(TldiCollision, SpheresOnTheViewAxisCollideExactlyBelowTheCompressedThickness) {
  const double R = 0.5;
  const int res = 511, c = 255;
  const pmorph::Splat_cloud a0 = sphere(Vector3(0, 0, R), R, 80000), b0 = sphere(Vector3(0, 0, -R), R, 80000);
  const pmorph::Tldi ta = pmorph::build_tldi(a0, camera(res)), tb = pmorph::build_tldi(b0, camera(res));
  ASSERT_EQ(ta.number_of_layers(c, c), 2u);
  ASSERT_EQ(tb.number_of_layers(c, c), 2u);
  // With stack_surfaces the answer is the same: the facing layers at the poles are not stacked.
  for (const bool stack : {false, true}) {
    for (double rho : {1.0, 0.05}) {
      for (double fraction : {-2.0, 0.0, 0.5, 2.0, 6.0}) {
        // The tolerance is rho times the sum of the two facing layers' half thicknesses, read off the TLDIs.
        const double tolerance = rho * (ta.layer(c, c, 1).half_thickness + tb.layer(c, c, 0).half_thickness);
        // Precision: the poles' sag over the lateral reach of the splats that cover the central pixel.
        const double reach = std::max(a0.radii[0], 0.5 / (res / 2.0 / 3.0));
        const double precision = 2 * reach * reach / (2 * R) + 1e-5;
        ASSERT_LT(2 * precision, 0.5 * tolerance);
        const double gap = fraction * tolerance;
        pmorph::Splat_cloud a = a0, b = b0;
        a.transform[11] = gap / 2;
        b.transform[11] = -gap / 2;
        pmorph::Collision_options options;
        options.compression_factor = rho;
        options.stack_surfaces = stack;
        const pmorph::Collision_result result = pmorph::collide(a, b, camera(res), options);
        EXPECT_EQ(result.collides, gap < tolerance)
            << "rho " << rho << " gap " << gap << " tolerance " << tolerance << " stack " << stack;
        ASSERT_TRUE(result.distance.has_value());
        if (!result.collides) {
          EXPECT_NEAR(*result.distance, gap - tolerance, precision) << "rho " << rho << " gap " << gap;
        } else {
          EXPECT_EQ(*result.distance, 0.0);
          EXPECT_FALSE(result.colliding_pixels.empty());
        }
      }
    }
  }
}

TEST(TldiCollision, DistanceAlongObliqueRaysUsesTheRayLength) {
  // Two parallel planes facing the camera, off-axis: the depth gap h along a ray at angle t is h / cos t.
  pmorph::Splat_cloud a, b;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) {
      a.points.emplace_back(1.0 + 0.01 * i, 1.0 + 0.01 * j, 0.2);
      b.points.emplace_back(1.0 + 0.01 * i, 1.0 + 0.01 * j, 0.0);
    }
  a.radius = b.radius = 0.012;
  const pmorph::Collision_result result = pmorph::collide(a, b, camera(128));
  ASSERT_FALSE(result.collides);
  ASSERT_TRUE(result.distance.has_value());
  // The smallest ray length factor over the planes' pixels is at the corner nearest the axis.
  const double depth_gap = 0.2 - 0.05 * 2 * 0.012;
  const double corner = std::sqrt(1 + 2 * std::pow(1.0 / 3.8, 2));
  EXPECT_GT(*result.distance, depth_gap);
  EXPECT_NEAR(*result.distance, depth_gap * corner, 0.01 * depth_gap);
}

// Oriented splats (normals fitted by estimate_normals) follow the surface across each splat's footprint:
// against the exact ray-sphere depths, the front layers' centres are closer than the cylinders', and fewer
// pixels beside the silhouette hold a layer (an edge-on disc projects to a thin ellipse).
TEST(Tldi, OrientedSplatsFollowTheSphereAndThinItsSilhouette) {
  const double R = 0.5;
  const int res = 1023;  // splats about 1.8 pixels wide, as in the paper's benchmark
  pmorph::Splat_cloud cylinders = sphere(Vector3::Zero(), R, 20000);
  pmorph::Splat_cloud discs = cylinders;
  pmorph::estimate_normals(discs);
  for (std::size_t k = 0; k < discs.points.size(); ++k)  // PCA of 10 neighbours on a sphere: the radial direction
    ASSERT_GT(std::abs(discs.normals[k].dot(discs.points[k].normalized())), 0.99) << k;
  double error[2] = {0, 0}, worst[2] = {0, 0};
  int outside[2] = {0, 0}, hits = 0;
  for (int mode = 0; mode < 2; ++mode) {
    const pmorph::Tldi tldi = pmorph::build_tldi(mode ? discs : cylinders, camera(res));
    for (int j = 0; j < res; ++j)
      for (int i = 0; i < res; ++i) {
        // The ray eye + t (X, Y, -1), t the view depth, against the sphere at the origin.
        const double X = (i + 0.5) / res * 2 - 1, Y = 1 - (j + 0.5) / res * 2;
        const double a = X * X + Y * Y + 1, b = -8, c = 16 - R * R, disc = b * b - 4 * a * c;
        if (disc < 0) {
          outside[mode] += tldi.number_of_layers(i, j) > 0;
          continue;
        }
        const double front = (-b - std::sqrt(disc)) / (2 * a);
        hits += mode == 0;
        ASSERT_GT(tldi.number_of_layers(i, j), 0u) << i << ' ' << j;  // no hole in either
        const double e = std::abs(tldi.layer(i, j, 0).centre - front);
        error[mode] += e;
        worst[mode] = std::max(worst[mode], e);
      }
  }
  const double mean_radius = std::accumulate(cylinders.radii.begin(), cylinders.radii.end(), 0.0) / 20000;
  std::cout << "[ oriented ] mean |front layer - sphere| cylinders " << error[0] / hits / mean_radius << " r, discs "
            << error[1] / hits / mean_radius << " r; worst " << worst[0] / mean_radius << " / " << worst[1] / mean_radius
            << " r; pixels beside the silhouette with a layer " << outside[0] << " / " << outside[1] << '\n';
  EXPECT_LT(error[1], 0.25 * error[0]);  // measured 0.067 r against 0.41 r
  EXPECT_LT(outside[1], outside[0] / 2.5);  // measured 176 against 662 pixels
}

TEST(Tldi, NestedSpheresGiveTwoLayersPerShell) {
  const std::vector<double> radii{0.3, 0.6, 0.9};
  pmorph::Splat_cloud nested;
  for (double r : radii) {
    pmorph::Splat_cloud shell = sphere(Vector3::Zero(), r, std::size_t(60000 * r * r));
    nested.points.insert(nested.points.end(), shell.points.begin(), shell.points.end());
    nested.radii.insert(nested.radii.end(), shell.radii.begin(), shell.radii.end());
  }
  const int res = 255, c = 127;
  const pmorph::Tldi tldi = pmorph::build_tldi(nested, camera(res));
  // Pixels whose rays pass (well) inside k shells have 2k layers.
  pmorph::Camera_view view(camera(res));
  for (int i = c; i < res; ++i) {
    const double t = ((i + 0.5) / res * 2 - 1);  // tan of the ray's angle (fov 90)
    const double miss = 4.0 * t / std::sqrt(1 + t * t);  // distance of the ray to the centre
    int shells = 0;
    bool near_silhouette = false;
    for (double r : radii) {
      shells += miss < r;
      near_silhouette |= std::abs(miss - r) < 0.05;
    }
    if (near_silhouette) continue;
    EXPECT_EQ(tldi.number_of_layers(i, c), std::size_t(2 * shells)) << "column " << i;
  }
  // Layer centres at the centre pixel: 4 -+ r along the axis.
  ASSERT_EQ(tldi.number_of_layers(c, c), 6u);
  const double expected[6] = {3.1, 3.4, 3.7, 4.3, 4.6, 4.9};
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(tldi.layer(c, c, k).centre, expected[k], 2e-3);
  EXPECT_EQ(tldi.max_layers(), 6u);
  // On demand: only the first two layers.
  EXPECT_EQ(pmorph::build_tldi(nested, camera(res), 2).number_of_layers(c, c), 2u);
  // Bit-identical with one thread.
  const pmorph::Tldi sequential = pmorph::build_tldi(nested, camera(res), std::size_t(-1), false);
  ASSERT_EQ(sequential.total_layers(), tldi.total_layers());
  for (int j = 0; j < res; j += 7)
    for (int i = 0; i < res; ++i)
      for (std::size_t k = 0; k < tldi.number_of_layers(i, j); ++k) {
        ASSERT_EQ(tldi.layer(i, j, k).centre, sequential.layer(i, j, k).centre);
        ASSERT_EQ(tldi.layer(i, j, k).half_thickness, sequential.layer(i, j, k).half_thickness);
      }
}

// A workspace reused across frames of different sizes and cameras changes nothing: each frame equals the
// same frame computed with fresh buffers, and a TLDI built between collision frames is unaffected.
TEST(TldiCollision, ReusedWorkspaceGivesTheSameFrames) {
  const pmorph::Splat_cloud a = sphere(Vector3::Zero(), 0.5, 6000), small = sphere(Vector3::Zero(), 0.3, 2000);
  pmorph::Tldi_workspace workspace;
  for (int frame = 0; frame < 6; ++frame) {
    pmorph::Splat_cloud b = frame % 2 ? small : a;
    b.transform[3] = 0.95 - 0.12 * frame;
    const int res = frame % 3 == 0 ? 130 : 67;
    pmorph::Collision_options fresh, reused;
    reused.workspace = &workspace;
    const pmorph::Collision_result x = pmorph::collide(a, b, camera(res), fresh);
    const pmorph::Collision_result y = pmorph::collide(a, b, camera(res), reused);
    EXPECT_EQ(x.collides, y.collides) << frame;
    EXPECT_EQ(x.colliding_pixels, y.colliding_pixels) << frame;
    EXPECT_EQ(x.distance, y.distance) << frame;
    EXPECT_EQ(x.layers_built_a, y.layers_built_a) << frame;
    EXPECT_EQ(x.layers_built_b, y.layers_built_b) << frame;
    const pmorph::Tldi t1 = pmorph::build_tldi(b, camera(res));
    const pmorph::Tldi t2 = pmorph::build_tldi(b, camera(res), std::size_t(-1), true, &workspace);
    ASSERT_EQ(t1.total_layers(), t2.total_layers());
    for (int j = 0; j < res; ++j)
      for (int i = 0; i < res; ++i) {
        ASSERT_EQ(t1.number_of_layers(i, j), t2.number_of_layers(i, j));
        for (std::size_t k = 0; k < t1.number_of_layers(i, j); ++k)
          ASSERT_EQ(t1.layer(i, j, k).centre, t2.layer(i, j, k).centre);
      }
  }
  EXPECT_GT(workspace.memory_bytes(), 0u);
}

TEST(Tldi, StackLongerThan128SegmentsIsSplit) {
  // Points on the view axis 0.25 r apart from depth 3 to 5: one contiguous stack 2 / (2 r) = 500 segments
  // deep, so the 128-bit array splits it into ceil(500 / 128) = 4 contiguous layers.
  pmorph::Splat_cloud line;
  const double r = 0.002;
  for (double z = 1.0; z >= -1.0 - 1e-12; z -= 0.25 * r) line.points.emplace_back(0, 0, z);
  line.radius = r;
  const pmorph::Tldi tldi = pmorph::build_tldi(line, camera(63));
  ASSERT_EQ(tldi.number_of_layers(31, 31), 4u);
  // Blending: the near depth is the mean near depth of the 9 cylinders overlapping the front one (offsets
  // 0, r/4, ..., 2r behind 3 - r), i.e. 3; symmetrically the far depth is 5.
  EXPECT_NEAR(tldi.layer(31, 31, 0).near_depth(), 3.0, 1e-5);
  EXPECT_NEAR(tldi.layer(31, 31, 3).far_depth(), 5.0, 1e-5);
  for (std::size_t k = 0; k + 1 < 4; ++k)  // consecutive and non-overlapping (up to blending)
    EXPECT_NEAR(tldi.layer(31, 31, k).far_depth(), tldi.layer(31, 31, k + 1).near_depth(), 4 * r);
}

TEST(TldiCollision, StackSurfacesSpanTheStackBetweenItsEnds) {
  // A: points on the view axis 0.25 r apart from depth 3.95 to 4.05, one stacked layer (25 segments) whose
  // front and back cylinder groups are centred at 3.95 + r and 4.05 - r (see the test above), its centre
  // at 4. B: one point at depth `depth`, a layer [depth - r, depth + r]. At rho = 0.05 the paper's test
  // (centres only) sees B only within 0.05 (h_a + r) of 4; stack_surfaces sees it anywhere in the span
  // from 3.95 + r to 4.05 - r (plus rho times each group's half thickness r), since a ray crossing a stack
  // holds the solid between its entry and its exit.
  const double r = 0.002, rho = 0.05;
  pmorph::Splat_cloud a;
  for (double z = 0.05; z >= -0.05 - 1e-12; z -= 0.25 * r) a.points.emplace_back(0, 0, z);
  a.radius = r;
  const pmorph::Tldi ta = pmorph::build_tldi(a, camera(63));
  ASSERT_EQ(ta.number_of_layers(31, 31), 1u);
  const double half_a = ta.layer(31, 31, 0).half_thickness;
  for (const double depth : {3.90, 3.95, 3.95 + r + 0.001, 3.97, 4.0 + 0.5 * rho * half_a, 4.03, 4.05 - r - 0.001,
                             4.05, 4.10}) {
    pmorph::Splat_cloud b;
    b.points.emplace_back(0, 0, 4.0 - depth);
    b.radius = r;
    // B's layer compressed to depth -/+ rho r against the span's ends (the test depths keep away from them).
    const bool in_span = depth >= 3.95 + r - 2 * rho * r && depth <= 4.05 - r + 2 * rho * r;
    const bool near_centre = std::abs(depth - 4.0) <= rho * (half_a + r);
    for (const bool stack : {false, true}) {
      pmorph::Collision_options options;
      options.compression_factor = rho;
      options.stack_surfaces = stack;
      EXPECT_EQ(pmorph::collide(a, b, camera(63), options).collides, stack ? in_span : near_centre)
          << "depth " << depth << " stack " << stack;
    }
  }
}

TEST(TldiCollision, EarlyRejectionAgreesWithTheFullTest) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> offset(-1.2, 1.2);
  const pmorph::Splat_cloud a0 = sphere(Vector3::Zero(), 0.5, 8000), b0 = sphere(Vector3::Zero(), 0.35, 5000);
  std::size_t decided = 0, collisions = 0;
  for (int pose = 0; pose < 80; ++pose) {
    pmorph::Splat_cloud b = b0;
    b.transform[3] = offset(random);
    b.transform[7] = offset(random);
    b.transform[11] = offset(random);
    pmorph::Collision_options with, without;
    without.early_rejection = false;
    const pmorph::Collision_result early = pmorph::collide(a0, b, camera(128), with);
    const pmorph::Collision_result full = pmorph::collide(a0, b, camera(128), without);
    EXPECT_EQ(early.collides, full.collides) << "pose " << pose;
    EXPECT_EQ(early.colliding_pixels, full.colliding_pixels) << "pose " << pose;
    ASSERT_EQ(early.distance.has_value(), full.distance.has_value());
    if (early.distance) {
      EXPECT_EQ(*early.distance, *full.distance);
    }
    decided += early.early_decided_pixels;
    collisions += full.collides;
  }
  EXPECT_GT(decided, 0u);
  EXPECT_GT(collisions, 5u);
  EXPECT_LT(collisions, 75u);
}

// The benchmark's rho sweep answers every factor from one rasterization and one sweep over the tiles: each
// factor must get what its own query gets (pixels, distance; and the answer when frames stop early), with
// and without early rejection and in solid mode.
TEST(TldiCollision, OneSweepOverSeveralFactorsEqualsOneQueryPerFactor) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> offset(-1.0, 1.0);
  const pmorph::Splat_cloud a0 = sphere(Vector3::Zero(), 0.5, 6000), b0 = sphere(Vector3::Zero(), 0.35, 4000);
  const std::vector<double> factors{1.0, 0.25, 0.05, 0.005};
  std::size_t differing = 0;  // poses where the factors disagree (the sweep must not just copy one answer)
  for (int pose = 0; pose < 30; ++pose) {
    pmorph::Splat_cloud b = b0;
    b.transform[3] = offset(random);
    b.transform[7] = offset(random);
    b.transform[11] = 0.2 * offset(random) - 0.6;
    for (int mode = 0; mode < 4; ++mode) {
      pmorph::Collision_options options;
      options.early_rejection = mode != 1;
      options.solid = mode == 2;
      options.all_colliding_pixels = mode != 3;
      const std::vector<pmorph::Collision_result> swept =
          pmorph::collide_for_each_compression(a0, b, camera(96), factors, options);
      ASSERT_EQ(swept.size(), factors.size());
      std::size_t colliding = 0;
      for (std::size_t k = 0; k < factors.size(); ++k) {
        pmorph::Collision_options single = options;
        single.compression_factor = factors[k];
        const pmorph::Collision_result one = pmorph::collide(a0, b, camera(96), single);
        EXPECT_EQ(swept[k].collides, one.collides) << "pose " << pose << " mode " << mode << " rho " << factors[k];
        colliding += one.collides;
        if (mode == 3) continue;  // a frame stopping early keeps some colliding pixel, not a fixed one
        EXPECT_EQ(swept[k].colliding_pixels, one.colliding_pixels) << "pose " << pose << " mode " << mode;
        ASSERT_EQ(swept[k].distance.has_value(), one.distance.has_value());
        if (one.distance) {
          EXPECT_EQ(*swept[k].distance, *one.distance) << "pose " << pose << " mode " << mode;
        }
      }
      differing += colliding > 0 && colliding < factors.size();
    }
  }
  EXPECT_GT(differing, 0u);
}

TEST(TldiCollision, SeveralSmallCloudsAgainstALargeOneInOnePass) {
  const pmorph::Splat_cloud large = sphere(Vector3::Zero(), 1.0, 30000);
  std::vector<pmorph::Splat_cloud> small{sphere(Vector3(-1.6, 0, 0), 0.3, 3000),  // apart
                                         sphere(Vector3(0.9, 0.3, 0.3), 0.3, 3000),  // crossing the surface
                                         sphere(Vector3(0, 1.2, 0.2), 0.15, 2000),  // apart
                                         sphere(Vector3(0.1, -0.9, 0.4), 0.25, 3000)};  // crossing
  const pmorph::Collision_result result = pmorph::collide_many(large, small, camera(200));
  ASSERT_EQ(result.colliding_parts.size(), 4u);
  EXPECT_FALSE(result.colliding_parts[0]);
  EXPECT_TRUE(result.colliding_parts[1]);
  EXPECT_FALSE(result.colliding_parts[2]);
  EXPECT_TRUE(result.colliding_parts[3]);
  EXPECT_TRUE(result.collides);
  for (std::size_t k = 0; k < small.size(); ++k)
    EXPECT_EQ(pmorph::collide(large, small[k], camera(200)).collides, bool(result.colliding_parts[k])) << k;
}

TEST(TldiCollision, PointSet3ThroughTheCgalStyleEntry) {
  CGAL::Point_set_3<Kernel::Point_3> a, b;
  for (const Vector3& p : sphere(Vector3(0.45, 0, 0), 0.5, 4000).points) a.insert(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (const Vector3& p : sphere(Vector3(-0.45, 0, 0), 0.5, 4000).points) b.insert(Kernel::Point_3(p.x(), p.y(), p.z()));
  const pmorph::Collision_result result = pmorph::collide(a, b, camera(128));
  EXPECT_TRUE(result.collides);
  const pmorph::Tldi tldi = pmorph::build_tldi(a, camera(128), pmorph::parameters::splat_radius(0.02));
  EXPECT_EQ(tldi.points_drawn(), a.size());
  EXPECT_EQ(tldi.number_of_layers(71, 64), 2u);  // the ray through x = 0.45 crosses the sphere twice
}

// The CGAL-style entry picks oriented splats + stack spans when the points carry normals, the paper's
// cylinders and centres-only test when they do not; named parameters override either way. Checked against
// the engine-form entry with the same splats and explicit options.
TEST(TldiCollision, CgalStyleEntryDefaultsToOrientedSplatsWithStackSpansWhenGivenNormals) {
  using Point_set = CGAL::Point_set_3<Kernel::Point_3>;
  const Vector3 centre_a(0.45, 0.1, 0), centre_b(-0.45, 0, 0.2);
  pmorph::Splat_cloud cylinders_a = sphere(centre_a, 0.5, 3000), cylinders_b = sphere(centre_b, 0.5, 3000);
  using Pair = std::pair<Kernel::Point_3, Kernel::Vector_3>;
  Point_set a, b, bare_a, bare_b;
  std::vector<Pair> pairs_a, pairs_b;
  a.add_normal_map();
  b.add_normal_map();
  pmorph::Splat_cloud oriented_a = cylinders_a, oriented_b = cylinders_b;
  const auto fill = [](const pmorph::Splat_cloud& cloud, const Vector3& centre, Point_set& with, Point_set& bare,
                       std::vector<Pair>& pairs, pmorph::Splat_cloud& oriented) {
    for (const Vector3& p : cloud.points) {
      const Vector3 n = (p - centre).normalized();
      oriented.normals.push_back(n);
      with.insert(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
      bare.insert(Kernel::Point_3(p.x(), p.y(), p.z()));
      pairs.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
    }
  };
  fill(cylinders_a, centre_a, a, bare_a, pairs_a, oriented_a);
  fill(cylinders_b, centre_b, b, bare_b, pairs_b, oriented_b);
  const pmorph::Camera view = camera(128);
  // A query's answer: its colliding pixels and its separation (which the splats' shape moves too).
  using Answer = std::pair<std::vector<std::uint32_t>, double>;
  const auto answer = [](const pmorph::Collision_result& r) { return Answer(r.colliding_pixels, r.distance.value_or(-1)); };
  pmorph::Collision_options plain, stacks;
  stacks.stack_surfaces = true;
  const Answer oriented_stacks = answer(pmorph::collide(oriented_a, oriented_b, view, stacks));
  const Answer oriented_plain = answer(pmorph::collide(oriented_a, oriented_b, view, plain));
  const Answer paper = answer(pmorph::collide(cylinders_a, cylinders_b, view, plain));
  // The spheres intersect; at this resolution and rho (0.05) oriented splats without the stack spans and the
  // paper's test both miss it (no colliding pixel). The three configurations give different answers, so
  // the comparisons below tell them apart.
  ASSERT_FALSE(oriented_stacks.first.empty());
  ASSERT_NE(oriented_stacks, oriented_plain);
  ASSERT_NE(oriented_stacks, paper);
  ASSERT_NE(oriented_plain, paper);

  EXPECT_EQ(answer(pmorph::collide(a, b, view)), oriented_stacks);
  EXPECT_EQ(answer(pmorph::collide(bare_a, bare_b, view)), paper);
  // Other ranges: normals through a normal_map, or none.
  const auto point_map = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Pair>());
  EXPECT_EQ(answer(pmorph::collide(pairs_a, pairs_b, view,
                                   point_map.normal_map(CGAL::Second_of_pair_property_map<Pair>()))),
            oriented_stacks);
  EXPECT_EQ(answer(pmorph::collide(pairs_a, pairs_b, view, point_map)), paper);
  EXPECT_EQ(answer(pmorph::collide(a, b, view, pmorph::parameters::stack_surfaces(false))), oriented_plain);
  EXPECT_EQ(answer(pmorph::collide(a, b, view, pmorph::parameters::oriented_splats(false))), paper);
  EXPECT_EQ(answer(pmorph::collide(bare_a, bare_b, view, pmorph::parameters::stack_surfaces(true))),
            answer(pmorph::collide(cylinders_a, cylinders_b, view, stacks)));
  // oriented_splats(true) without normals fits them (PCA of 10 neighbours), as estimate_normals does.
  pmorph::Splat_cloud fitted_a = cylinders_a, fitted_b = cylinders_b;
  pmorph::estimate_normals(fitted_a);
  pmorph::estimate_normals(fitted_b);
  EXPECT_EQ(answer(pmorph::collide(bare_a, bare_b, view, pmorph::parameters::oriented_splats(true))),
            answer(pmorph::collide(fitted_a, fitted_b, view, stacks)));
  // build_tldi reads the normals too.
  const pmorph::Tldi tldi = pmorph::build_tldi(a, view), reference = pmorph::build_tldi(oriented_a, view);
  ASSERT_EQ(tldi.total_layers(), reference.total_layers());
  for (int j = 0; j < 128; j += 7)
    for (int i = 0; i < 128; i += 7)
      for (std::size_t k = 0; k < reference.number_of_layers(i, j); ++k)
        EXPECT_EQ(tldi.layer(i, j, k).centre, reference.layer(i, j, k).centre) << i << ' ' << j << ' ' << k;
}

TEST(TldiCollision, BadInputGivesClearErrorsOrDocumentedResults) {
  const pmorph::Splat_cloud a = sphere(Vector3::Zero(), 0.5, 2000);
  pmorph::Splat_cloud empty;
  pmorph::Collision_result result = pmorph::collide(a, empty, camera(64));
  EXPECT_FALSE(result.collides);
  EXPECT_FALSE(result.distance.has_value());
  pmorph::Splat_cloud behind = a;  // behind the camera (z = 6 > eye at 4): culled
  behind.transform[11] = 6.0;
  result = pmorph::collide(a, behind, camera(64));
  EXPECT_FALSE(result.collides);
  EXPECT_EQ(result.points_drawn_b, 0u);
  pmorph::Splat_cloud outside = a;  // beside the frustum
  outside.transform[3] = 20.0;
  EXPECT_FALSE(pmorph::collide(a, outside, camera(64)).collides);
  EXPECT_EQ(pmorph::collide(a, outside, camera(64)).shared_pixels, 0u);

  EXPECT_THROW(pmorph::collide(a, a, camera(0)), pmorph::Parameter_error);
  pmorph::Camera degenerate = camera(64);
  degenerate.centre = degenerate.eye;
  EXPECT_THROW(pmorph::collide(a, a, degenerate), pmorph::Parameter_error);
  pmorph::Collision_options negative;
  negative.compression_factor = -1;
  EXPECT_THROW(pmorph::collide(a, a, camera(64), negative), pmorph::Parameter_error);
  pmorph::Splat_cloud no_radius = a;
  no_radius.radii.clear();
  EXPECT_THROW(pmorph::collide(a, no_radius, camera(64)), pmorph::Parameter_error);
  pmorph::Splat_cloud mismatched = a;
  mismatched.radii.pop_back();
  EXPECT_THROW(pmorph::build_tldi(mismatched, camera(64)), pmorph::Input_error);
  pmorph::Splat_cloud nan = a;
  nan.points[3].x() = std::nan("");
  EXPECT_THROW(pmorph::build_tldi(nan, camera(64)), pmorph::Input_error);
}

// ----- Against exact mesh collision: random poses of two small meshes, as in the paper's benchmark. -----

Mesh normalized_mesh(const std::string& path) {
  Mesh mesh;
  EXPECT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh)) << path;
  CGAL::Bbox_3 box = PMP::bbox(mesh);
  const double cx = (box.xmin() + box.xmax()) / 2, cy = (box.ymin() + box.ymax()) / 2, cz = (box.zmin() + box.zmax()) / 2;
  const double s = 2.0 / std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()});
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    mesh.point(v) = Kernel::Point_3((p.x() - cx) * s, (p.y() - cy) * s, (p.z() - cz) * s);
  }
  return mesh;
}

pmorph::Splat_cloud sample(const Mesh& mesh, std::size_t n, std::mt19937& random) {
  std::vector<Mesh::Face_index> faces(mesh.faces().begin(), mesh.faces().end());
  std::vector<double> cumulative;
  double total = 0;
  for (auto f : faces) {
    auto h = mesh.halfedge(f);
    total += std::sqrt(CGAL::squared_area(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                          mesh.point(mesh.target(mesh.next(h)))));
    cumulative.push_back(total);
  }
  std::uniform_real_distribution<double> unit(0, 1);
  pmorph::Splat_cloud cloud;
  for (std::size_t k = 0; k < n; ++k) {
    const auto f = faces[std::lower_bound(cumulative.begin(), cumulative.end(), unit(random) * total) - cumulative.begin()];
    auto h = mesh.halfedge(f);
    const auto &p = mesh.point(mesh.source(h)), &q = mesh.point(mesh.target(h)), &r = mesh.point(mesh.target(mesh.next(h)));
    double u = unit(random), v = unit(random);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    cloud.points.emplace_back(p.x() + u * (q.x() - p.x()) + v * (r.x() - p.x()), p.y() + u * (q.y() - p.y()) + v * (r.y() - p.y()),
                              p.z() + u * (q.z() - p.z()) + v * (r.z() - p.z()));
  }
  pmorph::estimate_radii(cloud);
  return cloud;
}

TEST(TldiCollision, RandomPosesOfSampledMeshesAgreeWithExactMeshIntersection) {
  PMORPH_REQUIRE_CGAL_DATA(path_a, "meshes/elephant.off");
  PMORPH_REQUIRE_CGAL_DATA(path_b, "meshes/knot1.off");
  std::mt19937 random(2014);
  const Mesh mesh_a = normalized_mesh(path_a), mesh_b = normalized_mesh(path_b);
  const pmorph::Splat_cloud a = sample(mesh_a, 30000, random), b0 = sample(mesh_b, 30000, random);
  pmorph::Splat_cloud oriented_a = a, oriented_b0 = b0;  // the same splats, oriented along fitted normals
  pmorph::estimate_normals(oriented_a);
  pmorph::estimate_normals(oriented_b0);
  const CGAL::Side_of_triangle_mesh<Mesh, Kernel> inside_a(mesh_a);
  std::uniform_real_distribution<double> angle(0, 2 * 3.14159265358979323846), distance(0.0, 2.6);
  int poses = 300, positives = 0;
  // surfaces (the paper), solid, stack surfaces, oriented splats with stack surfaces
  int false_negatives[4] = {0, 0, 0, 0}, false_positives[4] = {0, 0, 0, 0};
  for (int pose = 0; pose < poses; ++pose) {
    const double ty = angle(random), tz = angle(random), dx = distance(random);
    // B rotated about y then z, then moved along +x (the paper's protocol).
    const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(tz, Vector3::UnitZ()) * Eigen::AngleAxisd(ty, Vector3::UnitY())).toRotationMatrix();
    pmorph::Splat_cloud b = b0, oriented_b = oriented_b0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) b.transform[4 * r + c] = rotation(r, c);
      b.transform[4 * r + 3] = r == 0 ? dx : 0;
    }
    oriented_b.transform = b.transform;
    Mesh mesh_b_posed = mesh_b;
    PMP::transform(Kernel::Aff_transformation_3(rotation(0, 0), rotation(0, 1), rotation(0, 2), dx, rotation(1, 0),
                                                rotation(1, 1), rotation(1, 2), 0, rotation(2, 0), rotation(2, 1),
                                                rotation(2, 2), 0),
                   mesh_b_posed);
    const CGAL::Side_of_triangle_mesh<Mesh, Kernel> inside_b(mesh_b_posed);
    const bool truth = PMP::do_intersect(mesh_a, mesh_b_posed) ||
                       inside_a(mesh_b_posed.point(*mesh_b_posed.vertices().begin())) == CGAL::ON_BOUNDED_SIDE ||
                       inside_b(mesh_a.point(*mesh_a.vertices().begin())) == CGAL::ON_BOUNDED_SIDE;
    bool answers[4];
    for (int mode = 0; mode < 4; ++mode) {
      pmorph::Collision_options options;
      options.all_colliding_pixels = false;
      options.solid = mode == 1;
      options.stack_surfaces = mode >= 2;
      answers[mode] = mode == 3 ? pmorph::collide(oriented_a, oriented_b, camera(256), options).collides
                                : pmorph::collide(a, b, camera(256), options).collides;
      false_negatives[mode] += truth && !answers[mode];
      false_positives[mode] += answers[mode] && !truth;
    }
    // The stack surfaces add estimates to the layer centres: every collision of the paper's test is kept.
    EXPECT_TRUE(answers[2] || !answers[0]) << "pose " << pose;
    positives += truth;
  }
  double error[4];
  const char* names[4] = {"surfaces:", "solid:   ", "stacks:  ", "oriented+stacks:"};
  for (int mode = 0; mode < 4; ++mode) {
    error[mode] = double(false_negatives[mode] + false_positives[mode]) / poses;
    std::cout << "[ mesh poses ] " << names[mode] << poses << " poses, " << positives << " colliding, "
              << false_negatives[mode] << " false negatives, " << false_positives[mode] << " false positives (error rate "
              << 100 * error[mode] << " %)\n";
  }
  EXPECT_GT(positives, 30);
  EXPECT_LT(positives, poses - 30);
  EXPECT_LE(error[0], 0.04);
  EXPECT_LE(error[1], 0.02);
  EXPECT_LE(error[3], 0.01);  // oriented splats with stack surfaces: measured 0.33 % (0 FN, 1 FP; ends only: 2 FN)
}

}  // namespace
