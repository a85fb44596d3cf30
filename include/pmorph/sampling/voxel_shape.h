// pmorph: closed polyhedra built as unions of axis-aligned voxels (the built-in demo model, L-shapes and
// notched boxes for the exact Minkowski references of the tests).
#ifndef PMORPH_SAMPLING_VOXEL_SHAPE_H
#define PMORPH_SAMPLING_VOXEL_SHAPE_H

#include <pmorph/triangle_soup.h>

#include <functional>

namespace pmorph {

/// \ingroup PkgPmorphSampling
/// The boundary of the union of the voxels [i, i+1] x [j, j+1] x [k, k+1] * `voxel_size` (offset by `origin`)
/// for which filled(i, j, k) holds, 0 <= i < nx etc. Each boundary face of a voxel becomes two triangles,
/// oriented outward, so the soup is closed and every triangle lies on the exact boundary. Coplanar faces
/// are not merged: the soup is meant for sampling and for exact references, not for display.
/// Throws Parameter_error for non-positive dimensions or voxel size.
Triangle_soup voxel_shape_soup(int nx, int ny, int nz, const std::function<bool(int, int, int)>& filled,
                               double voxel_size = 1.0, const Vector3& origin = Vector3::Zero());

/// The built-in model of `pmorph demo`: a bracket (an L-profile block with a narrow slot cut into its
/// upright and a wide notch in its base), 8 x 6 x 4 voxels of size 0.125, centred at the origin. Its slot
/// (one voxel wide) closes under a dilation by a ball of radius above 0.0625; the notch stays open.
Triangle_soup demo_bracket_soup();

}  // namespace pmorph

#endif  // PMORPH_SAMPLING_VOXEL_SHAPE_H
