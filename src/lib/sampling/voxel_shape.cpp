#include <pmorph/sampling/voxel_shape.h>

#include <pmorph/error.h>

#include <array>
#include <string>

namespace pmorph {

Triangle_soup voxel_shape_soup(int nx, int ny, int nz, const std::function<bool(int, int, int)>& filled,
                               double voxel_size, const Vector3& origin) {
  if (nx <= 0 || ny <= 0 || nz <= 0)
    throw Parameter_error("voxel_shape_soup: dimensions must be positive, got " + std::to_string(nx) + " x " +
                          std::to_string(ny) + " x " + std::to_string(nz));
  if (!(voxel_size > 0)) throw Parameter_error("voxel_shape_soup: voxel_size must be positive");
  auto inside = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && filled(i, j, k);
  };
  Triangle_soup soup;
  auto corner = [&](int i, int j, int k) {
    soup.vertices.emplace_back(origin + voxel_size * Vector3(i, j, k));
    return soup.vertices.size() - 1;
  };
  // For each axis and direction, the face's four corners in counter-clockwise order seen from outside.
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!inside(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            std::array<int, 3> n{i, j, k};
            n[axis] += side ? 1 : -1;
            if (inside(n[0], n[1], n[2])) continue;
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            std::array<int, 3> base{i, j, k};
            base[axis] += side;
            std::array<std::array<int, 3>, 4> quad;
            for (auto& q : quad) q = base;
            quad[1][u] += 1;
            quad[2][u] += 1;
            quad[2][v] += 1;
            quad[3][v] += 1;
            // (u, v, axis) is right-handed, so this order faces +axis; flip it for the -axis side.
            if (!side) std::swap(quad[1], quad[3]);
            std::array<std::size_t, 4> id;
            for (int c = 0; c < 4; ++c) id[c] = corner(quad[c][0], quad[c][1], quad[c][2]);
            soup.triangles.push_back({id[0], id[1], id[2]});
            soup.triangles.push_back({id[0], id[2], id[3]});
          }
      }
  return soup;
}

Triangle_soup demo_bracket_soup() {
  // x in [0, 8), y in [0, 6) (up), z in [0, 4). Base: y < 2 over the whole footprint, minus a notch of
  // three voxels in x at the front (z = 0). Upright: x < 3, full height, with a one-voxel slot at x = 1
  // from y = 3 up.
  auto filled = [](int i, int j, int k) {
    if (j < 2) return !(i >= 4 && i < 7 && k == 0 && j == 1);
    if (i >= 3) return false;
    return !(i == 1 && j >= 3);
  };
  const double voxel = 0.125;
  return voxel_shape_soup(8, 6, 4, filled, voxel, Vector3(-4 * voxel, -3 * voxel, -2 * voxel));
}

}  // namespace pmorph
