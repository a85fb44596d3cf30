// The morphological sampler Σ on dense samplings of shapes whose creases and surfaces are known exactly:
// a cube dilated by a cube (a cube: 12 exact creases, 8 corners), a box dilated by a ball (a rounded box:
// smooth, no crease at all) and the two sides of a thin sheet (close in space, different element centres).
#include <pmorph/error.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/sampling/morphological_sampler.h>
#include <pmorph/structuring_element/lp_ball.h>

#include "analytic_surfaces.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

namespace {

using pmorph::Morphological_samples;
using pmorph::Vector3;

constexpr double pi = 3.14159265358979323846;

Vector3 clamp_to_box(const Vector3& p, const Vector3& half) { return p.cwiseMax(-half).cwiseMin(half); }

// Dense jittered-grid sampling of the cube [-A, A]^3 = [-a, a]^3 dilated by the cube [-s, s]^3, A = a + s.
// The fitted element centre of a sample is its closest point on the input cube.
Morphological_samples dilated_cube(double a, double s, double h, unsigned seed) {
  const double A = a + s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 * h, 0.3 * h);
  const int m = int(std::ceil(2 * A / h));
  Morphological_samples d;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2)
      for (int u = 0; u < m; ++u)
        for (int v = 0; v < m; ++v) {
          Vector3 p, n = Vector3::Zero();
          const double x = std::clamp(-A + (u + 0.5) * (2 * A / m) + jitter(rng), -A, A);
          const double y = std::clamp(-A + (v + 0.5) * (2 * A / m) + jitter(rng), -A, A);
          p[axis] = side * A;
          p[(axis + 1) % 3] = x;
          p[(axis + 2) % 3] = y;
          n[axis] = side;
          d.cloud.push_back(p, n);
          d.centroids.push_back(clamp_to_box(p, Vector3::Constant(a)));
        }
  return d;
}

// Dense random sampling (uniform by area, about 1/h² per unit area) of the box of half sides `half` dilated
// by the ball of radius s: faces, quarter cylinders along the edges, sphere octants at the corners.
Morphological_samples rounded_box(const Vector3& half, double s, double h, unsigned seed, double& area) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss;
  Morphological_samples d;
  auto add = [&](const Vector3& c, const Vector3& n) {
    d.cloud.push_back(c + s * n, n);
    d.centroids.push_back(c);
  };
  area = 0;
  const double density = 1 / (h * h);
  for (int axis = 0; axis < 3; ++axis) {
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    const double face = 4 * half[i] * half[j];
    const double cylinder = 0.5 * pi * s * 2 * half[axis];
    area += 2 * face + 4 * cylinder;
    for (int side = -1; side <= 1; side += 2) {
      const int count = int(face * density);
      for (int k = 0; k < count; ++k) {
        Vector3 c, n = Vector3::Zero();
        c[axis] = side * half[axis];
        c[i] = (2 * uni(rng) - 1) * half[i];
        c[j] = (2 * uni(rng) - 1) * half[j];
        n[axis] = side;
        add(c, n);
      }
    }
    for (int si = -1; si <= 1; si += 2)
      for (int sj = -1; sj <= 1; sj += 2) {
        const int count = int(cylinder * density);
        for (int k = 0; k < count; ++k) {
          const double t = 0.5 * pi * uni(rng);
          Vector3 c, n = Vector3::Zero();
          c[axis] = (2 * uni(rng) - 1) * half[axis];
          c[i] = si * half[i];
          c[j] = sj * half[j];
          n[i] = si * std::cos(t);
          n[j] = sj * std::sin(t);
          add(c, n);
        }
      }
  }
  area += 4 * pi * s * s;
  const int count = int(4 * pi * s * s * density);
  for (int k = 0; k < count; ++k) {
    Vector3 n(gauss(rng), gauss(rng), gauss(rng));
    n.normalize();
    const Vector3 c(std::copysign(half.x(), n.x()), std::copysign(half.y(), n.y()), std::copysign(half.z(), n.z()));
    add(c, n);
  }
  return d;
}

