// Table 2 (b): CGAL's exact Minkowski sum (minkowski_sum_3 on Epeck Nef polyhedra) of fandisk with a cube
// of half side s = 3 % of the diagonal, the mesh-based reference of the paper's comparison. Prints a line per
// stage as it goes, so a run stopped by a time limit still tells how far it came:
//   timeout 1200 ./build/benchmark/bench_minkowski_nef [half side as a fraction of the diagonal, default 0.03]
#include <pmorph/io/read_triangle_mesh.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/minkowski_sum_3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using Nef = CGAL::Nef_polyhedron_3<EK>;
using EMesh = CGAL::Surface_mesh<EK::Point_3>;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  const double fraction = argc > 1 ? std::stod(argv[1]) : 0.03;
  const auto t0 = Clock::now();
  const pmorph::Triangle_mesh mesh = pmorph::read_triangle_mesh(std::string(PMORPH_CGAL_DATA_DIR) + "/meshes/fandisk.off");
  const CGAL::Bbox_3 box = CGAL::Polygon_mesh_processing::bbox(mesh);
  const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                    CGAL::square(box.zmax() - box.zmin()));
  const double s = fraction * diagonal;
  EMesh exact;
  CGAL::copy_face_graph(mesh, exact);
  std::printf("fandisk: %zu faces, diagonal %.6g, cube half side %.6g (%.3g of the diagonal)\n",
              std::size_t(num_faces(exact)), diagonal, s, fraction);
  std::fflush(stdout);
  Nef input(exact);
  std::printf("[%8.1f s] fandisk as an Epeck Nef polyhedron (simple: %d)\n", since(t0), int(input.is_simple()));
  std::fflush(stdout);
  EMesh cube_mesh;
  CGAL::make_hexahedron(EK::Point_3(-s, -s, -s), EK::Point_3(s, -s, -s), EK::Point_3(s, s, -s), EK::Point_3(-s, s, -s),
                        EK::Point_3(-s, s, s), EK::Point_3(-s, -s, s), EK::Point_3(s, -s, s), EK::Point_3(s, s, s),
                        cube_mesh);
  Nef cube(cube_mesh);
  std::printf("[%8.1f s] cube ready; minkowski_sum_3 starts\n", since(t0));
  std::fflush(stdout);
  const auto t1 = Clock::now();
  Nef sum = CGAL::minkowski_sum_3(input, cube);
  const double sum_seconds = since(t1);
  EMesh out;
  CGAL::convert_nef_polyhedron_to_polygon_mesh(sum, out, true);
  std::printf("[%8.1f s] minkowski_sum_3 finished in %.1f s: %zu vertices, %zu faces\n", since(t0), sum_seconds,
              std::size_t(num_vertices(out)), std::size_t(num_faces(out)));
  return 0;
}
