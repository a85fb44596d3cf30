// Sampling of dilations and erosions, compiled once for the library's structuring elements.
#include <pmorph/morphology/morphology_sampling.h>

namespace pmorph {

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