// Dense random sampling of a closed cylinder (radius R, height 2H, flat caps): two circular creases of
// radius R between a curved side and a flat cap. Element centres: p - s n (a dilation by a ball of radius s).
Morphological_samples capped_cylinder(double R, double H, double s, double h, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  Morphological_samples d;
  auto add = [&](const Vector3& p, const Vector3& n) {
    d.cloud.push_back(p, n);
    d.centroids.push_back(p - s * n);
  };
  const double density = 1 / (h * h);
  for (int side = -1; side <= 1; side += 2) {
    const int count = int(pi * R * R * density);
    for (int k = 0; k < count; ++k) {
      const double r = R * std::sqrt(uni(rng)), t = 2 * pi * uni(rng);
      add(Vector3(r * std::cos(t), r * std::sin(t), side * H), Vector3(0, 0, side));
    }
  }
  const int count = int(2 * pi * R * 2 * H * density);
  for (int k = 0; k < count; ++k) {
    const double t = 2 * pi * uni(rng);
    add(Vector3(R * std::cos(t), R * std::sin(t), (2 * uni(rng) - 1) * H), Vector3(std::cos(t), std::sin(t), 0));
  }
  return d;
}

double distance_to_segment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

std::vector<std::array<Vector3, 2>> cube_edges(double A) {
  std::vector<std::array<Vector3, 2>> edges;
  for (int axis = 0; axis < 3; ++axis)
    for (int si = -1; si <= 1; si += 2)
      for (int sj = -1; sj <= 1; sj += 2) {
        Vector3 a, b;
        a[axis] = -A, b[axis] = A;
        a[(axis + 1) % 3] = b[(axis + 1) % 3] = si * A;
        a[(axis + 2) % 3] = b[(axis + 2) % 3] = sj * A;
        edges.push_back({a, b});
      }
  return edges;
}

// Nearest-neighbour distance of each point of `query` among `points` (itself excluded), brute force.
std::vector<double> nearest_distances(const std::vector<Vector3>& query, const std::vector<Vector3>& points) {
  std::vector<double> out(query.size(), std::numeric_limits<double>::infinity());
  for (std::size_t q = 0; q < query.size(); ++q)
    for (const Vector3& p : points) {
      const double d = (p - query[q]).squaredNorm();
      if (d > 0) out[q] = std::min(out[q], d);
    }
  for (double& d : out) d = std::sqrt(d);
  return out;
}

struct Blue_noise_quality {
  double relative_radius, mean_ratio;
};

// Relative radius (Lagae & Dutré 2008): the minimum distance over the radius of the densest (hexagonal)
// packing of that many points on that area, r_hex = sqrt(2 A / (sqrt(3) N)); also the mean NN ratio.
Blue_noise_quality quality(const std::vector<Vector3>& region, const std::vector<Vector3>& all, double area) {
  const std::vector<double> nn = nearest_distances(region, all);
  const double r_hex = std::sqrt(2 * area / (std::sqrt(3.0) * double(region.size())));
  double mean = 0;
  for (double d : nn) mean += d;
  mean /= double(nn.size());
  return {*std::min_element(nn.begin(), nn.end()) / r_hex, mean / r_hex};
}

struct Cube_case {
  double a = 0.46, s = 0.04;
  double A() const { return a + s; }
  double spacing() const { return pmorph::morphological_spacing(1.0, s); }  // PSS support ≫ s: σ_p = s / 2
  Morphological_samples dense = dilated_cube(a, s, spacing() / 3, 7);
};

const Cube_case& cube_case() {
  static const Cube_case c;
  return c;
}

const Morphological_samples& cube_result() {
  static const Morphological_samples r = pmorph::morphological_sample<CGAL::Parallel_tag>(
      cube_case().dense, cube_case().spacing(),
      pmorph::parameters::centroid_scale(cube_case().s, CGAL::parameters::random_seed(3u)));
  return r;
}

TEST(MorphologicalSampler, SpacingIsHalfTheSmallerScale) {
  EXPECT_DOUBLE_EQ(pmorph::morphological_spacing(0.3, 0.1), 0.05);
  EXPECT_DOUBLE_EQ(pmorph::morphological_spacing(0.1, 0.3), 0.05);
  EXPECT_THROW(pmorph::morphological_spacing(0.0, 0.1), pmorph::Parameter_error);
  EXPECT_THROW(pmorph::morphological_spacing(0.1, -1), pmorph::Parameter_error);
}

