// The kd-tree behind internal::Closest_sample_search (nanoflann, Debian's libnanoflann-dev).
#include <pmorph/morphology/internal/closest_sample.h>

#include <nanoflann.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>

namespace pmorph::internal {

namespace {

struct Cloud {
  std::vector<Vector3> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][int(d)]; }
  template <typename Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud, double, std::uint32_t>,
                                                 Cloud, 3, std::uint32_t>;

// One nearest neighbour, ties broken by the smallest index so that the answer does not depend on the
// tree's visiting order.
class Nearest_result {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;
  Nearest_result(const std::uint32_t* original, double bound2) : original_(original), d2_(bound2) {}
  std::size_t size() const { return found_ ? 1 : 0; }
  bool full() const { return found_; }
  bool addPoint(double d2, std::uint32_t slot) {
    const std::uint32_t i = original_[slot];
    if (d2 < d2_ || (d2 == d2_ && i < index_)) d2_ = d2, index_ = i, found_ = true;
    return true;
  }
  double worstDist() const { return d2_; }
  std::uint32_t index() const { return index_; }

 private:
  const std::uint32_t* original_;
  double d2_;
  std::uint32_t index_ = 0;
  bool found_ = false;
};

// Every sample within a fixed radius, appended to a caller's vector (no allocation once it has grown).
class Ball_result {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;
  Ball_result(const std::uint32_t* original, double r2, std::vector<std::size_t>& out)
      : original_(original), r2_(r2), out_(out) {}
  std::size_t size() const { return out_.size(); }
  bool full() const { return true; }
  bool addPoint(double d2, std::uint32_t slot) {
    if (d2 <= r2_) out_.push_back(original_[slot]);
    return true;
  }
  double worstDist() const { return r2_; }

 private:
  const std::uint32_t* original_;
  double r2_;
  std::vector<std::size_t>& out_;
};

}  // namespace

// After the build the points are stored in the tree's leaf order (and the tree's index made the identity),
// so that a leaf's points are contiguous: about twice as fast as nanoflann's indirection on 1M points.
struct Closest_sample_search::Impl {
  Cloud cloud;
  Tree tree;
  std::vector<std::uint32_t> original;  // input index of each slot
  std::vector<std::uint32_t> slot_of;   // slot of each input index
  explicit Impl(const std::vector<Vector3>& points)
      : cloud{points}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(8)) {
    tree.buildIndex();
    original.assign(tree.vAcc.begin(), tree.vAcc.end());
    slot_of.resize(points.size());
    for (std::size_t k = 0; k < original.size(); ++k) {
      cloud.points[k] = points[original[k]];
      slot_of[original[k]] = std::uint32_t(k);
      tree.vAcc[k] = std::uint32_t(k);
    }
  }
};

Closest_sample_search::Closest_sample_search(const std::vector<Vector3>& points) {
  if (!points.empty()) impl_ = std::make_shared<const Impl>(points);
}

std::size_t Closest_sample_search::nearest(const Vector3& q) const {
  Nearest_result result(impl_->original.data(), std::numeric_limits<double>::infinity());
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return result.index();
}

std::size_t Closest_sample_search::nearest(const Vector3& q, std::size_t hint) const {
  const std::vector<Vector3>& points = impl_->cloud.points;
  if (hint >= points.size()) return nearest(q);
  // The search only visits points strictly below the bound: widen it so that the hint itself and any
  // point at exactly its distance are still compared (same answer, ties included, as without a hint).
  const double d2 = (points[impl_->slot_of[hint]] - q).squaredNorm();
  Nearest_result result(impl_->original.data(), d2 * (1 + 1e-9) + std::numeric_limits<double>::min());
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return result.size() ? result.index() : nearest(q);
}

void Closest_sample_search::in_ball(const Vector3& q, double radius, std::vector<std::size_t>& out) const {
  out.clear();
  if (!impl_) return;
  Ball_result result(impl_->original.data(), radius * radius, out);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  std::sort(out.begin(), out.end());
}

}  // namespace pmorph::internal
