// The four point set surfaces of a noisy torus side by side: summary statistics of the input, then each
// model's signed value, gradient and projection, written against the common Point_set_surface interface.
#include <pmorph/mean_spacing.h>
#include <pmorph/point_cloud_statistics.h>
#include <pmorph/pss/apss.h>
#include <pmorph/pss/imls.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/pss/rimls.h>
#include <pmorph/pss/spss.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <vector>

namespace {

constexpr double major_radius = 1.0, minor_radius = 0.4;

// Signed distance to the torus around the z axis (negative inside).
double torus_distance(const pmorph::Vector3& p) {
  return std::hypot(std::hypot(p.x(), p.y()) - major_radius, p.z()) - minor_radius;
}

// Any model is used through the concept's interface: the RMS distance of projected queries to the torus.
double projection_rms(const pmorph::Point_set_surface& surface, const std::vector<pmorph::Vector3>& queries) {
  double sum = 0;
  for (const pmorph::Vector3& q : queries) sum += std::pow(torus_distance(surface.project(q).point), 2);
  return std::sqrt(sum / double(queries.size()));
}

}  // namespace

int main() {
  // 40000 samples of the torus with exact normals and Gaussian noise 0.003, plus queries 0.02 off.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0, 2 * 3.14159265358979323846);
  std::normal_distribution<double> noise(0, 0.003);
  pmorph::Oriented_point_cloud cloud;
  std::vector<pmorph::Vector3> queries;
  for (int i = 0; i < 40000; ++i) {
    const double u = angle(rng), v = angle(rng);
    const pmorph::Vector3 n(std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v));
    const pmorph::Vector3 p = pmorph::Vector3(major_radius * std::cos(u), major_radius * std::sin(u), 0) + minor_radius * n;
    cloud.push_back(p + pmorph::Vector3(noise(rng), noise(rng), noise(rng)), n);
    if (i % 20 == 0) queries.push_back(p + (i % 40 == 0 ? 0.02 : -0.02) * n);
  }

  const pmorph::Point_cloud_statistics stats = pmorph::compute_statistics(cloud);
  std::cout << stats.points << " points, diagonal " << stats.diagonal << ", mean spacing " << stats.mean_spacing
            << ", default PSS support " << pmorph::default_pss_scale(cloud.points) << "\n";

  // Default parameters: a global support of about 30 samples; the models can be built by type or by kind.
  const pmorph::Pss_parameters parameters;
  std::vector<std::unique_ptr<pmorph::Point_set_surface>> surfaces;
  surfaces.push_back(std::make_unique<pmorph::Spss_surface>(cloud, parameters));
  surfaces.push_back(std::make_unique<pmorph::Apss_surface>(cloud, parameters));
  surfaces.push_back(std::make_unique<pmorph::Rimls_surface>(cloud, parameters));
  surfaces.push_back(pmorph::make_point_set_surface(pmorph::Surface_kind::imls, cloud, parameters));

  const pmorph::Vector3 inside(1.0, 0.0, 0.1), outside(1.0, 0.0, 0.42);
  bool ok = true;
  for (const auto& surface : surfaces) {
    const double rms = projection_rms(*surface, queries);
    const pmorph::Vector3 g = surface->gradient(outside).normalized();
    std::cout << pmorph::to_string(surface->kind()) << ": support " << surface->support() << ", value inside "
              << surface->value(inside) << ", outside " << surface->value(outside) << ", gradient . z " << g.z()
              << ", projection RMS " << rms << " (noise 0.003)\n";
    // The projections average the noise out; the sign and the outward gradient are the indicator's basis.
    ok = ok && rms < 0.003 && surface->is_inside(inside) && !surface->is_inside(outside) && g.z() > 0.99;
  }
  return ok ? 0 : 1;
}