struct Crease_figures {
  double worst = 0;            // largest distance of a Π_1D* sample to the exact creases, in spacings
  double min_recall = 1;       // smallest share of a crease within one spacing of a Π_1D* sample
  double min_recall_all = 1;   // same with every sample of Σ
};

Crease_figures crease_figures(const Morphological_samples& r, double A, double h) {
  Crease_figures f;
  const std::vector<Vector3> features(r.cloud.points.begin(), r.cloud.points.begin() + std::ptrdiff_t(r.feature_count));
  const auto edges = cube_edges(A);
  for (const Vector3& p : features) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& e : edges) d = std::min(d, distance_to_segment(p, e[0], e[1]));
    f.worst = std::max(f.worst, d / h);
  }
  for (const auto& e : edges) {
    const int steps = 1000;
    int hit = 0, hit_all = 0;
    for (int k = 0; k <= steps; ++k) {
      const Vector3 q = e[0] + (e[1] - e[0]) * (double(k) / steps);
      auto near = [&](const Vector3& p) { return (p - q).norm() <= h; };
      hit += std::any_of(features.begin(), features.end(), near);
      hit_all += std::any_of(r.cloud.points.begin(), r.cloud.points.end(), near);
    }
    f.min_recall = std::min(f.min_recall, hit / double(steps + 1));
    f.min_recall_all = std::min(f.min_recall_all, hit_all / double(steps + 1));
  }
  return f;
}

TEST(MorphologicalSampler, CubeCreasesRecallAndPrecision) {
  const Cube_case& c = cube_case();
  const Morphological_samples& r = cube_result();
  const double h = c.spacing();
  ASSERT_GT(r.feature_count, 0u);
  const Crease_figures f = crease_figures(r, c.A(), h);
  // Precision: every sample of Π_1D* lies within 0.5 spacing of an exact crease.
  EXPECT_LE(f.worst, 0.5);
  // Recall, with Π_1D* alone (stricter than with all of Σ): >= 95 % of each crease within 1 spacing.
  EXPECT_GE(f.min_recall, 0.95);
  // Corners: one feature sample per cube corner, on it.
  EXPECT_EQ(r.corner_count, 8u);
  for (std::size_t k = 0; k < r.corner_count; ++k)
    EXPECT_NEAR(r.cloud.points[k].cwiseAbs().minCoeff(), c.A(), 0.5 * h) << "corner " << k;
  std::cout << "[ figures  ] cube: " << r.feature_count << " feature samples (" << r.corner_count
            << " corners), " << r.size() << " in all from " << c.dense.size() << "; worst crease distance "
            << f.worst << " spacing; min recall over the 12 creases " << f.min_recall << " (Pi_1D*), "
            << f.min_recall_all << " (all of Sigma)\n";
  RecordProperty("crease_recall_min", std::to_string(f.min_recall));
  RecordProperty("crease_precision_worst_over_spacing", std::to_string(f.worst));
}

// The same cube with noisy data: normals tilted by 1 degree (RMS per axis) and positions moved by 0.02 σ_p.
// The paper's ratio 10^3 allows about that much (at 2 degrees λ3 reaches 10^-3 λ2 and lines are lost; a
// threshold of 10^2 then recovers them).
TEST(MorphologicalSampler, CubeCreasesWithNoisyNormals) {
  Cube_case c;
  const double h = c.spacing();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> gauss;
  for (std::size_t i = 0; i < c.dense.size(); ++i) {
    const Vector3 tilt = (pi / 180) * Vector3(gauss(rng), gauss(rng), gauss(rng));
    c.dense.cloud.normals[i] = (c.dense.cloud.normals[i] + tilt).normalized();
    c.dense.cloud.points[i] += 0.02 * h * Vector3(gauss(rng), gauss(rng), gauss(rng));
  }
  const Morphological_samples r = pmorph::morphological_sample<CGAL::Parallel_tag>(
      c.dense, h, pmorph::parameters::centroid_scale(c.s));
  const Crease_figures f = crease_figures(r, c.A(), h);
  EXPECT_LE(f.worst, 0.5);
  EXPECT_GE(f.min_recall, 0.95);
  EXPECT_EQ(r.corner_count, 8u);
  std::cout << "[ figures  ] noisy cube: worst crease distance " << f.worst << " spacing; min recall "
            << f.min_recall << " (Pi_1D*)\n";
}

