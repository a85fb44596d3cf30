// The morphological sampler Σ: turn a dense sampling of a dilation (here the cube [-0.4, 0.4]^3 dilated by
// the cube [-0.1, 0.1]^3, i.e. the cube [-0.5, 0.5]^3, with each sample's fitted element centre) into a
// feature-preserving blue-noise sampling at the spacing σ_p = min(σ, l) / 2 of Sec. 3.5.
// With a file name argument it also draws doc/images/sampler_cube.png: plain 6D blue noise (left) against
// Σ with its feature samples in red (right).
#include <pmorph/render/camera.h>
#include <pmorph/render/image.h>
#include <pmorph/render/render_points.h>
#include <pmorph/sampling/morphological_sampler.h>

#include <algorithm>
#include <cmath>
#include <iostream>

int main(int argc, char** argv) {
  const double a = 0.4, s = 0.1, A = a + s;
  const double spacing = pmorph::morphological_spacing(/*PSS support*/ 0.08, /*element half side*/ s);  // 0.04

  // 1. A dense sampling (grid, 1/4 of the spacing) of the dilated cube: positions, normals, and c*(p), the
  //    centre of the element fitted at p (here the closest point of the input cube).
  pmorph::Morphological_samples dense;
  const int m = int(2 * A / (spacing / 4));
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2)
      for (int u = 0; u < m; ++u)
        for (int v = 0; v < m; ++v) {
          pmorph::Vector3 p, n = pmorph::Vector3::Zero();
          p[axis] = side * A;
          p[(axis + 1) % 3] = -A + (u + 0.5) * 2 * A / m;
          p[(axis + 2) % 3] = -A + (v + 0.5) * 2 * A / m;
          n[axis] = side;
          dense.cloud.push_back(p, n);
          dense.centroids.push_back(p.cwiseMax(pmorph::Vector3::Constant(-a)).cwiseMin(pmorph::Vector3::Constant(a)));
        }

  // 2. Σ(Π) = Π_1D* ∪ Π_2D*, in parallel, seeded: σ_c (Eq. 18) is the element scale s.
  const pmorph::Morphological_samples sigma = pmorph::morphological_sample<CGAL::Parallel_if_available_tag>(
      dense, spacing, pmorph::parameters::centroid_scale(s, CGAL::parameters::random_seed(1u)));
  std::cout << dense.size() << " dense samples -> " << sigma.size() << " samples: " << sigma.corner_count
            << " corners, " << sigma.feature_count - sigma.corner_count << " on feature lines, "
            << sigma.size() - sigma.feature_count << " blue noise\n";

  // 3. The feature samples lie on the cube's edges: two coordinates at ±A.
  for (std::size_t k = 0; k < sigma.feature_count; ++k) {
    pmorph::Vector3 q = sigma.cloud.points[k].cwiseAbs();
    std::sort(q.data(), q.data() + 3);
    if (std::abs(q[1] - A) > 1e-9 || std::abs(q[2] - A) > 1e-9) {
      std::cerr << "feature sample " << k << " is off the creases\n";
      return 1;
    }
  }
  if (sigma.corner_count != 8) return 1;
  if (argc < 2) return 0;

  // 4. The picture: samples as small discs on the (slightly shrunk, grey) dense surface, seen from a corner.
  const pmorph::Morphological_samples plain = pmorph::morphological_sample<CGAL::Parallel_if_available_tag>(
      dense, spacing, pmorph::parameters::detect_features(false, pmorph::parameters::centroid_scale(s)));
  pmorph::Oriented_point_cloud surface = dense.cloud;
  for (pmorph::Vector3& p : surface.points) p *= 1 - 0.6 * spacing;
  const int size = 480;
  const pmorph::Camera camera = pmorph::frame_bounding_box(pmorph::Vector3::Constant(-A), pmorph::Vector3::Constant(A),
                                                           size, size, pmorph::Vector3(-1, -1.3, -1.6).normalized());
  auto draw = [&](const pmorph::Morphological_samples& samples) {
    pmorph::Render_cloud grey;
    grey.cloud = &surface;
    grey.colour = pmorph::Rgb{235, 235, 235};
    grey.radius = spacing / 4;
    pmorph::Render_cloud dots;
    dots.cloud = &samples.cloud;
    dots.colour = pmorph::Rgb{40, 80, 200};
    dots.radius = 0.3 * spacing;
    dots.highlighted.assign(samples.size(), 0);
    std::fill(dots.highlighted.begin(), dots.highlighted.begin() + std::ptrdiff_t(samples.feature_count), 1);
    return pmorph::render_points({grey, dots}, camera);
  };
  const pmorph::Image left = draw(plain), right = draw(sigma);
  pmorph::Image both(2 * size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) both.at(x, y) = left.at(x, y), both.at(size + x, y) = right.at(x, y);
  pmorph::write_png(argv[1], both);
  std::cout << "wrote " << argv[1] << '\n';
  return 0;
}
