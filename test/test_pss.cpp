// The four point set surfaces against analytic shapes: sphere, plane, torus and cube.
#include <pmorph/error.h>
#include <pmorph/mean_spacing.h>
#include <pmorph/pss/apss.h>
#include <pmorph/pss/imls.h>
#include <pmorph/pss/project_points.h>
#include <pmorph/pss/rimls.h>
#include <pmorph/pss/spss.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <vector>

using pmorph::Oriented_point_cloud;
using pmorph::Projection_status;
using pmorph::Surface_kind;
using pmorph::Vector3;

namespace {

const Surface_kind all_kinds[] = {Surface_kind::spss, Surface_kind::apss, Surface_kind::rimls, Surface_kind::imls};
constexpr double noise = 0.005;

/// An analytic shape: exact signed distance (negative inside), its outward normal at the closest point, and
/// an area-uniform sampler of its surface.
struct Shape {
  std::string name;
  std::function<double(const Vector3&)> distance;
  std::function<Vector3(const Vector3&)> normal;
  std::function<void(std::mt19937&, Vector3&, Vector3&)> sample;
  /// Where queries are taken for the accuracy checks (away from borders and edges).
  std::function<bool(const Vector3&)> interior = [](const Vector3&) { return true; };
};

Shape sphere() {
  Shape s;
  s.name = "sphere";
  s.distance = [](const Vector3& x) { return x.norm() - 1; };
  s.normal = [](const Vector3& x) { return Vector3(x.normalized()); };
  s.sample = [](std::mt19937& rng, Vector3& p, Vector3& n) {
    std::normal_distribution<double> g;
    n = Vector3(g(rng), g(rng), g(rng)).normalized();
    p = n;
  };
  return s;
}

Shape plane() {
  Shape s;
  s.name = "plane";
  s.distance = [](const Vector3& x) { return x.z(); };
  s.normal = [](const Vector3&) { return Vector3(0, 0, 1); };
  s.sample = [](std::mt19937& rng, Vector3& p, Vector3& n) {
    std::uniform_real_distribution<double> u(-1, 1);
    p = Vector3(u(rng), u(rng), 0);
    n = Vector3(0, 0, 1);
  };
  s.interior = [](const Vector3& x) { return std::abs(x.x()) < 0.7 && std::abs(x.y()) < 0.7; };
  return s;
}

constexpr double R = 1, r = 0.4;  // torus radii

Shape torus() {
  Shape s;
  s.name = "torus";
  s.distance = [](const Vector3& x) { return std::hypot(std::hypot(x.x(), x.y()) - R, x.z()) - r; };
  s.normal = [](const Vector3& x) {
    const double rho = std::hypot(x.x(), x.y());
    const Vector3 c(R * x.x() / rho, R * x.y() / rho, 0);
    return Vector3((x - c).normalized());
  };
  s.sample = [](std::mt19937& rng, Vector3& p, Vector3& n) {
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), accept(0, R + r);
    for (;;) {  // area element proportional to R + r cos(v)
      const double u = angle(rng), v = angle(rng);
      if (accept(rng) > R + r * std::cos(v)) continue;
      n = Vector3(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      p = Vector3(R * std::cos(u), R * std::sin(u), 0) + r * n;
      return;
    }
  };
  return s;
}

double box_distance(const Vector3& x) {
  const Vector3 q = x.cwiseAbs() - Vector3::Ones();
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

Shape cube() {
  Shape s;
  s.name = "cube";
  s.distance = box_distance;
  s.normal = [](const Vector3& x) {  // normal of the face the closest point lies on (smooth parts only)
    int a = 0;
    x.cwiseAbs().maxCoeff(&a);
    Vector3 n = Vector3::Zero();
    n[a] = x[a] > 0 ? 1 : -1;
    return n;
  };
  s.sample = [](std::mt19937& rng, Vector3& p, Vector3& n) {
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> face(0, 5);
    const int f = face(rng), a = f / 2;
    p = Vector3(u(rng), u(rng), u(rng));
    p[a] = f % 2 ? 1 : -1;
    n = Vector3::Zero();
    n[a] = p[a];
  };
  return s;
}

/// Distance from x to the nearest cube edge.
double cube_edge_distance(const Vector3& x) {
  const Vector3 q = (x.cwiseAbs() - Vector3::Ones()).cwiseAbs();
  double d = 1e9;
  for (int a = 0; a < 3; ++a) d = std::min(d, std::hypot(q[(a + 1) % 3], q[(a + 2) % 3]));
  return d;
}

/// Samples with isotropic Gaussian noise on the positions; exact normals.
Oriented_point_cloud noisy_sampling(const Shape& shape, std::size_t n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  Oriented_point_cloud cloud;
  Vector3 p, nn;
  for (std::size_t i = 0; i < n; ++i) {
    shape.sample(rng, p, nn);
    cloud.push_back(p + Vector3(g(rng), g(rng), g(rng)) * (sigma > 0 ? 1.0 : 0.0), nn);
  }
  return cloud;
}

/// Surface points moved off the surface by up to +-0.02 along the normal, in the shape's interior region.
std::vector<Vector3> queries(const Shape& shape, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> off(-0.02, 0.02);
  std::vector<Vector3> q;
  Vector3 p, nn;
  while (q.size() < n) {
    shape.sample(rng, p, nn);
    if (shape.interior(p)) q.push_back(p + off(rng) * nn);
  }
  return q;
}

std::size_t cloud_size(const Shape& s) { return s.name == "sphere" ? 15000 : s.name == "plane" ? 10000 : 25000; }

struct Accuracy {
  double rms = 0;
  std::size_t failures = 0;
};

Accuracy projection_accuracy(const pmorph::Point_set_surface& surface, const Shape& shape,
                             const std::vector<Vector3>& qs) {
  Accuracy a;
  double se = 0;
  for (const Vector3& q : qs) {
    const pmorph::Surface_projection r = surface.project(q);
    if (r.status != Projection_status::converged) ++a.failures;
    se += std::pow(shape.distance(r.point), 2);
  }
  a.rms = std::sqrt(se / double(qs.size()));
  return a;
}

}  // namespace

TEST(Pss, NoisySmoothShapesProjectBelowTheNoiseLevel) {
  for (const Shape& shape : {sphere(), plane(), torus()}) {
    const Oriented_point_cloud cloud = noisy_sampling(shape, cloud_size(shape), noise, 1);
    const std::vector<Vector3> qs = queries(shape, 400, 2);
    for (Surface_kind kind : all_kinds) {
      const auto surface = pmorph::make_point_set_surface(kind, cloud, {});
      const Accuracy a = projection_accuracy(*surface, shape, qs);
      std::cout << shape.name << " " << pmorph::to_string(kind) << ": support " << surface->support() << ", RMS "
                << a.rms << ", failures " << a.failures << "\n";
      EXPECT_LT(a.rms, noise) << shape.name << " " << pmorph::to_string(kind);
      EXPECT_EQ(a.failures, 0u) << shape.name << " " << pmorph::to_string(kind);
    }
  }
}

TEST(Pss, ApssIsExactOnANoiseFreeSphere) {
  const Oriented_point_cloud cloud = noisy_sampling(sphere(), 5000, 0, 3);
  for (bool per_point : {false, true}) {
    pmorph::Pss_parameters p;
    p.per_point_radii = per_point;
    pmorph::Apss_surface surface(cloud, p);
    const Accuracy a = projection_accuracy(surface, sphere(), queries(sphere(), 300, 4));
    EXPECT_LE(a.rms, 1e-6);
    EXPECT_EQ(a.failures, 0u);
    // Far from the samples too, as long as some sample is in reach.
    const Vector3 q = Vector3(0.3, -0.2, 0.9).normalized() * (1 + 0.5 * surface.support());
    ASSERT_TRUE(surface.is_defined_at(q));
    EXPECT_NEAR(surface.project(q).point.norm(), 1.0, 1e-6);
    EXPECT_NEAR(surface.value(q), 0.5 * surface.support(), 1e-6);
  }
}

TEST(Pss, SignOfValueAndGradientDirection) {
  for (const Shape& shape : {sphere(), plane(), torus(), cube()}) {
    const Oriented_point_cloud cloud = noisy_sampling(shape, cloud_size(shape), noise, 5);
    std::mt19937 rng(6);
    for (Surface_kind kind : all_kinds) {
      const auto surface = pmorph::make_point_set_surface(kind, cloud, {});
      const double off = 0.5 * surface->support();
      int checked = 0;
      double worst_cos = 1, sum_cos = 0;
      Vector3 p, n;
      while (checked < 300) {
        shape.sample(rng, p, n);
        if (!shape.interior(p) || (shape.name == "cube" && cube_edge_distance(p) < 2 * surface->support())) continue;
        ++checked;
        EXPECT_LT(surface->value(p - off * n), 0) << shape.name << " " << pmorph::to_string(kind);
        EXPECT_TRUE(surface->is_inside(p - off * n));
        EXPECT_GT(surface->value(p + off * n), 0) << shape.name << " " << pmorph::to_string(kind);
        EXPECT_FALSE(surface->is_inside(p + off * n));
        const double c = surface->gradient(p).normalized().dot(shape.normal(p));
        worst_cos = std::min(worst_cos, c);
        sum_cos += c;
      }
      std::cout << shape.name << " " << pmorph::to_string(kind) << ": gradient vs normal, mean cos " << sum_cos / checked
                << ", worst " << worst_cos << "\n";
      EXPECT_GT(sum_cos / checked, 0.995) << shape.name << " " << pmorph::to_string(kind);
      // SPSS/APSS return the fitted primitive's normal; the IMLS/RiMLS gradient differentiates the kernel
      // weights too, whose derivative multiplies the positional noise: it is noisier.
      const bool implicit_gradient = kind == Surface_kind::imls || kind == Surface_kind::rimls;
      EXPECT_GT(worst_cos, implicit_gradient ? 0.95 : 0.98) << shape.name << " " << pmorph::to_string(kind);
    }
  }
  // Far from every sample the sign still holds (nearest sample's tangent plane).
  const auto ball = pmorph::make_point_set_surface(Surface_kind::apss, noisy_sampling(sphere(), 5000, 0, 7), {});
  EXPECT_FALSE(ball->is_defined_at(Vector3::Zero()));
  EXPECT_TRUE(ball->is_inside(Vector3::Zero()));
  EXPECT_FALSE(ball->is_inside(Vector3(3, 0, 0)));
  EXPECT_EQ(ball->project(Vector3(3, 0, 0)).status, Projection_status::too_far);
}

TEST(Pss, CubeSmoothFacesAndSharpEdgesReported) {
  const Shape shape = cube();
  const Oriented_point_cloud cloud = noisy_sampling(shape, cloud_size(shape), noise, 8);
  std::vector<Vector3> faces, edges;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> off(-0.02, 0.02);
  Vector3 p, n;
  const double support = pmorph::default_pss_scale(cloud.points);
  while (faces.size() < 300 || edges.size() < 300) {
    shape.sample(rng, p, n);
    const double e = cube_edge_distance(p);
    if (e > 2 * support && faces.size() < 300) faces.push_back(p + off(rng) * n);
    if (e < 0.25 * support && edges.size() < 300) edges.push_back(p + off(rng) * n);
  }
  double edge_rms[4];
  for (int k = 0; k < 4; ++k) {
    const auto surface = pmorph::make_point_set_surface(all_kinds[k], cloud, {});
    const Accuracy f = projection_accuracy(*surface, shape, faces);
    const Accuracy e = projection_accuracy(*surface, shape, edges);
    edge_rms[k] = e.rms;
    std::cout << "cube " << pmorph::to_string(all_kinds[k]) << ": faces RMS " << f.rms << " (failures " << f.failures
              << "), within 0.25 support of an edge RMS " << e.rms << " (failures " << e.failures << ")\n";
    EXPECT_LT(f.rms, noise) << pmorph::to_string(all_kinds[k]);
    EXPECT_EQ(f.failures, 0u);
    // Every model rounds the edges off; the rounding stays below the kernel support.
    EXPECT_LT(e.rms, 0.5 * support) << pmorph::to_string(all_kinds[k]);
  }
  // RiMLS's robust weights are there for sharp features: it must round the edges less than IMLS.
  EXPECT_LT(edge_rms[2], edge_rms[3]);
}

TEST(Pss, TranslatedCloudGivesTheSameAnswers) {
  const Oriented_point_cloud cloud = noisy_sampling(torus(), 20000, noise, 10);
  const Vector3 t(1e6, -1e6, 1e6);
  Oriented_point_cloud moved = cloud;
  for (Vector3& p : moved.points) p += t;
  const std::vector<Vector3> qs = queries(torus(), 100, 11);
  for (Surface_kind kind : all_kinds) {
    pmorph::Pss_parameters prm;
    prm.scale = 0.07;  // the same support for both (the default is estimated from the coordinates)
    const auto a = pmorph::make_point_set_surface(kind, cloud, prm);
    const auto b = pmorph::make_point_set_surface(kind, moved, prm);
    for (const Vector3& q : qs) {
      const auto pa = a->project(q), pb = b->project(q + t);
      ASSERT_EQ(pa.status, pb.status);
      // 1e-9 relative to the shape's size (its radius, 1): the coordinates are only known to 1e6 x 2^-52.
      EXPECT_LT((pb.point - t - pa.point).norm(), 1e-9) << pmorph::to_string(kind);
      EXPECT_LT((pb.normal - pa.normal).norm(), 1e-7) << pmorph::to_string(kind);
      EXPECT_NEAR(a->value(q), b->value(q + t), 1e-9) << pmorph::to_string(kind);
    }
  }
}

TEST(Pss, PerPointRadii) {
  const Oriented_point_cloud cloud = noisy_sampling(torus(), 25000, noise, 12);
  const std::vector<Vector3> qs = queries(torus(), 200, 13);
  for (Surface_kind kind : all_kinds) {
    pmorph::Pss_parameters p;
    p.per_point_radii = true;
    const auto surface = pmorph::make_point_set_surface(kind, cloud, p);
    const Accuracy a = projection_accuracy(*surface, torus(), qs);
    EXPECT_LT(a.rms, noise) << pmorph::to_string(kind);
    EXPECT_EQ(a.failures, 0u);
  }
}

TEST(Pss, BatchProjectionIsDeterministicAndTakesPointSet3) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Point_set_3<K::Point_3, K::Vector_3> ps;
  ps.add_normal_map();
  const Oriented_point_cloud cloud = noisy_sampling(sphere(), 8000, noise, 14);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vector3 &p = cloud.points[i], &n = cloud.normals[i];
    ps.insert(K::Point_3(p.x(), p.y(), p.z()), K::Vector_3(n.x(), n.y(), n.z()));
  }
  for (Surface_kind kind : all_kinds) {
    std::vector<pmorph::Surface_projection> seq, par;
    ASSERT_TRUE(pmorph::project_points<CGAL::Sequential_tag>(ps, kind, std::back_inserter(seq)));
    ASSERT_TRUE(pmorph::project_points<CGAL::Parallel_tag>(ps, kind, std::back_inserter(par)));
    ASSERT_EQ(seq.size(), ps.size());
    ASSERT_EQ(par.size(), ps.size());
    double se = 0;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      ASSERT_EQ(seq[i].point, par[i].point);  // bit-identical
      ASSERT_EQ(seq[i].normal, par[i].normal);
      ASSERT_EQ(seq[i].status, par[i].status);
      se += std::pow(seq[i].point.norm() - 1, 2);
    }
    // Projecting the noisy samples themselves smooths them.
    EXPECT_LT(std::sqrt(se / double(seq.size())), noise) << pmorph::to_string(kind);
  }
  // A plain vector with maps, and a callback that cancels.
  std::vector<std::pair<K::Point_3, K::Vector_3>> pwn(ps.begin() == ps.end() ? 0 : 100);
  for (std::size_t i = 0; i < pwn.size(); ++i) pwn[i] = {ps.point(i), ps.normal(i)};
  const auto np = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<std::pair<K::Point_3, K::Vector_3>>())
                      .normal_map(CGAL::Second_of_pair_property_map<std::pair<K::Point_3, K::Vector_3>>());
  std::vector<pmorph::Surface_projection> out;
  EXPECT_TRUE(pmorph::project_points<CGAL::Parallel_tag>(pwn, Surface_kind::apss, std::back_inserter(out), np));
  EXPECT_EQ(out.size(), pwn.size());
  out.clear();
  EXPECT_FALSE(pmorph::project_points<CGAL::Sequential_tag>(pwn, Surface_kind::apss, std::back_inserter(out),
                                                            np.callback([](double) { return false; })));
  EXPECT_TRUE(out.empty());
}

