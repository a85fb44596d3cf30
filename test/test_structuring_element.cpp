// Structuring elements (Sec. 3.2) against closed forms, brute-force support functions and finite differences.
#include <pmorph/structuring_element/structuring_element.h>
#include <pmorph/structuring_element/varying_scale.h>

#include "analytic_surfaces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

using namespace pmorph;

namespace {

std::vector<Vector3> random_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vector3> d;
  for (int i = 0; i < n; ++i) d.push_back(Vector3(g(rng), g(rng), g(rng)).normalized());
  return d;
}

// max over boundary points b = s u / |u|_p of b . d, over many directions u: an independent support function.
template <typename Element>
double brute_extent(const Element& e, const Vector3& d, double p) {
  double best = -1e300;
  for (const Vector3& u : random_directions(40000, 7)) {
    double n = 0;
    if (std::isinf(p)) n = u.cwiseAbs().maxCoeff();
    else {
      for (int i = 0; i < 3; ++i) n += std::pow(std::abs(u[i]), p);
    }
    if (!std::isinf(p)) n = std::pow(n, 1 / p);
    best = std::max(best, (e.scale() * u / n).dot(d));
  }
  return best;
}

template <typename Element>
void expect_gradient_matches_differences(const Element& e, const Vector3& y) {
  const double h = 1e-6;
  Vector3 fd;
  for (int a = 0; a < 3; ++a) {
    Vector3 dp = y, dm = y;
    dp[a] += h;
    dm[a] -= h;
    fd[a] = (e.value(dp) - e.value(dm)) / (2 * h);
  }
  EXPECT_LT((fd - e.gradient(y)).norm(), 1e-4) << y.transpose();
}

}  // namespace

TEST(StructuringElement, SphereIsTheEuclideanBall) {
  const Ball_element b(0.5);
  for (const Vector3& d : random_directions(50, 1)) {
    EXPECT_NEAR(b.value(0.8 * d), 0.3, 1e-12);
    EXPECT_NEAR(b.extent(d), 0.5, 1e-12);
    EXPECT_NEAR((b.support_point(d) - 0.5 * d).norm(), 0, 1e-12);
    EXPECT_NEAR((b.gradient(2 * d) - d).norm(), 0, 1e-12);
    EXPECT_NEAR(b.value_at(d, d + 0.25 * d), -0.25, 1e-12);
  }
  EXPECT_DOUBLE_EQ(b.bounding_radius(), 0.5);
  EXPECT_DOUBLE_EQ(b.inner_radius(), 0.5);
  EXPECT_DOUBLE_EQ(b.minimum(), -0.5);
}

