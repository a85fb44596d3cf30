// A program using an installed pmorph, as in the README's "C++ API" section: read a cloud (meshes are
// sampled), smooth it by projecting it onto its APSS surface, write the result.
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/sampling/mesh_sampling.h>
#include <pmorph/version.h>

#include <iostream>

int main(int argc, char** argv) {
  try {
    pmorph::Oriented_point_cloud cloud;
    if (argc > 1) {
      cloud = pmorph::read_point_cloud(argv[1]);  // .ply .xyz .pwn, or .off .obj .stl sampled
    } else {  // no argument: sample a unit cube
      pmorph::Triangle_soup cube;
      for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
      cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
      pmorph::Mesh_sampling_options sampling;
      sampling.spacing = 0.05;
      cloud = pmorph::sample_triangle_soup(cube, sampling);
    }
    auto surface = pmorph::make_point_set_surface(pmorph::Surface_kind::apss, cloud, pmorph::Pss_parameters{});
    pmorph::Oriented_point_cloud smoothed;
    for (const pmorph::Vector3& p : cloud.points) {
      pmorph::Surface_projection q = surface->project(p);
      if (q.status == pmorph::Projection_status::converged) smoothed.push_back(q.point, q.normal);
    }
    pmorph::write_point_cloud("smoothed.ply", smoothed);
    std::cout << "pmorph " << pmorph::version() << ": projected " << smoothed.size() << " of " << cloud.size()
              << " points, wrote smoothed.ply\n";
    return smoothed.size() > 0 ? 0 : 1;
  } catch (const std::exception& e) {  // pmorph::Input_error, pmorph::Parameter_error
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