TEST(Pss, BadInput) {
  Oriented_point_cloud empty;
  EXPECT_THROW(pmorph::make_point_set_surface(Surface_kind::apss, empty, {}), pmorph::Input_error);
  Oriented_point_cloud no_normals = noisy_sampling(sphere(), 100, 0, 15);
  no_normals.normals.clear();
  EXPECT_THROW(pmorph::make_point_set_surface(Surface_kind::spss, no_normals, {}), pmorph::Input_error);
  Oriented_point_cloud zero_normal = noisy_sampling(sphere(), 100, 0, 15);
  zero_normal.normals[7] = Vector3::Zero();
  EXPECT_THROW(pmorph::make_point_set_surface(Surface_kind::rimls, zero_normal, {}), pmorph::Input_error);
  Oriented_point_cloud nan_point = noisy_sampling(sphere(), 100, 0, 15);
  nan_point.points[3].x() = std::nan("");
  EXPECT_THROW(pmorph::make_point_set_surface(Surface_kind::imls, nan_point, {}), pmorph::Input_error);
  pmorph::Pss_parameters negative;
  negative.scale = -1;
  EXPECT_THROW(pmorph::make_point_set_surface(Surface_kind::apss, noisy_sampling(sphere(), 100, 0, 15), negative),
               pmorph::Parameter_error);
  EXPECT_THROW(pmorph::surface_kind_from_string("mls"), pmorph::Parameter_error);
  EXPECT_EQ(pmorph::surface_kind_from_string("rimls"), Surface_kind::rimls);
  // Ponca's degenerate cases: one sample, and all samples at one place.
  Oriented_point_cloud one;
  one.push_back(Vector3(1, 2, 3), Vector3(0, 0, 1));
  pmorph::Pss_parameters scale;
  scale.scale = 0.5;
  for (Surface_kind kind : all_kinds) {
    const auto s = pmorph::make_point_set_surface(kind, one, scale);
    const auto r = s->project(Vector3(1.1, 2, 3.2));
    EXPECT_EQ(r.status, Projection_status::converged) << pmorph::to_string(kind);
    EXPECT_NEAR((r.point - Vector3(1.1, 2, 3)).norm(), 0, 1e-9) << pmorph::to_string(kind);
  }
  Oriented_point_cloud same;
  for (int i = 0; i < 10; ++i) same.push_back(Vector3(1, 1, 1), Vector3(1, 0, 0));
  EXPECT_THROW(pmorph::make_point_set_surface(Surface_kind::apss, same, {}), pmorph::Input_error);  // no scale
  EXPECT_NEAR(pmorph::make_point_set_surface(Surface_kind::apss, same, scale)->value(Vector3(1.2, 1, 1)), 0.2, 1e-12);
}
