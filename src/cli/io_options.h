// Reading and writing point clouds from CLI commands: one set of input options (--sample-spacing,
// --sample-method, --sample-sharp-edges, --require-normals) and one of output options (--ascii), the same warnings and the same JSON report
// for every command.
#ifndef PMORPH_CLI_IO_OPTIONS_H
#define PMORPH_CLI_IO_OPTIONS_H

#include "cli.h"

#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/write_point_cloud.h>

#include <string>

namespace pmorph::cli {

/// Options of the commands that read point clouds (declare them once per command with add_input_options).
struct Input_options {
  std::string sample_spacing;  ///< "--sample-spacing": absolute or "x%" of the mesh's diagonal; empty: 0.5%
  std::string sample_method = "poisson";  ///< "--sample-method": poisson or stratified
  double sample_sharp_edges = 0;  ///< "--sample-sharp-edges": also sample the edges sharper than this (degrees)
  bool require_normals = false;
  /// Not a flag: a command that does not need normals (info) sets it to false to skip the estimation.
  bool estimate_normals = true;
  /// Not an option here: the budget of a sampled mesh input, set from --max-points by the commands that have it.
  std::size_t max_points = Read_options().max_points;
};
void add_input_options(CLI::App& sub, Input_options& options);

/// Reads any supported format (meshes are sampled), warns on stderr when normals were estimated, and
/// records what was read in ctx.report[key] (path, format, points, normals, mesh sampling, seconds).
/// Input_error / Parameter_error propagate (exit status 1).
Oriented_point_cloud load_points(Context& ctx, const std::string& path, const Input_options& options,
                                 const std::string& key = "input");

struct Output_options {
  bool ascii = false;  ///< "--ascii": ASCII PLY instead of binary
};
void add_output_options(CLI::App& sub, Output_options& options);

/// Throws Usage_error unless `path` has an extension write_point_cloud knows (.ply, .xyz, .pwn): call it
/// before the long work, so that a typo does not cost a whole run.
void check_output_path(const std::string& path);

/// Writes atomically (temporary file + rename) and records path, points and seconds in ctx.report[key].
void save_points(Context& ctx, const std::string& path, const Oriented_point_cloud& cloud, bool ascii,
                 const std::string& key = "output");

}  // namespace pmorph::cli

#endif  // PMORPH_CLI_IO_OPTIONS_H
