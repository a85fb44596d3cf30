// pmorph: reading triangle meshes (OFF, OBJ, STL, PLY with faces) with precise error reports.
#ifndef PMORPH_IO_READ_TRIANGLE_MESH_H
#define PMORPH_IO_READ_TRIANGLE_MESH_H

#include <pmorph/error.h>
#include <pmorph/triangle_soup.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <functional>
#include <string>

namespace pmorph {

using Triangle_mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;

/// \ingroup PkgPmorphIO
/// Reads a polygon file as a triangle soup: `.off` (OFF, COFF, NOFF, CNOFF; extra per-vertex values are
/// ignored), `.obj` (`v` and `f` records, negative indices allowed, everything else ignored), `.stl` (ASCII or
/// binary; the facet normal stored in the file is ignored, orientation comes from the vertex order) and `.ply`
/// (element `face` with list `vertex_indices` or `vertex_index`). Polygons with more than three vertices are
/// fan-triangulated. Throws Input_error naming the file and line/element for malformed, truncated or lying
/// files, out-of-range indices, non-finite coordinates and files with no triangle. `callback` (progress in
/// [0, 1], return false to stop) is polled while loading (every few MB) and parsing (every 65 536 vertices,
/// faces or triangles); Operation_cancelled when it stops.
Triangle_soup read_triangle_soup(const std::string& path, const std::function<bool(double)>& callback = {});

/// \ingroup PkgPmorphIO
/// Reads a polygon file (formats of read_triangle_soup()) as a CGAL::Surface_mesh: duplicate points are
/// merged and degenerate triangles dropped (CGAL::Polygon_mesh_processing::repair_polygon_soup); a soup that
/// is not a consistent manifold mesh is oriented first (orient_polygon_soup, which may duplicate vertices).
Triangle_mesh read_triangle_mesh(const std::string& path);

}  // namespace pmorph

#endif  // PMORPH_IO_READ_TRIANGLE_MESH_H