TEST(StructuringElement, CubeOctahedronAndLpMatchTheirNormsAndSupportFunctions) {
  const Cube_element cube(1.0);
  const Octahedron_element octa(1.0);
  const Lp_ball_element l3(1.0, Lp_norm(3));
  EXPECT_DOUBLE_EQ(cube.value(Vector3(0.5, -2, 1)), 1.0);
  EXPECT_DOUBLE_EQ(octa.value(Vector3(0.5, -2, 1)), 2.5);
  EXPECT_NEAR(l3.value(Vector3(1, 1, 1)), std::cbrt(3.0) - 1, 1e-12);
  EXPECT_NEAR(cube.bounding_radius(), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(octa.inner_radius(), 1 / std::sqrt(3.0), 1e-12);
  for (const Vector3& d : random_directions(6, 2)) {
    // Polytopes: the support function is the max over the vertices.
    double cube_ref = -1e300, octa_ref = -1e300;
    for (int v = 0; v < 8; ++v)
      cube_ref = std::max(cube_ref, Vector3(v & 1 ? 1 : -1, v & 2 ? 1 : -1, v & 4 ? 1 : -1).dot(d));
    for (int a = 0; a < 3; ++a) octa_ref = std::max(octa_ref, std::abs(d[a]));
    EXPECT_NEAR(cube.extent(d), cube_ref, 1e-12);
    EXPECT_NEAR(octa.extent(d), octa_ref, 1e-12);
    EXPECT_LE(brute_extent(cube, d, INFINITY), cube.extent(d) + 1e-12);
    EXPECT_NEAR(l3.extent(d), brute_extent(l3, d, 3), 2e-3);
    // The support point is on the boundary and attains the extent.
    EXPECT_NEAR(l3.value(l3.support_point(d)), 0, 1e-9);
    EXPECT_NEAR(l3.support_point(d).dot(d), l3.extent(d), 1e-9);
    EXPECT_NEAR(cube.support_point(d).dot(d), cube.extent(d), 1e-12);
    EXPECT_NEAR(octa.support_point(d).dot(d), octa.extent(d), 1e-12);
  }
  for (const Vector3& d : random_directions(20, 3)) {
    expect_gradient_matches_differences(cube, 1.3 * d);
    expect_gradient_matches_differences(octa, 1.3 * d);
    expect_gradient_matches_differences(l3, 1.3 * d);
    expect_gradient_matches_differences(Lp_ball_element(2.0, Lp_norm(1.5)), 0.7 * d);
  }
}

// The face of a polytope whose normal cone holds a normal (up to a tolerance on its components): its
// dimension, and along each direction returned the face's centre stays on the element's boundary and on the
// supporting plane of the exact normal (value 0, b . n = h(n)). Smooth elements have no such faces.
TEST(StructuringElement, SupportFacesOfTheCubeAndTheOctahedron) {
  struct Case {
    Vector3 tilted, exact;
    int cube, octahedron;
  };
  const Case cases[] = {{Vector3(1, 0.02, -0.01), Vector3(1, 0, 0), 2, 0},
                        {Vector3(1, 1, 0.01), Vector3(1, 1, 0), 1, 1},
                        {Vector3(1, 0.7, 0.4), Vector3(1, 0.7, 0.4), 0, 0},
                        {Vector3(1, -1.01, 0.99), Vector3(1, -1, 1), 0, 2}};
  const Cube_element cube(1.0);
  const Octahedron_element octa(1.0);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.6, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  const Cube_element rotated(1.0, Linf_norm(), r);
  const auto check = [](const auto& element, const Case& c, int expected) {
    Vector3 directions[2];
    const int k = element.support_face_directions(c.tilted.normalized(), 0.05, directions);
    ASSERT_EQ(k, expected) << c.tilted.transpose();
    const Vector3 n = c.exact.normalized();
    // The face's centre: the mean of the support points of the exact normal tilted every way.
    Vector3 centre = Vector3::Zero();
    for (int v = 0; v < 8; ++v)
      centre += element.support_point((n + 1e-6 * Vector3(v & 1 ? 1 : -1, v & 2 ? 1 : -1, v & 4 ? 1 : -1)).normalized());
    centre /= 8;
    for (int i = 0; i < k; ++i) {
      EXPECT_NEAR(directions[i].norm(), 1, 1e-12);
      for (int j = 0; j < i; ++j) EXPECT_NEAR(directions[i].dot(directions[j]), 0, 1e-12);
      for (double t : {-0.05, 0.05}) {
        const Vector3 b = centre + t * directions[i];
        EXPECT_NEAR(element.value(b), 0, 1e-9);
        EXPECT_NEAR(b.dot(n), element.extent(n), 1e-9);
      }
    }
  };
  for (const Case& c : cases) {
    check(cube, c, c.cube);
    check(octa, c, c.octahedron);
    Vector3 plain[2], turned[2];
    const int k = cube.support_face_directions(c.tilted.normalized(), 0.05, plain);
    ASSERT_EQ(rotated.support_face_directions(r * c.tilted.normalized(), 0.05, turned), k);
    for (int i = 0; i < k; ++i) EXPECT_NEAR(std::abs(turned[i].dot(r * plain[i])), 1, 1e-12);
  }
  Vector3 directions[2];
  EXPECT_EQ(Ball_element(1.0).support_face_directions(Vector3(1, 0, 0), 0.05, directions), 0);
  EXPECT_EQ(Lp_ball_element(1.0, Lp_norm(3)).support_face_directions(Vector3(1, 0, 0), 0.05, directions), 0);
}

TEST(StructuringElement, LargeExponentDoesNotOverflow) {
  const Lp_ball_element e(1.0, Lp_norm(400));
  EXPECT_NEAR(e.value(Vector3(10, 3, -2)), 9.0, 1e-9);
  EXPECT_TRUE(std::isfinite(e.gradient(Vector3(10, 3, -2)).norm()));
}

TEST(StructuringElement, RotatedCubeIsTheCubeInTheRotatedFrame) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.6, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  const Cube_element rotated(1.0, Linf_norm(), r), plain(1.0);
  for (const Vector3& d : random_directions(30, 4)) {
    const Vector3 y = 1.7 * d;
    EXPECT_NEAR(rotated.value(r * y), plain.value(y), 1e-12);
    EXPECT_NEAR(rotated.extent(r * d), plain.extent(d), 1e-12);
    EXPECT_NEAR((rotated.gradient(r * y) - r * plain.gradient(y)).norm(), 0, 1e-12);
  }
  Eigen::Matrix3d skew = Eigen::Matrix3d::Identity();
  skew(0, 1) = 0.5;
  EXPECT_THROW(Cube_element(1.0, Linf_norm(), skew), Parameter_error);
}

