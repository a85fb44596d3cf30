// read_point_set(): pmorph's reader validates, CGAL's PLY reader keeps every property.
#include <pmorph/io/read_point_set.h>

#include "io_util.h"

#include <CGAL/IO/PLY.h>
#include <CGAL/Point_set_3/IO.h>

#include <fstream>

namespace pmorph {

void read_point_set(const std::string& path, Point_set& point_set, const Read_options& options, Read_report* report) {
  Read_report local;
  Read_report& r = report ? *report : local;
  // Validation (counts, numbers, finiteness, normals) and normal estimation when needed.
  Oriented_point_cloud cloud = read_point_cloud(path, options, &r);
  point_set.clear();
  if (io_internal::extension(path) == ".ply") {
    std::ifstream in(path, std::ios::binary);
    if (!in || !CGAL::IO::read_PLY(in, point_set) || point_set.size() != cloud.size())
      io_internal::fail(path, "CGAL's PLY reader rejected a file pmorph's reader accepted (please report it)");
    // The normals pmorph validated (normalised) or estimated replace the raw ones.
  } else {
    point_set.reserve(cloud.size());
    for (const Vector3& p : cloud.points) point_set.insert(CGAL::Epick::Point_3(p.x(), p.y(), p.z()));
  }
  if (!cloud.has_normals()) return;
  if (!point_set.has_normal_map()) point_set.add_normal_map();
  std::size_t i = 0;
  for (auto it = point_set.begin(); it != point_set.end(); ++it, ++i) {
    const Vector3& n = cloud.normals[i];
    point_set.normal(*it) = CGAL::Epick::Vector_3(n.x(), n.y(), n.z());
  }
}

}  // namespace pmorph