// A curved crease: with the paper's ratio 10^3 the weakest eigenvalue also carries the crease's own turning
// (about (ρ / R)² / 3 for a vicinity of radius ρ), so circles of radius above about 10 ρ are kept as lines
// (measured: 91 % recall at 8 ρ, 99 % at 12 ρ, 100 % at 30 ρ; a threshold of 10^2 keeps 8 ρ whole).
TEST(MorphologicalSampler, CurvedCreasesOfACylinder) {
  const double h = 0.02, rho = 2.5 * h, R = 12 * rho, H = 0.1;
  const Morphological_samples dense = capped_cylinder(R, H, 2 * h, h / 3, 3);
  const Morphological_samples r = pmorph::morphological_sample<CGAL::Parallel_tag>(dense, h);
  EXPECT_EQ(r.corner_count, 0u);
  double worst = 0;
  for (std::size_t k = 0; k < r.feature_count; ++k) {
    const Vector3& p = r.cloud.points[k];
    worst = std::max(worst, std::hypot(std::hypot(p.x(), p.y()) - R, std::abs(p.z()) - H) / h);
  }
  EXPECT_LE(worst, 0.5);
  const int steps = 2000;
  double min_recall = 1;
  for (int side = -1; side <= 1; side += 2) {
    int hit = 0;
    for (int k = 0; k < steps; ++k) {
      const double t = 2 * pi * k / steps;
      const Vector3 q(R * std::cos(t), R * std::sin(t), side * H);
      for (std::size_t j = 0; j < r.feature_count; ++j)
        if ((r.cloud.points[j] - q).norm() <= h) {
          ++hit;
          break;
        }
    }
    min_recall = std::min(min_recall, hit / double(steps));
  }
  EXPECT_GE(min_recall, 0.95);
  std::cout << "[ figures  ] capped cylinder, crease radius 12 x QEM radius: " << r.feature_count
            << " feature samples, worst crease distance " << worst << " spacing, min recall " << min_recall << "\n";
}

// The whole chain on a real dilation: a sampled box (exact surface model) dilated by a cube with
// pmorph::sample_morphology (dense, spacing σ_p / 3, with the fitted element centres), then Σ: the result is
// a box with 12 exact creases, which Π_1D* must find.
TEST(MorphologicalSampler, CreasesOfARealCubeDilation) {
  const Vector3 half(0.5, 0.4, 0.3);
  const double s = 0.1, support = 0.08;
  const double h = pmorph::morphological_spacing(support, s);  // 0.04
  const pmorph_test::Analytic_surface box(pmorph_test::Analytic_surface::box, half,
                                          pmorph_test::sample_box(half, 0.02), support);
  pmorph::Morphology_sampling_parameters dense_parameters;
  dense_parameters.spacing = h / 3;
  Morphological_samples dense;
  const pmorph::Morphology_report report = pmorph::sample_morphology(
      box, pmorph::Cube_element(s), pmorph::Morphology_side::dilation, dense_parameters, dense.cloud, &dense.centroids);
  ASSERT_EQ(report.status, pmorph::Morphology_status::success) << report.message;
  const Morphological_samples r = pmorph::morphological_sample<CGAL::Parallel_tag>(
      dense, h, pmorph::parameters::centroid_scale(s));
  const Vector3 big = half + Vector3::Constant(s);
  std::vector<std::array<Vector3, 2>> edges;
  for (int axis = 0; axis < 3; ++axis)
    for (int si = -1; si <= 1; si += 2)
      for (int sj = -1; sj <= 1; sj += 2) {
        Vector3 a, b;
        a[axis] = -big[axis], b[axis] = big[axis];
        a[(axis + 1) % 3] = b[(axis + 1) % 3] = si * big[(axis + 1) % 3];
        a[(axis + 2) % 3] = b[(axis + 2) % 3] = sj * big[(axis + 2) % 3];
        edges.push_back({a, b});
      }
  double worst = 0, min_recall = 1;
  for (std::size_t k = 0; k < r.feature_count; ++k) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& e : edges) d = std::min(d, distance_to_segment(r.cloud.points[k], e[0], e[1]));
    worst = std::max(worst, d / h);
  }
  for (const auto& e : edges) {
    const int steps = 500;
    int hit = 0;
    for (int k = 0; k <= steps; ++k) {
      const Vector3 q = e[0] + (e[1] - e[0]) * (double(k) / steps);
      for (std::size_t j = 0; j < r.feature_count; ++j)
        if ((r.cloud.points[j] - q).norm() <= h) {
          ++hit;
          break;
        }
    }
    min_recall = std::min(min_recall, hit / double(steps + 1));
  }
  EXPECT_LE(worst, 0.5);
  EXPECT_GE(min_recall, 0.95);
  EXPECT_EQ(r.corner_count, 8u);
  std::cout << "[ figures  ] real cube-by-cube dilation (" << dense.size() << " dense samples): "
            << r.feature_count << " feature samples, " << r.corner_count << " corners, worst crease distance "
            << worst << " spacing, min recall " << min_recall << "\n";
}

