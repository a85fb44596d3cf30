// pmorph: reading into a CGAL::Point_set_3, keeping every property of a PLY file.
#ifndef PMORPH_IO_READ_POINT_SET_H
#define PMORPH_IO_READ_POINT_SET_H

#include <pmorph/io/read_point_cloud.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <string>

namespace pmorph {

/// The Point_set_3 read_point_set() fills.
using Point_set = CGAL::Point_set_3<CGAL::Epick::Point_3, CGAL::Epick::Vector_3>;

/// \ingroup PkgPmorphIO
/// Reads `path` into `point_set` (cleared first), with the same formats, checks and errors as
/// read_point_cloud(). For PLY files every vertex property besides x, y, z, nx, ny, nz (colours, intensity,
/// labels...) becomes a Point_set_3 property of the same name and type, through CGAL::IO::read_PLY, after
/// pmorph's own reader has validated the file. The normal map is always present on return unless
/// `options.estimate_normals` is false and the file has none.
void read_point_set(const std::string& path, Point_set& point_set, const Read_options& options = {},
                    Read_report* report = nullptr);

}  // namespace pmorph

#endif  // PMORPH_IO_READ_POINT_SET_H
