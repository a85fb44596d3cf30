// pmorph: per-point splat radii from the local sampling density (k nearest neighbours).
#ifndef PMORPH_RENDER_SPLAT_RADII_H
#define PMORPH_RENDER_SPLAT_RADII_H

#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud.h>

#include <vector>

namespace pmorph {

/// \ingroup PkgPmorphRef
/// The radius of each point's ball in the spherical cover of the TLDI paper (Sec. 4.1 and 7):
/// `scale` times the distance to its k-th nearest neighbour (the point itself excluded); the paper uses
/// k = 7 and scale = 0.65. A point whose k neighbours all coincide with it (duplicates) would get radius 0
/// and vanish from the cover: it gets the mean of the positive radii instead. Clouds with k or fewer
/// points throw Input_error. Parallel over the points (TBB when `parallel`), deterministic. `callback`
/// (optional) is told the fraction done during the neighbour grid's construction and between chunks of
/// queries; Operation_cancelled when it returns false.
std::vector<double> knn_splat_radii(const std::vector<Vector3>& points, unsigned int k = 7, double scale = 0.65,
                                    bool parallel = true, const Progress_callback& callback = {});

}  // namespace pmorph

#endif  // PMORPH_RENDER_SPLAT_RADII_H