// The same box dilated by a ball with sample_morphology: a rounded box, smooth everywhere: no feature
// sample, and blue noise over the whole surface (area of the rounded box in closed form).
TEST(MorphologicalSampler, RealBallDilationHasNoCrease) {
  const Vector3 half(0.5, 0.4, 0.3);
  const double s = 0.1, support = 0.08;
  const double h = pmorph::morphological_spacing(support, s);
  const pmorph_test::Analytic_surface box(pmorph_test::Analytic_surface::box, half,
                                          pmorph_test::sample_box(half, 0.02), support);
  pmorph::Morphology_sampling_parameters dense_parameters;
  dense_parameters.spacing = h / 3;
  Morphological_samples dense;
  const pmorph::Morphology_report report = pmorph::sample_morphology(
      box, pmorph::Ball_element(s), pmorph::Morphology_side::dilation, dense_parameters, dense.cloud, &dense.centroids);
  ASSERT_EQ(report.status, pmorph::Morphology_status::success) << report.message;
  const Morphological_samples r = pmorph::morphological_sample<CGAL::Parallel_tag>(
      dense, h, pmorph::parameters::centroid_scale(s));
  EXPECT_EQ(r.feature_count, 0u);
  const Vector3 side = 2 * half;
  const double area = 2 * (side.x() * side.y() + side.y() * side.z() + side.z() * side.x()) +
                      2 * pi * s * side.sum() + 4 * pi * s * s;
  const Blue_noise_quality q = quality(r.cloud.points, r.cloud.points, area);
  EXPECT_GE(q.relative_radius, 0.65);
  std::cout << "[ figures  ] real ball dilation (" << dense.size() << " dense samples): " << r.size()
            << " samples, " << r.feature_count << " feature samples, relative radius " << q.relative_radius
            << ", mean NN ratio " << q.mean_ratio << "\n";
}

TEST(MorphologicalSampler, CubeFacesAreBlueNoise) {
  const Cube_case& c = cube_case();
  const Morphological_samples& r = cube_result();
  const double h = c.spacing(), A = c.A();
  // Face interiors farther than 3 spacings from every crease: smooth parts.
  const double inner = A - 3 * h;
  std::vector<Vector3> region;
  for (std::size_t k = r.feature_count; k < r.size(); ++k) {
    const Vector3 a = r.cloud.points[k].cwiseAbs();
    int on_face = 0, inside = 0;
    for (int i = 0; i < 3; ++i) on_face += a[i] > A - 1e-12, inside += a[i] < inner;
    if (on_face == 1 && inside == 2) region.push_back(r.cloud.points[k]);
  }
  const double area = 6 * (2 * inner) * (2 * inner);
  const Blue_noise_quality q = quality(region, r.cloud.points, area);
  EXPECT_GE(q.relative_radius, 0.65);
  std::cout << "[ figures  ] cube faces: relative radius " << q.relative_radius << ", mean NN ratio "
            << q.mean_ratio << " (" << region.size() << " samples)\n";
  RecordProperty("relative_radius", std::to_string(q.relative_radius));
  RecordProperty("mean_nn_ratio", std::to_string(q.mean_ratio));
  // No two samples of Σ closer than σ_p in the 6D metric (Eq. 17-18), except pairs of feature samples,
  // which are at least σ_p apart in space.
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = i + 1; j < r.size(); ++j) {
      const double d2 = (r.cloud.points[i] - r.cloud.points[j]).squaredNorm() / (h * h) +
                        (r.centroids[i] - r.centroids[j]).squaredNorm() / (c.s * c.s);
      if (i < r.feature_count && j < r.feature_count) continue;
      ASSERT_GE(d2, 1.0 - 1e-9) << i << " " << j;
    }
}

