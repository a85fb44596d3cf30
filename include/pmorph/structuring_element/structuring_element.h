// pmorph: every structuring element model, and a runtime-selected one (the CLI's --se).
#ifndef PMORPH_STRUCTURING_ELEMENT_STRUCTURING_ELEMENT_H
#define PMORPH_STRUCTURING_ELEMENT_STRUCTURING_ELEMENT_H

#include <pmorph/structuring_element/lp_ball.h>
#include <pmorph/structuring_element/point_sampled_element.h>
#include <pmorph/structuring_element/spatially_varying_element.h>

#include <string>
#include <variant>

namespace pmorph {

/// \ingroup PkgPmorphStructuringElements
/// An element chosen at run time. The operators dispatch on it once, outside their loops, so each model
/// runs its own compiled inner loop (no virtual call per sample).
using Any_structuring_element =
    std::variant<Ball_element, Cube_element, Octahedron_element, Lp_ball_element, Point_sampled_element>;

/// Analytic elements by name: "sphere" (or "ball"), "cube", "octahedron", "lp:P" (P >= 1, "lp:inf" is the
/// cube). `scale` is the radius (sphere), half side (cube), centre-to-vertex distance (octahedron).
/// Throws Parameter_error naming `parameter` on an unknown name or p < 1. Point-sampled elements are
/// built from their samples (Point_sampled_element), the CLI's "points:FILE" reads them first.
Any_structuring_element make_structuring_element(const std::string& name, double scale,
                                                 const std::string& parameter = "structuring element");

/// The element's scale, whatever the model.
double scale_of(const Any_structuring_element& element);
/// "sphere", "cube", "octahedron", "lp:P", "points".
std::string name_of(const Any_structuring_element& element);

}  // namespace pmorph

#endif  // PMORPH_STRUCTURING_ELEMENT_STRUCTURING_ELEMENT_H
