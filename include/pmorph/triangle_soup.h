// pmorph: a triangle soup in double precision, the form in which meshes are read and sampled.
#ifndef PMORPH_TRIANGLE_SOUP_H
#define PMORPH_TRIANGLE_SOUP_H

#include <pmorph/point_cloud.h>

#include <array>
#include <cstddef>
#include <vector>

namespace pmorph {

/// \ingroup PkgPmorphRef
/// Vertices and triangles indexing them. Orientation follows the vertex order (counter-clockwise seen from
/// the side the normal points to). Polygons read from files are fan-triangulated from their first vertex.
struct Triangle_soup {
  std::vector<Vector3> vertices;
  std::vector<std::array<std::size_t, 3>> triangles;
};

}  // namespace pmorph

#endif  // PMORPH_TRIANGLE_SOUP_H
