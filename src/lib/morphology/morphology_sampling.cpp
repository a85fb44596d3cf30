// Sampling of dilations and erosions, compiled once for the library's structuring elements.
#include <pmorph/morphology/morphology_sampling.h>

#include <cmath>
#include <cstdio>

namespace pmorph {

Morphology_output_estimate morphology_output_estimate(const Oriented_point_cloud& samples, double mean_spacing,
                                                      double spacing, Morphology_side side, double element_radius) {
  Morphology_output_estimate e;
  if (samples.empty() || !(spacing > 0)) return e;
  const double ratio = mean_spacing / spacing;
  e.points = double(samples.size()) * ratio * ratio;
  if (side == Morphology_side::dilation) {
    Vector3 lo = samples.points[0], hi = lo;
    for (const Vector3& p : samples.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double d = (hi - lo).norm();
    const double growth = d > 0 ? (d + 2 * element_radius) / d : 1.0;
    e.points *= std::isfinite(growth) ? growth * growth : 1.0;
  }
  // Per output point: position and normal, its copy in the Poisson-disk grid and the grid's hash cell.
  e.bytes = e.points * (3 * sizeof(Vector3) + 48);
  return e;
}

void check_morphology_budget(const Morphology_output_estimate& estimate, double spacing, std::size_t max_points) {
  if (estimate.points <= double(max_points)) return;
  char text[400];
  std::snprintf(text, sizeof text,
                "max_points: spacing %.3g would give about %.3g output points (%.3g bytes, %.1f GB for the points "
                "alone), more than the budget of %zu points; raise max_points (pmorph --max-points) or use a "
                "larger spacing",
                spacing, estimate.points, estimate.bytes, estimate.bytes / 1e9, max_points);
  throw Parameter_error(text);
}

std::string to_string(Morphology_status status) {
  switch (status) {
    case Morphology_status::success: return "success";
    case Morphology_status::empty_result: return "empty_result";
    case Morphology_status::cancelled: return "cancelled";
  }
  return "unknown";
}

template Morphology_report sample_morphology<Ball_element>(const Point_set_surface&, const Ball_element&,
    Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
template Morphology_report sample_morphology<Cube_element>(const Point_set_surface&, const Cube_element&,
    Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
template Morphology_report sample_morphology<Octahedron_element>(const Point_set_surface&, const Octahedron_element&,
    Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
template Morphology_report sample_morphology<Lp_ball_element>(const Point_set_surface&, const Lp_ball_element&,
    Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
template Morphology_report sample_morphology<Point_sampled_element>(const Point_set_surface&,
    const Point_sampled_element&, Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);

Morphology_report sample_morphology(const Point_set_surface& surface, const Any_structuring_element& element,
                                    Morphology_side side, const Morphology_sampling_parameters& parameters,
                                    Oriented_point_cloud& output, std::vector<Vector3>* centers) {
  return std::visit([&](const auto& e) { return sample_morphology(surface, e, side, parameters, output, centers); }, element);
}

}  // namespace pmorph
