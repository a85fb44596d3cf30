#include "morphology_options.h"

#include <sstream>

namespace pmorph::cli {

void add_morphology_options(CLI::App& sub, Morphology_options& o, const std::string& spacing_help) {
  sub.add_option("input", o.input, "Input point cloud (normals needed; meshes are sampled)")->required();
  sub.add_option("-o,--output", o.output, "Output point cloud (.ply .xyz .pwn), with normals")->required();
  sub.add_option("--spacing", o.spacing, spacing_help);
  sub.add_option("--surface", o.surface, "Point set surface of the input: spss, apss, rimls, imls")
      ->capture_default_str();
  sub.add_option("--pss-scale", o.pss_scale, "PSS kernel support, absolute or %; default: automatic");
  sub.add_option("--max-points", o.max_points,
                 "Memory budget: refuse (status 1) a spacing whose output is estimated above this many points")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_input_options(sub, o.in);
  add_output_options(sub, o.out);
}

void add_element_options(CLI::App& sub, Morphology_options& o) {
  sub.add_option("--se", o.element, "Structuring element: sphere, cube, octahedron, lp:P (P >= 1), points:FILE")
      ->capture_default_str();
  sub.add_option("--size", o.size,
                 "Element scale s (sphere radius, cube half side; points:FILE: bounding radius), "
                 "absolute or % of the input's bounding-box diagonal")
      ->required();
}

Any_structuring_element load_structuring_element(Context& ctx, const std::string& spec, double s,
                                                 const Input_options& input, const std::string& option) {
  const std::string prefix = "points:";
  if (spec.rfind(prefix, 0) != 0) return make_structuring_element(spec, s, option);
  Input_options element_input = input;
  element_input.require_normals = false;
  const Oriented_point_cloud shape = load_points(ctx, spec.substr(prefix.size()), element_input, "element");
  return Point_sampled_element(shape, s);
}

Morphology_sequence parse_steps(const std::string& steps, double diagonal,
                                const std::function<Any_structuring_element(const std::string&, double)>& make_element) {
  Morphology_sequence sequence;
  std::stringstream list(steps);
  std::string item;
  while (std::getline(list, item, ',')) {
    if (item.empty()) continue;
    const std::size_t first = item.find(':'), last = item.rfind(':');
    if (first == std::string::npos || first == last)
      throw Usage_error("--steps: '" + item + "' is not OP:ELEMENT:SIZE (e.g. dilate:sphere:1%)");
    Morphology_step step;
    try {
      step.operation = morphology_operation_from_string(item.substr(0, first), "--steps");
    } catch (const Parameter_error& e) {
      throw Usage_error(e.what());
    }
    const double s = parse_size(item.substr(last + 1), "--steps").resolve(diagonal);
    step.element = make_element(item.substr(first + 1, last - first - 1), s);
    sequence.push_back(std::move(step));
  }
  if (sequence.empty()) throw Usage_error("--steps: no step given");
  return sequence;
}

}  // namespace pmorph::cli
