// pmorph: summary figures of a point cloud (what `pmorph info` prints).
#ifndef PMORPH_POINT_CLOUD_STATISTICS_H
#define PMORPH_POINT_CLOUD_STATISTICS_H

#include <pmorph/point_cloud.h>

#include <cstddef>

namespace pmorph {

/// \ingroup PkgPmorphRef
struct Point_cloud_statistics {
  std::size_t points = 0;
  bool has_normals = false;
  Vector3 bbox_min = Vector3::Zero(), bbox_max = Vector3::Zero();
  double diagonal = 0;      ///< of the axis-aligned bounding box
  double mean_spacing = 0;  ///< mean distance from a point to its nearest other point (0 with one point)
  double max_spacing = 0;   ///< largest such distance: an isolated point or a gap shows here
  std::size_t duplicate_points = 0;  ///< points whose nearest other point is at distance 0
};

/// Computes the statistics (a kd-tree nearest-neighbour query per point, parallel when TBB is there).
Point_cloud_statistics compute_statistics(const Oriented_point_cloud& cloud);

}  // namespace pmorph

#endif  // PMORPH_POINT_CLOUD_STATISTICS_H
