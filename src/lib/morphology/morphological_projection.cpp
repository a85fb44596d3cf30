// The morphological projection, compiled once for the library's structuring elements.
#include <pmorph/morphology/morphological_projection.h>

namespace pmorph {

std::string to_string(Morphology_side side) { return side == Morphology_side::dilation ? "dilation" : "erosion"; }

std::string to_string(Morphological_projection_status status) {
  switch (status) {
    case Morphological_projection_status::converged: return "converged";
    case Morphological_projection_status::not_converged: return "not_converged";
    case Morphological_projection_status::undefined: return "undefined";
    case Morphological_projection_status::wrong_side: return "wrong_side";
  }
  return "unknown";
}

template class Morphological_projector<Ball_element>;
template class Morphological_projector<Cube_element>;
template class Morphological_projector<Octahedron_element>;
template class Morphological_projector<Lp_ball_element>;
template class Morphological_projector<Point_sampled_element>;

}  // namespace pmorph
