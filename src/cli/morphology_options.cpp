#include "morphology_options.h"

namespace pmorph::cli {

void add_morphology_options(CLI::App& sub, Morphology_options& o, const std::string& spacing_help) {
  sub.add_option("input", o.input, "Input point cloud (normals needed; meshes are sampled)")->required();
  sub.add_option("-o,--output", o.output, "Output point cloud (.ply .xyz .pwn), with normals")->required();
  sub.add_option("--spacing", o.spacing, spacing_help);
  sub.add_option("--surface", o.surface, "Point set surface of the input: spss, apss, rimls, imls")
      ->capture_default_str();
  sub.add_option("--pss-scale", o.pss_scale, "PSS kernel support, absolute or %; default: automatic");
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

}  // namespace pmorph::cli
