// pmorph internal: exact closest-sample queries for the ball fast path of the morphological projection.
#ifndef PMORPH_MORPHOLOGY_INTERNAL_CLOSEST_SAMPLE_H
#define PMORPH_MORPHOLOGY_INTERNAL_CLOSEST_SAMPLE_H

#include <pmorph/point_cloud.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace pmorph::internal {

/// The nearest sample to a query at any distance, through a tree of boxes and slabs (closest_sample.cpp).
/// The uniform grid of Neighbor_search answers the mean shift's small balls well, but a nearest search
/// from a point one element radius (tens of spacings) off the surface scans rings of empty cells; the
/// tree's bounds prune them (benchmark/README.md, Morphology).
/// Const queries, thread safe; copies share the (immutable) tree.
class Closest_sample_search {
 public:
  Closest_sample_search() = default;
  /// `parallel`: the tree's subtrees are built by TBB tasks (the same tree).
  explicit Closest_sample_search(const std::vector<Vector3>& points, bool parallel = false);
  bool empty() const { return impl_ == nullptr; }
  /// Index of the sample nearest to q (ties: the smallest index). Needs a non-empty point set.
  std::size_t nearest(const Vector3& q) const;
  /// The same answer, faster when sample `hint` is near the nearest one: its distance bounds the search
  /// from the start (any index is valid; out of range means no hint).
  std::size_t nearest(const Vector3& q, std::size_t hint) const;
  /// The indices of the samples with |p - q| < radius, increasing (replaces the contents of `out`).
  void in_ball(const Vector3& q, double radius, std::vector<std::size_t>& out) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace pmorph::internal

#endif  // PMORPH_MORPHOLOGY_INTERNAL_CLOSEST_SAMPLE_H
