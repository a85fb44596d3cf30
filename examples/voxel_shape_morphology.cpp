// Builds an L-shaped solid from voxels, samples its boundary, and dilates it with elements chosen by name
// at run time (sphere, cube, lp:3) through pmorph::sample_morphology on one prebuilt point set surface.
// The union of boxes has a closed-form Lp distance (per box, the p-norm of the excess over its bounds), so
// every output point is checked against the exact dilation: its Lp distance to the solid is s.
#include <pmorph/error.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/point_cloud.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/sampling/mesh_sampling.h>
#include <pmorph/sampling/voxel_shape.h>
#include <pmorph/structuring_element/structuring_element.h>
#include <pmorph/triangle_soup.h>
#include <pmorph/version.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>

namespace {

constexpr int nx = 4, ny = 4, nz = 2;
constexpr double voxel = 0.25;
bool filled(int i, int j, int) { return i < 2 || j < 2; }  // an L-profile, two voxels thick

// Lp distance (p = infinity for the cube) from x to the union of the filled voxels.
double distance_to_solid(const pmorph::Vector3& x, double p) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!filled(i, j, k)) continue;
        const pmorph::Vector3 lo = voxel * pmorph::Vector3(i, j, k), hi = lo + pmorph::Vector3::Constant(voxel);
        const pmorph::Vector3 excess = (lo - x).cwiseMax(x - hi).cwiseMax(0.0);
        best = std::min(best, std::isinf(p) ? excess.maxCoeff()
                                            : std::pow(excess.array().pow(p).sum(), 1.0 / p));
      }
  return best;
}

}  // namespace

int main() {
  std::cout << "pmorph " << pmorph::version() << "\n";
  // Every boundary face of a filled voxel becomes two outward triangles: a closed soup on the exact boundary.
  const pmorph::Triangle_soup soup = pmorph::voxel_shape_soup(nx, ny, nz, filled, voxel);
  pmorph::Mesh_sampling_options sampling;
  sampling.spacing = 0.02;
  const pmorph::Oriented_point_cloud samples = pmorph::sample_triangle_soup(soup, sampling);
  std::cout << soup.triangles.size() << " triangles, " << samples.size() << " samples with face normals\n";

  // Bad parameters throw Parameter_error (bad data: Input_error), with the parameter's name.
  try {
    pmorph::make_structuring_element("lp:0.5", 0.1, "--se");
  } catch (const pmorph::Parameter_error& e) {
    std::cout << "rejected: " << e.what() << "\n";
  }

  // One surface for every dilation below.
  const auto surface = pmorph::make_point_set_surface(pmorph::Surface_kind::apss, samples, pmorph::Pss_parameters());
  const double s = 0.1;
  bool ok = true;
  for (const std::string name : {"sphere", "cube", "lp:3"}) {
    const pmorph::Any_structuring_element element = pmorph::make_structuring_element(name, s);
    const double p = name == "sphere" ? 2 : name == "cube" ? std::numeric_limits<double>::infinity() : 3;
    pmorph::Morphology_sampling_parameters parameters;
    parameters.spacing = 0.03;
    pmorph::Oriented_point_cloud dilation;
    const pmorph::Morphology_report report =
        pmorph::sample_morphology(*surface, element, pmorph::Morphology_side::dilation, parameters, dilation);
    double sum2 = 0, worst = 0;
    for (const auto& x : dilation.points) {
      const double e = std::abs(distance_to_solid(x, p) - s);
      sum2 += e * e;
      worst = std::max(worst, e);
    }
    const double rms = std::sqrt(sum2 / double(std::max<std::size_t>(1, dilation.size())));
    std::cout << pmorph::name_of(element) << " of scale " << pmorph::scale_of(element) << ": "
              << pmorph::to_string(report.status) << ", " << dilation.size() << " points, "
              << report.number_of_projections << " projections; |Lp distance - s| RMS " << rms / s << " s, max "
              << worst / s << " s\n";
    // The PSS rounds the solid's edges by about its support, which bounds the error (a few % of s).
    ok = ok && report.status == pmorph::Morphology_status::success && !dilation.empty() && rms < 0.05 * s;
  }
  return ok ? 0 : 1;
}
