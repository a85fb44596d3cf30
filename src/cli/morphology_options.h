// Options shared by the morphology commands (dilate, erode, close, open, chain): the structuring element
// (--se, --size), the spacing and the point set surface of the input, parsed the same way everywhere.
#ifndef PMORPH_CLI_MORPHOLOGY_OPTIONS_H
#define PMORPH_CLI_MORPHOLOGY_OPTIONS_H

#include "cli.h"
#include "io_options.h"

#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/structuring_element/structuring_element.h>

#include <string>

namespace pmorph::cli {

struct Morphology_options {
  std::string input, output, element = "sphere", size, spacing, surface = "apss", pss_scale;
  std::size_t max_points = Morphology_sampling_parameters().max_points;
  Input_options in;
  Output_options out;
};

/// input, -o/--output, --spacing (help text `spacing_help`), --surface, --pss-scale, --max-points and the
/// I/O options.
void add_morphology_options(CLI::App& sub, Morphology_options& options, const std::string& spacing_help);
/// --se and --size (required).
void add_element_options(CLI::App& sub, Morphology_options& options);

/// The element named `spec` ("sphere", "cube", "octahedron", "lp:P" or "points:FILE", the file read with the
/// command's input options, normals optional) at scale `s`; errors name `option`.
Any_structuring_element load_structuring_element(Context& ctx, const std::string& spec, double s,
                                                 const Input_options& input, const std::string& option);

/// The chain of --steps: comma-separated "OP:ELEMENT:SIZE" (the element name may itself hold colons: lp:3,
/// points:FILE), SIZE resolved against `diagonal`, elements made by `make_element(spec, s)`. Usage_error
/// naming --steps on a malformed or empty list (the fuzz target test/fuzz/fuzz_cli_params.cpp holds it to that).
Morphology_sequence parse_steps(const std::string& steps, double diagonal,
                                const std::function<Any_structuring_element(const std::string&, double)>& make_element);

}  // namespace pmorph::cli

#endif  // PMORPH_CLI_MORPHOLOGY_OPTIONS_H
