// Dilates and erodes CGAL's fandisk with a sphere, a cube and a point-sampled element, and writes the
// results (dilate_sphere.ply, erode_sphere.ply, dilate_cube.ply, erode_cube.ply, dilate_points.ply).
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/morphology/dilate.h>
#include <pmorph/morphology/erode.h>
#include <pmorph/sampling/mesh_sampling.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_set = CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3>;
using Oriented_point = std::pair<Kernel::Point_3, Kernel::Vector_3>;

int main() {
  const char* data = std::getenv("CGAL_DATA_DIR");
  const std::string path = std::string(data ? data : ".") + "/meshes/fandisk.off";
  const pmorph::Triangle_mesh mesh = pmorph::read_triangle_mesh(path);

  // The input: a Poisson-disk sampling of the mesh (1 % of the diagonal) in a CGAL::Point_set_3.
  pmorph::Mesh_sampling_options sampling;
  sampling.spacing_fraction = 0.01;
  const pmorph::Oriented_point_cloud samples = pmorph::sample_triangle_mesh(mesh, sampling);
  Point_set points;
  points.add_normal_map();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const pmorph::Vector3 &p = samples.points[i], &n = samples.normals[i];
    points.insert(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
  }
  const CGAL::Bbox_3 box = CGAL::bbox_3(points.points().begin(), points.points().end());
  const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                    CGAL::square(box.zmax() - box.zmin()));
  const double s = 0.04 * diagonal;  // element scale: 4 % of the diagonal
  const auto np = pmorph::parameters::spacing(0.01 * diagonal);

  // A point-sampled element: here a sampling of a tetrahedron (any oriented sampling of a shape will do).
  pmorph::Oriented_point_cloud tetra;
  const pmorph::Vector3 v[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (int f = 0; f < 4; ++f)
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; i + j <= 10; ++j)
        tetra.push_back(v[(f + 1) % 4] + (v[(f + 2) % 4] - v[(f + 1) % 4]) * i / 10.0 +
                            (v[(f + 3) % 4] - v[(f + 1) % 4]) * j / 10.0,
                        -v[f].normalized());

  bool ok = true;
  auto run = [&](const std::string& name, auto&& operation) {
    std::vector<Oriented_point> out;
    const pmorph::Morphology_report report = operation(std::back_inserter(out));
    pmorph::Oriented_point_cloud cloud;
    for (const auto& [p, n] : out) cloud.push_back({p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()});
    pmorph::write_point_cloud(name + ".ply", cloud);
    std::cout << name << ": " << out.size() << " points, " << report.number_of_projections
              << " morphological projections (" << std::lround(report.projections_per_second) << "/s)\n";
    ok = ok && report.status == pmorph::Morphology_status::success && !out.empty();
  };
  using Tag = CGAL::Parallel_if_available_tag;
  run("dilate_sphere", [&](auto out) { return pmorph::dilate<Tag>(points, pmorph::Ball_element(s), out, np); });
  run("erode_sphere", [&](auto out) { return pmorph::erode<Tag>(points, pmorph::Ball_element(s), out, np); });
  run("dilate_cube", [&](auto out) { return pmorph::dilate<Tag>(points, pmorph::Cube_element(s), out, np); });
  run("erode_cube", [&](auto out) { return pmorph::erode<Tag>(points, pmorph::Cube_element(s), out, np); });
  run("dilate_points", [&](auto out) {
    // The IMLS element costs a neighbour search per evaluation: a coarser output keeps the example fast.
    return pmorph::dilate<Tag>(points, pmorph::Point_sampled_element(tetra, s), out,
                               pmorph::parameters::spacing(0.02 * diagonal));
  });
  return ok ? 0 : 1;
}
