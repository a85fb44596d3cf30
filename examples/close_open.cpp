// Closes and opens CGAL's fandisk with a ball and chains operators (a closing by a ball, then an opening by
// a cube) with the morphological sampler between steps; writes close_sphere.ply, open_sphere.ply, chain.ply.
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/morphology/close.h>
#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/morphology/open.h>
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

  // The input: a coarse Poisson-disk sampling of the mesh (2 % of the diagonal) in a CGAL::Point_set_3.
  pmorph::Mesh_sampling_options sampling;
  sampling.spacing_fraction = 0.02;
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
  const double s = 0.05 * diagonal;  // element scale: 5 % of the diagonal
  // σ_p of the whole sequence (the default would be min(σ, s) / 2; coarser keeps the example fast).
  const auto np = pmorph::parameters::spacing(0.02 * diagonal);

  bool ok = true;
  auto report_on = [&](const std::string& name, const std::vector<Oriented_point>& out,
                       const pmorph::Morphology_sequence_report& report) {
    pmorph::Oriented_point_cloud cloud;
    for (const auto& [p, n] : out) cloud.push_back({p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()});
    pmorph::write_point_cloud(name + ".ply", cloud);
    std::cout << name << ": " << out.size() << " points in " << report.seconds << " s;";
    for (const pmorph::Morphology_step_report& step : report.steps)
      std::cout << ' ' << pmorph::to_string(step.side) << " (" << step.element << ") " << step.morphology.number_of_points
                << " -> " << step.resampled_points << " (" << step.feature_points << " on creases)";
    std::cout << '\n';
    ok = ok && report.status == pmorph::Morphology_status::success && !out.empty();
  };
  using Tag = CGAL::Parallel_if_available_tag;
  {
    std::vector<Oriented_point> out;
    const auto report = pmorph::close<Tag>(points, pmorph::Ball_element(s), std::back_inserter(out), np);
    report_on("close_sphere", out, report);
  }
  {
    std::vector<Oriented_point> out;
    const auto report = pmorph::open<Tag>(points, pmorph::Ball_element(s), std::back_inserter(out), np);
    report_on("open_sphere", out, report);
  }
  {
    // Any chain: steps {operation, element} on the library's internal cloud type.
    const pmorph::Morphology_sequence chain{{pmorph::Morphology_operation::closing, pmorph::Ball_element(s)},
                                            {pmorph::Morphology_operation::opening, pmorph::Cube_element(s)}};
    pmorph::Morphology_sequence_parameters parameters;
    parameters.spacing = 0.02 * diagonal;
    pmorph::Morphological_samples result;
    const auto report = pmorph::apply_morphology_sequence(samples, chain, parameters, result);
    std::vector<Oriented_point> out;
    for (std::size_t i = 0; i < result.size(); ++i) {
      const pmorph::Vector3 &p = result.cloud.points[i], &n = result.cloud.normals[i];
      out.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
    }
    report_on("chain", out, report);
  }
  return ok ? 0 : 1;
}
