// Reading and writing point clouds with pmorph: write a generated cloud as binary PLY and XYZ, read it
// back (checking it is bit-identical), read it into a CGAL::Point_set_3, and sample a mesh (Poisson disk and
// stratified).
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/read_point_set.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/sampling/mesh_sampling.h>

#include <cmath>
#include <cstdio>
#include <iostream>

int main() {
  // 1. A cloud on a unit sphere (a golden-angle spiral), with outward normals.
  pmorph::Oriented_point_cloud cloud;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1) / double(n), r = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
    pmorph::Vector3 p(r * std::cos(phi), r * std::sin(phi), z);
    cloud.push_back(p, p);
  }

  // 2. Write it (binary little-endian PLY by default; the format follows the extension) and read it back.
  pmorph::write_point_cloud("sphere.ply", cloud);
  pmorph::Write_options ascii;
  ascii.ascii = true;
  pmorph::write_point_cloud("sphere_ascii.ply", cloud, ascii);
  pmorph::write_point_cloud("sphere.xyz", cloud);
  for (const char* path : {"sphere.ply", "sphere_ascii.ply", "sphere.xyz"}) {
    pmorph::Read_report report;
    pmorph::Oriented_point_cloud back = pmorph::read_point_cloud(path, {}, &report);
    const bool same = back.points == cloud.points && back.normals == cloud.normals;
    std::cout << path << ": " << report.points << " points (" << report.format << "), "
              << (same ? "identical" : "DIFFERENT") << '\n';
    if (!same) return 1;
  }

  // 3. Errors name the file and the place.
  std::FILE* bad = std::fopen("bad.xyz", "w");
  std::fputs("0 0 0\n1 1 nan\n", bad);
  std::fclose(bad);
  try {
    pmorph::read_point_cloud("bad.xyz");
    return 1;
  } catch (const pmorph::Input_error& e) {
    std::cout << "expected error: " << e.what() << '\n';
  }

  // 4. Into a CGAL::Point_set_3 (PLY properties such as colours would be kept as properties).
  pmorph::Point_set point_set;
  pmorph::read_point_set("sphere.ply", point_set);
  std::cout << "Point_set_3: " << point_set.size() << " points, normals: " << point_set.has_normal_map() << '\n';

  // 5. A mesh sampled at spacing 0.05: area-uniform, exact face normals, Poisson-disk thinning.
  pmorph::Triangle_soup cube;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  pmorph::Mesh_sampling_options sampling;
  sampling.spacing = 0.05;
  pmorph::Mesh_sampling_report report;
  pmorph::Oriented_point_cloud samples = pmorph::sample_triangle_soup(cube, sampling, &report);
  std::cout << "cube: " << samples.size() << " samples from " << report.candidates << " candidates\n";
  pmorph::write_point_cloud("cube_samples.ply", samples);
  // The stratified method: the same count, one jittered sample per equal-area stratum, much faster and parallel
  // but with larger gaps (no minimum distance); for large dense inputs.
  sampling.method = pmorph::Mesh_sampling_method::stratified;
  const pmorph::Oriented_point_cloud stratified = pmorph::sample_triangle_soup(cube, sampling);
  std::cout << "cube, stratified: " << stratified.size() << " samples\n";
  return samples.size() > 0 && stratified.size() > 0 ? 0 : 1;
}