TEST(MorphologicalSampler, RoundedBoxHasNoCreaseAndIsBlueNoise) {
  const Vector3 half(0.4, 0.3, 0.2);
  const double s = 0.05, h = pmorph::morphological_spacing(1.0, s);
  double area = 0;
  const Morphological_samples dense = rounded_box(half, s, h / 4, 11, area);
  const Morphological_samples r = pmorph::morphological_sample<CGAL::Parallel_tag>(
      dense, h, pmorph::parameters::centroid_scale(s));
  // Rounded edges are developable (the QEM ratio alone would call them lines), but they are not creases.
  EXPECT_EQ(r.feature_count, 0u);
  const Blue_noise_quality q = quality(r.cloud.points, r.cloud.points, area);
  EXPECT_GE(q.relative_radius, 0.65);
  std::cout << "[ figures  ] rounded box: " << r.size() << " samples from " << dense.size()
            << ", relative radius " << q.relative_radius << ", mean NN ratio " << q.mean_ratio << "\n";
}

// Two sides of a sheet thinner than the spacing: fitted by element centres 2s apart, so in 6D the sides are
// far apart and each keeps the sampling density of a lone side. With equal centres they would merge.
TEST(MorphologicalSampler, ThinSheetKeepsBothSides) {
  const double s = 0.05, h = pmorph::morphological_spacing(1.0, s), t = 0.2 * h, step = h / 4;
  auto sheet = [&](bool both, bool distinct_centroids) {
    Morphological_samples d;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> jitter(-0.3 * step, 0.3 * step);
    const int m = int(1.0 / step);
    for (int side = 1; side >= (both ? -1 : 1); side -= 2)
      for (int u = 0; u < m; ++u)
        for (int v = 0; v < m; ++v) {
          const Vector3 n(0, 0, side);
          const Vector3 p(-0.5 + (u + 0.5) * step + jitter(rng), -0.5 + (v + 0.5) * step + jitter(rng), side * t / 2);
          d.cloud.push_back(p, n);
          d.centroids.push_back(distinct_centroids ? Vector3(p - s * n) : Vector3(p.x(), p.y(), 0));
        }
    return pmorph::morphological_sample(d, h, pmorph::parameters::centroid_scale(s));
  };
  const Morphological_samples one = sheet(false, true), two = sheet(true, true), merged = sheet(true, false);
  std::size_t top = 0, bottom = 0;
  for (const Vector3& p : two.cloud.points) (p.z() > 0 ? top : bottom) += 1;
  EXPECT_EQ(two.feature_count, 0u);
  EXPECT_GE(double(top), 0.9 * double(one.size()));
  EXPECT_GE(double(bottom), 0.9 * double(one.size()));
  // The control: without distinct centroids the two sides are one surface in 6D and share one sampling.
  EXPECT_LT(double(merged.size()), 1.3 * double(one.size()));
  std::cout << "[ figures  ] thin sheet: one side alone " << one.size() << ", both sides " << top << " + "
            << bottom << ", both sides with equal centroids " << merged.size() << "\n";
}

bool identical(const Morphological_samples& a, const Morphological_samples& b) {
  return a.cloud.points == b.cloud.points && a.cloud.normals == b.cloud.normals && a.centroids == b.centroids &&
         a.feature_count == b.feature_count && a.corner_count == b.corner_count;
}

