// Places structuring elements of several kinds on a sampled sphere and projects single points onto the
// dilation and the erosion with pmorph::Morphological_projector, checking the ball against its closed form.
#include <pmorph/morphology/morphological_projection.h>
#include <pmorph/pss/apss.h>
#include <pmorph/structuring_element/lp_ball.h>
#include <pmorph/structuring_element/point_sampled_element.h>
#include <pmorph/structuring_element/spatially_varying_element.h>

#include <cmath>
#include <iostream>
#include <string>

namespace {

// A Fibonacci sampling of the sphere of radius r centred at the origin, with outward normals.
pmorph::Oriented_point_cloud fibonacci_sphere(double r, int n) {
  pmorph::Oriented_point_cloud cloud;
  const double golden = 3.14159265358979323846 * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, rho = std::sqrt(1 - z * z), phi = golden * i;
    const pmorph::Vector3 u(rho * std::cos(phi), rho * std::sin(phi), z);
    cloud.push_back(r * u, u);
  }
  return cloud;
}

template <typename Element>
pmorph::Morphological_projection project(const pmorph::Point_set_surface& shape, const Element& element,
                                         pmorph::Morphology_side side, const pmorph::Vector3& x,
                                         const std::string& label, int seed_sample = -1) {
  // The surface gives the inside/outside indicator and the exact contact points (the centres are
  // projected onto it); a projector built on bare samples is cheaper and less accurate.
  const pmorph::Morphological_projector<Element> projector(shape, element, side);
  // Queries can be any point; offset_seed(i) is the start the dilate() sampler uses: the sample i moved by
  // the element's support point in the direction of its normal (exact where the input is convex).
  const pmorph::Morphological_projection r =
      projector.project_converged(seed_sample >= 0 ? projector.offset_seed(std::size_t(seed_sample)) : x);
  std::cout << label << " (" << element.name() << "): |y| = " << r.point.norm() << ", status "
            << pmorph::to_string(r.status) << ", " << r.projections << " P_SE, normal . y/|y| = "
            << r.normal.dot(r.point.normalized()) << "\n";
  return r;
}

}  // namespace

int main() {
  const double radius = 0.5, s = 0.1;
  const pmorph::Apss_surface sphere(fibonacci_sphere(radius, 20000), pmorph::Pss_parameters());
  const pmorph::Vector3 query(0.45, 0.3, 0.2);
  const auto dilation = pmorph::Morphology_side::dilation, erosion = pmorph::Morphology_side::erosion;

  // Analytic elements (Eq. 7): the ball's results are spheres of radius 0.5 +- 0.1. The sphere dilated by
  // an Lp ball is convex with support function h(u) = R |u|_2 + s |u|_q (1/p + 1/q = 1), so a result point
  // y of normal u satisfies y . u = R + s |u|_q: |u|_1 for the cube, |u|_{4/3} for p = 4.
  const double dilated = project(sphere, pmorph::Ball_element(s), dilation, query, "ball dilation").point.norm();
  const double eroded = project(sphere, pmorph::Ball_element(s), erosion, query, "ball erosion").point.norm();
  const auto cube = project(sphere, pmorph::Cube_element(s), dilation, query, "cube dilation", 5000);
  const auto l4 = project(sphere, pmorph::Lp_ball_element(s, pmorph::Lp_norm(4)), dilation, query, "L4 ball dilation");
  const double cube_support_error = cube.point.dot(cube.normal) - (radius + s * cube.normal.lpNorm<1>());
  const double l4_support_error =
      l4.point.dot(l4.normal) - (radius + s * std::pow(l4.normal.cwiseAbs().array().pow(4.0 / 3).sum(), 0.75));
  std::cout << "support function errors: cube " << cube_support_error << ", L4 " << l4_support_error << "\n";

  // A point-sampled element (Eq. 8): any oriented sampling of a shape containing its centre, here a coarse
  // sphere, so the result is close to the ball's.
  const pmorph::Point_sampled_element sampled(fibonacci_sphere(1, 600), s);
  const double sampled_dilated = project(sphere, sampled, dilation, query, "point-sampled dilation").point.norm();

  // A spatially varying element (Fig. 20): balls growing with |c.x|, from 0.05 at x = 0 to 0.1 at |x| = 0.5.
  // Along +x the dilation reaches 0.5 + 0.1, along +z only 0.5 + 0.05.
  const pmorph::Spatially_varying_element<pmorph::Ball_element> growing(
      [](const pmorph::Vector3& c) { return pmorph::Ball_element(0.05 + 0.1 * std::abs(c.x())); }, 0.1, 0.05);
  const double along_x = project(sphere, growing, dilation, pmorph::Vector3(0.8, 0, 0), "varying, along x").point.norm();
  const double along_z = project(sphere, growing, dilation, pmorph::Vector3(0, 0, 0.8), "varying, along z").point.norm();

  const bool ok = std::abs(dilated - 0.6) < 2e-3 && std::abs(eroded - 0.4) < 2e-3 &&
                  std::abs(cube_support_error) < 2e-3 && std::abs(l4_support_error) < 2e-3 &&
                  std::abs(sampled_dilated - 0.6) < 0.01 && std::abs(along_x - 0.6) < 2e-3 &&
                  std::abs(along_z - 0.55) < 2e-3;
  std::cout << (ok ? "all results match their closed forms\n" : "a result is off its closed form\n");
  return ok ? 0 : 1;
}
