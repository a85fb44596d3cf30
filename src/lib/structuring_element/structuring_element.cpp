// Runtime selection of the structuring element by name.
#include <pmorph/structuring_element/structuring_element.h>

#include <pmorph/error.h>

#include <cstdlib>

namespace pmorph {

Any_structuring_element make_structuring_element(const std::string& name, double scale,
                                                 const std::string& parameter) {
  if (name == "sphere" || name == "ball") return Ball_element(scale);
  if (name == "cube") return Cube_element(scale);
  if (name == "octahedron") return Octahedron_element(scale);
  if (name.rfind("lp:", 0) == 0) {
    const std::string value = name.substr(3);
    if (value == "inf" || value == "infinity") return Cube_element(scale);
    char* end = nullptr;
    const double p = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size())
      throw Parameter_error(parameter + ": cannot read the exponent of '" + name + "'");
    if (!(p >= 1)) throw Parameter_error(parameter + ": the Lp exponent must be >= 1 (got " + value + ")");
    if (p == 1) return Octahedron_element(scale);
    if (p == 2) return Ball_element(scale);
    return Lp_ball_element(scale, Lp_norm(p));
  }
  throw Parameter_error(parameter + ": unknown element '" + name +
                        "' (sphere, cube, octahedron, lp:P or points:FILE)");
}

double scale_of(const Any_structuring_element& element) {
  return std::visit([](const auto& e) { return e.scale(); }, element);
}

std::string name_of(const Any_structuring_element& element) {
  return std::visit([](const auto& e) { return e.name(); }, element);
}

}  // namespace pmorph
