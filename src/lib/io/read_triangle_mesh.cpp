// read_triangle_mesh(): pmorph's soup readers, then CGAL's soup repair and conversion to a Surface_mesh.
#include <pmorph/io/read_triangle_mesh.h>

#include "io_util.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

#include <array>

namespace pmorph {

Triangle_mesh read_triangle_mesh(const std::string& path) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  Triangle_soup soup = read_triangle_soup(path);
  std::vector<CGAL::Epick::Point_3> points;
  points.reserve(soup.vertices.size());
  for (const Vector3& p : soup.vertices) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> triangles = std::move(soup.triangles);
  PMP::repair_polygon_soup(points, triangles);
  if (triangles.empty()) io_internal::fail(path, "no non-degenerate triangle");
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles)) PMP::orient_polygon_soup(points, triangles);
  Triangle_mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, mesh);
  return mesh;
}

}  // namespace pmorph
