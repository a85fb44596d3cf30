// pmorph: writing oriented point clouds as PLY or XYZ, atomically.
#ifndef PMORPH_IO_WRITE_POINT_CLOUD_H
#define PMORPH_IO_WRITE_POINT_CLOUD_H

#include <pmorph/error.h>
#include <pmorph/point_cloud.h>

#include <string>

namespace pmorph {

/// \ingroup PkgPmorphIO
struct Write_options {
  /// `.ply` only: ASCII instead of binary little-endian.
  bool ascii = false;
};

/// \ingroup PkgPmorphIO
/// Writes `cloud` to `path`, format from the extension:
/// - `.ply`: properties `double x y z` (and `double nx ny nz` when the cloud has normals), binary
///   little-endian unless `options.ascii`;
/// - `.xyz`, `.pwn`: `x y z nx ny nz` one point a line (`x y z` without normals; `.pwn` requires normals).
/// Coordinates are written so that reading them back gives the same doubles (shortest round-trip decimal
/// form, at most 17 significant digits, in text formats). The data goes to a temporary file in the same
/// directory, which is flushed to disk and renamed over `path`: a crash never leaves a truncated file.
/// Throws Parameter_error for an unknown extension or `.pwn` without normals, Input_error when the file
/// cannot be written (the message names it and gives the system's reason).
void write_point_cloud(const std::string& path, const Oriented_point_cloud& cloud,
                       const Write_options& options = {});

/// True when write_point_cloud() knows the extension of `path`.
bool is_writable_point_format(const std::string& path);

}  // namespace pmorph

#endif  // PMORPH_IO_WRITE_POINT_CLOUD_H
