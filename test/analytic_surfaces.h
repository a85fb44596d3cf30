// Test-only exact surfaces: a sphere and an axis-aligned box as Point_set_surface models whose value,
// gradient and projection are closed-form, and samplings of them. They are the independent references of
// the morphology tests (the PSS models are tested on their own).
#ifndef PMORPH_TEST_ANALYTIC_SURFACES_H
#define PMORPH_TEST_ANALYTIC_SURFACES_H

#include <pmorph/pss/point_set_surface.h>

#include <cmath>
#include <random>

namespace pmorph_test {

using pmorph::Vector3;

/// Signed distance to an axis-aligned box of the given half sides centred at the origin, with its
/// closest surface point.
inline double box_distance(const Vector3& x, const Vector3& half, Vector3* closest = nullptr) {
  const Vector3 q = x.cwiseAbs() - half;
  if ((q.array() > 0).any()) {
    const Vector3 c = x.cwiseMax(-half).cwiseMin(half);
    if (closest) *closest = c;
    return (x - c).norm();
  }
  int k = 0;
  q.maxCoeff(&k);
  if (closest) {
    *closest = x;
    (*closest)[k] = x[k] >= 0 ? half[k] : -half[k];
  }
  return q[k];
}

/// Signed distance to the box rounded by r (the box dilated by a ball of radius r).
inline double rounded_box_distance(const Vector3& x, const Vector3& half, double r) { return box_distance(x, half) - r; }

class Analytic_surface : public pmorph::Point_set_surface {
 public:
  enum Shape { sphere, box };
  Analytic_surface(Shape shape, Vector3 size, pmorph::Oriented_point_cloud samples, double support)
      : shape_(shape), size_(size), samples_(std::move(samples)), support_(support) {}

  double value(const Vector3& x) const override {
    return shape_ == sphere ? x.norm() - size_.x() : box_distance(x, size_);
  }
  Vector3 gradient(const Vector3& x) const override { return project(x).normal; }
  pmorph::Surface_projection project(const Vector3& x) const override {
    pmorph::Surface_projection r;
    r.status = pmorph::Projection_status::converged;
    if (shape_ == sphere) {
      const Vector3 u = x.norm() > 0 ? Vector3(x.normalized()) : Vector3::UnitZ();
      r.point = size_.x() * u;
      r.normal = u;
      return r;
    }
    Vector3 c;
    const double d = box_distance(x, size_, &c);
    r.point = c;
    if (d > 0) {
      r.normal = (x - c).normalized();
    } else {
      int k = 0;
      (x.cwiseAbs() - size_).maxCoeff(&k);
      r.normal = Vector3::Zero();
      r.normal[k] = x[k] >= 0 ? 1 : -1;
    }
    return r;
  }
  bool is_inside(const Vector3& x) const override { return value(x) < 0; }
  bool is_defined_at(const Vector3& x) const override { return std::abs(value(x)) < support_; }
  const pmorph::Oriented_point_cloud& samples() const override { return samples_; }
  pmorph::Surface_kind kind() const override { return pmorph::Surface_kind::imls; }
  double support() const override { return support_; }
  const pmorph::Pss_parameters& parameters() const override { return parameters_; }

 private:
  Shape shape_;
  Vector3 size_;
  pmorph::Oriented_point_cloud samples_;
  double support_;
  pmorph::Pss_parameters parameters_;
};

/// A Fibonacci sampling of the sphere of radius r with n points (outward normals).
inline pmorph::Oriented_point_cloud sample_sphere(double r, int n) {
  pmorph::Oriented_point_cloud c;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, rho = std::sqrt(1 - z * z), t = golden * i;
    const Vector3 u(rho * std::cos(t), rho * std::sin(t), z);
    c.push_back(r * u, u);
  }
  return c;
}

/// A jittered grid sampling of the box surface with spacing about h (face normals; edge samples belong
/// to one face).
inline pmorph::Oriented_point_cloud sample_box(const Vector3& half, double h, unsigned seed = 1) {
  pmorph::Oriented_point_cloud c;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  for (int axis = 0; axis < 3; ++axis)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const int na = std::max(1, int(std::ceil(2 * half[a] / h))), nb = std::max(1, int(std::ceil(2 * half[b] / h)));
      for (int i = 0; i <= na; ++i)
        for (int j = 0; j <= nb; ++j) {
          Vector3 p;
          p[axis] = sgn * half[axis];
          const double ua = std::clamp((i + (i > 0 && i < na ? jitter(rng) : 0)) / na, 0.0, 1.0);
          const double ub = std::clamp((j + (j > 0 && j < nb ? jitter(rng) : 0)) / nb, 0.0, 1.0);
          p[a] = -half[a] + 2 * half[a] * ua;
          p[b] = -half[b] + 2 * half[b] * ub;
          Vector3 n = Vector3::Zero();
          n[axis] = sgn;
          c.push_back(p, n);
        }
    }
  return c;
}

}  // namespace pmorph_test

#endif  // PMORPH_TEST_ANALYTIC_SURFACES_H