TEST(StructuringElement, BadParametersAreRejected) {
  EXPECT_THROW(Lp_norm(0.5), Parameter_error);
  EXPECT_THROW(Ball_element(0.0), Parameter_error);
  EXPECT_THROW(Ball_element(-1.0), Parameter_error);
  EXPECT_THROW(make_structuring_element("lp:0.7", 1.0), Parameter_error);
  EXPECT_THROW(make_structuring_element("lp:abc", 1.0), Parameter_error);
  EXPECT_THROW(make_structuring_element("torus", 1.0), Parameter_error);
}

TEST(StructuringElement, RuntimeSelectionByName) {
  EXPECT_EQ(name_of(make_structuring_element("sphere", 2.0)), "sphere");
  EXPECT_EQ(name_of(make_structuring_element("cube", 2.0)), "cube");
  EXPECT_EQ(name_of(make_structuring_element("octahedron", 2.0)), "octahedron");
  EXPECT_EQ(name_of(make_structuring_element("lp:inf", 2.0)), "cube");
  EXPECT_TRUE(std::holds_alternative<Lp_ball_element>(make_structuring_element("lp:4", 2.0)));
  EXPECT_EQ(name_of(make_structuring_element("lp:4", 2.0)), "lp:4");
  EXPECT_EQ(name_of(make_structuring_element("lp:2.5", 2.0)), "lp:2.5");
  EXPECT_DOUBLE_EQ(scale_of(make_structuring_element("lp:4", 2.0)), 2.0);
  const auto e = make_structuring_element("lp:4", 1.0);
  EXPECT_NEAR(std::get<Lp_ball_element>(e).value(Vector3(1, 1, 0)), std::pow(2.0, 0.25) - 1, 1e-12);
}

TEST(StructuringElement, PointSampledSphereApproximatesTheBall) {
  // Any centre and size: the sampling is normalised to bounding radius 1, then scaled.
  auto cloud = pmorph_test::sample_sphere(3.0, 2000);
  for (Vector3& p : cloud.points) p += Vector3(10, -4, 2);
  const Point_sampled_element e(cloud, 0.5);
  EXPECT_DOUBLE_EQ(e.bounding_radius(), 0.5);
  EXPECT_NEAR(e.inner_radius(), 0.5, 0.01);
  EXPECT_NEAR(e.minimum(), -0.5, 0.01);
  for (const Vector3& d : random_directions(100, 5)) {
    for (double r : {0.3, 0.5, 0.6, 1.0}) EXPECT_NEAR(e.value(r * d), r - 0.5, 0.01) << r;
    EXPECT_LT((e.gradient(0.55 * d) - d).norm(), 0.05);
    EXPECT_NEAR(e.extent(d), 0.5, 0.01);
    EXPECT_NEAR(e.support_point(d).norm(), 0.5, 2e-3);  // bbox centre of the sampling
  }
}

TEST(StructuringElement, PointSampledBoxAndItsReflection) {
  auto cloud = pmorph_test::sample_box(Vector3(1.0, 0.5, 0.25), 0.05);
  const Point_sampled_element e(cloud, 1.0);
  const Point_sampled_element r = e.reflection();
  const double radius = Vector3(1.0, 0.5, 0.25).norm();
  for (const Vector3& d : random_directions(100, 6)) {
    const Vector3 y = 0.7 * d;
    EXPECT_NEAR(r.value(y), e.value(-y), 1e-9);
    // Near the box the field is a distance to it (box normalised to bounding radius 1).
    const double reference = pmorph_test::box_distance(y * radius, Vector3(1.0, 0.5, 0.25)) / radius;
    if (std::abs(reference) < 0.05) {
      EXPECT_NEAR(e.value(y), reference, 0.02);
    }
  }
  // A tetrahedron is not symmetric: the reflection must be B†(y) = B(-y), not B itself.
  Oriented_point_cloud tetra;
  const Vector3 v[4] = {Vector3(1, 1, 1), Vector3(1, -1, -1), Vector3(-1, 1, -1), Vector3(-1, -1, 1)};
  for (int f = 0; f < 4; ++f) {
    const Vector3 a = v[(f + 1) % 4], b = v[(f + 2) % 4], c = v[(f + 3) % 4];
    const Vector3 n = -v[f].normalized();  // the face opposite v[f] faces away from it
    for (int i = 0; i <= 30; ++i)
      for (int j = 0; i + j <= 30; ++j) tetra.push_back(a + (b - a) * i / 30.0 + (c - a) * j / 30.0, n);
  }
  const Point_sampled_element t(tetra, 1.0);
  const Point_sampled_element tr = t.reflection();
  EXPECT_GT(std::abs(t.value(Vector3(0.5, 0.5, 0.5)) - t.value(Vector3(-0.5, -0.5, -0.5))), 0.1);
  for (const Vector3& d : random_directions(50, 8)) EXPECT_NEAR(tr.value(0.6 * d), t.value(-0.6 * d), 1e-9);
  EXPECT_NEAR(t.extent(Vector3(1, 1, 1).normalized()), 1.0, 1e-9);
  EXPECT_NEAR(tr.extent(Vector3(1, 1, 1).normalized()), 1 / 3.0, 1e-9);
  Oriented_point_cloud inside_out = cloud;
  for (Vector3& n : inside_out.normals) n = -n;
  EXPECT_THROW(Point_sampled_element(inside_out, 1.0), Parameter_error);
  EXPECT_THROW(Point_sampled_element(Oriented_point_cloud{}, 1.0), Input_error);
}

