// Two CGAL models colliding over an animation (the paper's HORSE-through-EPHESUS idea): a small bunny flies
// through an elephant; every frame both TLDIs are rebuilt from scratch (no hierarchy survives between
// frames), the collision is queried, and the frame is rendered with the colliding pixels in red.
#include <pmorph/collision/collide.h>
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/render/render_points.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <cstdlib>
#include <iostream>
#include <string>

int main() {
  const char* data = std::getenv("CGAL_DATA_DIR");
  const std::string dir = data ? data : "data";
  pmorph::Read_options read;
  read.sample_spacing_fraction = 0.006;  // about 20k points per model: fast enough for a test
  pmorph::Oriented_point_cloud elephant, bunny;
  try {
    elephant = pmorph::read_point_cloud(dir + "/meshes/elephant.off", read);
    bunny = pmorph::read_point_cloud(dir + "/meshes/bunny00.off", read);
  } catch (const pmorph::Input_error& e) {
    std::cout << "CGAL data set not found (" << e.what() << "): nothing to do\n";
    return 0;
  }
  // Normalize: the elephant into [-1, 1]^3, the bunny to a third of that.
  auto fit = [](pmorph::Oriented_point_cloud& cloud, double half_size) {
    pmorph::Vector3 lo, hi;
    pmorph::bounding_box({&cloud}, lo, hi);
    const double scale = 2 * half_size / (hi - lo).maxCoeff();
    for (pmorph::Vector3& p : cloud.points) p = (p - 0.5 * (lo + hi)) * scale;
  };
  fit(elephant, 1.0);
  fit(bunny, 0.3);

  pmorph::Splat_cloud a, b;
  a.points = elephant.points;
  b.points = bunny.points;
  pmorph::estimate_radii(a);  // 0.65 x distance to the 7th neighbour, as in the paper
  pmorph::estimate_radii(b);  // rigid motions keep the radii: estimated once

  pmorph::Camera camera;  // closer than the paper's benchmark camera, so the models fill the frame
  camera.eye = pmorph::Vector3(0, 0.4, 3);
  camera.fov_y_degrees = 50;
  camera.width = camera.height = 320;
  // Both models are closed surfaces: count the bunny inside the elephant as a collision too (pmorph's
  // `solid` option; the paper's test sees only crossing surfaces).
  pmorph::Collision_options options;
  options.solid = true;
  pmorph::Tldi_workspace workspace;  // the rasterizer's buffers, reused by every frame
  options.workspace = &workspace;
  const int frames = 6;
  int colliding_frames = 0;
  for (int f = 0; f < frames; ++f) {
    const double x = -2.0 + 4.0 * f / (frames - 1);  // the bunny moves from left to right at mid height
    b.transform = {1, 0, 0, x, 0, 1, 0, 0.1, 0, 0, 1, 0.1};
    const pmorph::Collision_result result = pmorph::collide(a, b, camera, options);
    colliding_frames += result.collides;

    pmorph::Oriented_point_cloud moved = bunny;
    for (pmorph::Vector3& p : moved.points) p += pmorph::Vector3(x, 0.1, 0.1);
    pmorph::Render_cloud ra, rb;
    ra.cloud = &elephant;
    ra.radii = a.radii;
    rb.cloud = &moved;
    rb.radii = b.radii;
    rb.colour = pmorph::Rgb{235, 170, 60};
    pmorph::Render_options render;
    render.highlight_pixels.assign(std::size_t(camera.width) * camera.height, 0);
    for (std::uint32_t p : result.colliding_pixels) render.highlight_pixels[p] = 1;
    const std::string name = "collision_frame_" + std::to_string(f) + ".png";
    pmorph::write_png(name, pmorph::render_points({ra, rb}, camera, render));
    std::cout << name << ": bunny at x = " << x << ", "
              << (result.collides ? "collision (" + std::to_string(result.colliding_pixels.size()) + " pixels)"
                                  : "no collision")
              << ", TLDIs " << result.build_ms << " ms + query " << result.query_ms << " ms\n";
  }

  // The same query from any point range (CGAL-style entry). With normals (here the meshes' normals, in a
  // Point_set_3's normal property) the splats are oriented discs and the stack spans are tested too, the
  // configuration that meets issue 5's accuracy goals; without normals, the paper's cylinders and test.
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto point_set = [](const pmorph::Oriented_point_cloud& cloud, const pmorph::Vector3& offset, bool normals) {
    CGAL::Point_set_3<Kernel::Point_3> set;
    if (normals) set.add_normal_map();
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const pmorph::Vector3 p = cloud.points[i] + offset, &n = cloud.normals[i];
      if (normals)
        set.insert(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
      else
        set.insert(Kernel::Point_3(p.x(), p.y(), p.z()));
    }
    return set;
  };
  const pmorph::Vector3 crossing(-0.4, 0.1, 0.1);  // frame 2's pose: the bunny enters the elephant
  bool entered = false;
  for (const bool normals : {true, false}) {
    const pmorph::Collision_result result = pmorph::collide(point_set(elephant, pmorph::Vector3::Zero(), normals),
                                                            point_set(bunny, crossing, normals), camera);
    std::cout << "CGAL-style entry, " << (normals ? "oriented splats + stack spans: " : "paper's cylinders: ")
              << (result.collides ? "collision (" + std::to_string(result.colliding_pixels.size()) + " pixels)"
                                  : "no collision")
              << "\n";
    entered = entered || (normals && result.collides);
  }
  // The bunny starts and ends outside the elephant and crosses it in between.
  return colliding_frames > 0 && colliding_frames < frames && entered ? 0 : 1;
}
