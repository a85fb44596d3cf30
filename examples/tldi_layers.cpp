// Builds the thickened layered depth image (TLDI) of two nested sampled spheres and reads its layers:
// a view ray through the centre crosses each shell twice, so the centre pixel holds four layers whose
// centres are the analytic depths eye - (R, r, -r, -R). Shows the engine form (Splat_cloud with estimated
// radii, pmorph/render/splat_radii.h) and the CGAL-style entry over a range of CGAL points with named
// parameters.
#include <pmorph/collision/splat_cloud.h>
#include <pmorph/collision/tldi.h>
#include <pmorph/named_parameters.h>
#include <pmorph/render/splat_radii.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace {

// A Fibonacci sampling of the sphere of radius r centred at the origin.
std::vector<pmorph::Vector3> fibonacci_sphere(double r, int n) {
  std::vector<pmorph::Vector3> points;
  const double golden = 3.14159265358979323846 * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, rho = std::sqrt(1 - z * z), phi = golden * i;
    points.emplace_back(r * rho * std::cos(phi), r * rho * std::sin(phi), r * z);
  }
  return points;
}

}  // namespace

int main() {
  const double outer = 1.0, inner = 0.5;
  pmorph::Splat_cloud cloud;
  cloud.points = fibonacci_sphere(outer, 40000);
  for (const auto& p : fibonacci_sphere(inner, 10000)) cloud.points.push_back(p);
  // Radii of the spherical cover: 0.65 x the distance to the 7th neighbour (the paper's values).
  cloud.radii = pmorph::knn_splat_radii(cloud.points, 7, 0.65);

  pmorph::Camera camera;  // eye (0, 0, 4) looking at the origin, fov 90, near 1, far 6
  camera.width = camera.height = 256;
  const pmorph::Tldi tldi = pmorph::build_tldi(cloud, camera);

  const int ci = camera.width / 2, cj = camera.height / 2;
  const double expected[] = {4 - outer, 4 - inner, 4 + inner, 4 + outer};
  const std::size_t layers = tldi.number_of_layers(ci, cj);
  std::cout << "centre pixel: " << layers << " layers (expected 4)\n";
  bool ok = layers == 4;
  for (std::size_t k = 0; k < layers && k < 4; ++k) {
    const pmorph::Tldi_layer& layer = tldi.layer(ci, cj, k);
    std::cout << "  layer " << k << ": depth " << layer.centre << " +- " << layer.half_thickness << " (surface at "
              << expected[k] << ")\n";
    // The layer is the union of the splats the ray crosses: its centre lies within one splat radius.
    ok = ok && std::abs(layer.centre - expected[k]) < 0.05;
  }
  std::cout << tldi.total_layers() << " pixel-layers over " << tldi.covered_pixels() << " pixels, at most "
            << tldi.max_layers() << " per pixel, " << tldi.memory_bytes() << " bytes\n";

  // The same from any point range with CGAL's property maps (here plain CGAL points: the identity map)
  // and a global radius, front layers only. pmorph's named parameters are free functions that nest (each
  // takes an optional base, CGAL's included): pmorph/named_parameters.h.
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  std::vector<Point> points;
  for (const auto& p : fibonacci_sphere(outer, 40000)) points.emplace_back(p.x(), p.y(), p.z());
  const pmorph::Tldi front =
      pmorph::build_tldi(points, camera, pmorph::parameters::number_of_layers(1, pmorph::parameters::splat_radius(0.02)));
  std::cout << "front layer only: " << front.number_of_layers(ci, cj) << " layer at depth "
            << front.layer(ci, cj, 0).centre << "\n";
  ok = ok && front.number_of_layers(ci, cj) == 1 && std::abs(front.layer(ci, cj, 0).centre - (4 - outer)) < 0.05;
  return ok ? 0 : 1;
}