TEST(StructuringElement, SpatiallyVaryingScale) {
  const Spatially_varying_element<Ball_element> e(
      [](const Vector3& c) { return Ball_element(0.1 + 0.05 * std::abs(c.x())); }, 0.2, 0.1);
  const Vector3 c(2, 0, 0), x(2, 0.5, 0);
  EXPECT_NEAR(e.value_at(c, x), 0.5 - 0.2, 1e-12);
  EXPECT_NEAR(e.value_at(Vector3::Zero(), Vector3(0, 0.5, 0)), 0.5 - 0.1, 1e-12);
  EXPECT_NEAR(e.extent_at(c, Vector3::UnitY()), 0.2, 1e-12);
  EXPECT_NEAR(e.reflection().value_at(c, x), 0.3, 1e-12);
  EXPECT_THROW(Spatially_varying_element<Ball_element>({}, 1, 1), Parameter_error);
}

TEST(StructuringElement, LinearScaleRampOnLpBalls) {
  const Linear_scale_ramp ramp{Vector3(-1, 0, 0), Vector3(1, 0, 0), 0.1, 0.3};
  EXPECT_NEAR(ramp(Vector3(-1, 5, 2)), 0.1, 1e-15);
  EXPECT_NEAR(ramp(Vector3(0, -3, 7)), 0.2, 1e-15);
  EXPECT_NEAR(ramp(Vector3(3, 0, 0)), 0.3, 1e-15);  // constant beyond the ends
  EXPECT_NEAR(ramp(Vector3(-7, 1, 0)), 0.1, 1e-15);
  // A cube of half side s(c): at c = (0.5, 0, 0), s = 0.25.
  const auto cube = make_varying_scale_element(Cube_element(1.0), ramp);
  EXPECT_NEAR(cube.value_at(Vector3(0.5, 0, 0), Vector3(0.5, 0.1, 0.4)), 0.4 - 0.25, 1e-12);
  EXPECT_NEAR(cube.extent_at(Vector3(0.5, 0, 0), Vector3::UnitY()), 0.25, 1e-12);
  EXPECT_NEAR(cube.bounding_radius(), 0.3 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(cube.inner_radius(), 0.1, 1e-12);
  // The rotation is kept: a cube turned by 45 degrees about z reaches (0.3, 0.3, 0) with |R^T y|_inf = 0.3 sqrt 2.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(M_PI / 4, Vector3::UnitZ()).toRotationMatrix();
  const auto turned = make_varying_scale_element(Cube_element(1.0, Linf_norm(), turn), ramp);
  EXPECT_NEAR(turned.value_at(Vector3::Zero(), Vector3(0.3, 0.3, 0)), 0.3 * std::sqrt(2.0) - 0.2, 1e-12);
  // Scales outside the given bounds are clamped to them.
  const auto clamped = make_varying_scale_element(Ball_element(1.0), [](const Vector3& c) { return c.x(); }, 0.1, 0.5);
  EXPECT_NEAR(clamped.value_at(Vector3(2, 0, 0), Vector3(2, 1, 0)), 1 - 0.5, 1e-12);
  EXPECT_NEAR(clamped.value_at(Vector3(-2, 0, 0), Vector3(-2, 1, 0)), 1 - 0.1, 1e-12);
  EXPECT_NEAR(clamped.value_at(Vector3(0.3, 0, 0), Vector3(0.3, 1, 0)), 1 - 0.3, 1e-12);
  EXPECT_THROW(make_varying_scale_element(Ball_element(1.0), ramp, 0, 1), Parameter_error);
  EXPECT_THROW(make_varying_scale_element(Ball_element(1.0), ramp, 0.5, 0.4), Parameter_error);
}