TEST(MorphologicalSampler, DeterministicWithOneAndTwoThreads) {
  const Cube_case& c = cube_case();
  auto np = pmorph::parameters::centroid_scale(c.s, CGAL::parameters::random_seed(3u));
  const Morphological_samples seq = pmorph::morphological_sample<CGAL::Sequential_tag>(c.dense, c.spacing(), np);
  Morphological_samples one_thread;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one_thread = pmorph::morphological_sample<CGAL::Parallel_tag>(c.dense, c.spacing(), np);
  }
  Morphological_samples two_threads;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two_threads = pmorph::morphological_sample<CGAL::Parallel_tag>(c.dense, c.spacing(), np);
  }
  EXPECT_TRUE(identical(seq, cube_result()));
  EXPECT_TRUE(identical(seq, one_thread));
  EXPECT_TRUE(identical(seq, two_threads));
  // Another seed gives another sampling.
  const Morphological_samples other = pmorph::morphological_sample<CGAL::Parallel_tag>(
      c.dense, c.spacing(), pmorph::parameters::centroid_scale(c.s, CGAL::parameters::random_seed(4u)));
  EXPECT_FALSE(identical(seq, other));
}

// Degenerate but valid inputs: one point, many copies of one point, a shape far from the origin.
TEST(MorphologicalSampler, DegenerateInputs) {
  Morphological_samples one;
  one.cloud.push_back(Vector3(1, 2, 3), Vector3(0, 0, 1));
  one.centroids.push_back(Vector3(1, 2, 2.9));
  EXPECT_EQ(pmorph::morphological_sample(one, 0.1).size(), 1u);
  Morphological_samples copies;
  for (int i = 0; i < 500; ++i) {
    copies.cloud.push_back(Vector3(1, 2, 3), Vector3(0, 0, 1));
    copies.centroids.push_back(Vector3(1, 2, 2.9));
  }
  const Morphological_samples c = pmorph::morphological_sample<CGAL::Parallel_tag>(copies, 0.1);
  EXPECT_EQ(c.size(), 1u);
  // Translating the input by 10^6 moves the output along (the 6D metric is translation invariant); a few
  // samples may change where rounding flips a comparison, so compare the counts.
  const Morphological_samples near = pmorph::morphological_sample(dilated_cube(0.46, 0.04, 0.02, 2), 0.04);
  Morphological_samples far = dilated_cube(0.46, 0.04, 0.02, 2);
  for (Vector3& p : far.cloud.points) p += Vector3::Constant(1e6);
  for (Vector3& p : far.centroids) p += Vector3::Constant(1e6);
  const Morphological_samples moved = pmorph::morphological_sample(far, 0.04);
  EXPECT_NEAR(double(moved.size()), double(near.size()), 0.02 * double(near.size()));
  EXPECT_EQ(moved.corner_count, near.corner_count);
}

TEST(MorphologicalSampler, BadInputAndCancellation) {
  Morphological_samples d = dilated_cube(0.46, 0.04, 0.01, 1);
  EXPECT_THROW(pmorph::morphological_sample(d, 0.0), pmorph::Parameter_error);
  EXPECT_THROW(pmorph::morphological_sample(d, 0.02, pmorph::parameters::feature_threshold(0.5)),
               pmorph::Parameter_error);
  Morphological_samples no_centroids = d;
  no_centroids.centroids.pop_back();
  EXPECT_THROW(pmorph::morphological_sample(no_centroids, 0.02), pmorph::Input_error);
  Morphological_samples nan = d;
  nan.cloud.points[5].x() = std::nan("");
  EXPECT_THROW(pmorph::morphological_sample(nan, 0.02), pmorph::Input_error);
  EXPECT_EQ(pmorph::morphological_sample(Morphological_samples(), 0.02).size(), 0u);
  int calls = 0;
  const Morphological_samples stopped = pmorph::morphological_sample<CGAL::Parallel_tag>(
      d, 0.02, CGAL::parameters::callback(std::function<bool(double)>([&](double) { return ++calls < 2; })));
  EXPECT_EQ(stopped.size(), 0u);
}

}  // namespace
