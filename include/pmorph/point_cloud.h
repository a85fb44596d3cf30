// pmorph: the compact double-precision oriented point cloud every operator works on.
#ifndef PMORPH_POINT_CLOUD_H
#define PMORPH_POINT_CLOUD_H

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pmorph {

/// Positions and normals in double precision, whatever kernel the caller uses. Exact kernels buy nothing
/// in least-squares fits, and one contiguous layout keeps the neighbour searches cache friendly.
using Vector3 = Eigen::Vector3d;

/// \ingroup PkgPmorphRef
/// An unorganized point cloud with (optional) unit normals. `normals` is either empty or as long as `points`.
struct Oriented_point_cloud {
  std::vector<Vector3> points;
  std::vector<Vector3> normals;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool has_normals() const { return !normals.empty() && normals.size() == points.size(); }
  void reserve(std::size_t n) {
    points.reserve(n);
    normals.reserve(n);
  }
  void push_back(const Vector3& p, const Vector3& n) {
    points.push_back(p);
    normals.push_back(n);
  }
};

}  // namespace pmorph

#endif  // PMORPH_POINT_CLOUD_H
