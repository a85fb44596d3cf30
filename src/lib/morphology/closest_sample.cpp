// The bounding-volume tree behind internal::Closest_sample_search.
#include <pmorph/morphology/internal/closest_sample.h>

#include <Eigen/Eigenvalues>

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>

namespace pmorph::internal {

namespace {

// Up to this many samples per leaf (64 to 128 in a leaf). The slab bound below keeps the visited leaves to
// those under the query, so leaves much larger than a plain kd-tree's pay: fewer levels to descend, and a
// leaf is one vectorised scan. Nearest queries one element radius off 1.2M fandisk samples, CPU time per
// query against 16: 32 0.92, 64 0.87, 128 0.86, 256 0.92 (scalar scans; 128 vectorised: 0.82).
constexpr std::uint32_t leaf_size = 128;

// A node's points lie in its box and in its slab: the cylinder of axis n through c, a <= (p - c).n <= b,
// at most r from the axis. Samples of a surface make the slab thin where the node is small against the
// curvature radius, and a query one element radius above the surface then reaches only the nodes below it
// (the box of a tilted patch is thick and the ball meets the boxes of a whole disk around the foot).
// Floats rounded outwards (c and n are exact floats that the slab was measured from): one cache line.
struct Node {
  float lo[3], hi[3];
  float c[3], n[3];
  float a, b, r;
  std::uint32_t link;  // internal: the right child (the left one follows the node); leaf: leaf_bit | leaf index
};
static_assert(sizeof(Node) == 64);
constexpr std::uint32_t leaf_bit = 0x80000000u;

float round_down(double v) {
  const float f = float(v);
  return double(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float round_up(double v) {
  const float f = float(v);
  return double(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

// The lower bound is a computed quantity: a node is skipped only when it exceeds the best squared distance
// by more than a relative 1e-9, far above its rounding, so that no sample at the best distance is missed.
constexpr double prune_factor = 1 - 1e-9;

// max through the SSE2 instruction: branch-free (the traversal's comparisons are unpredictable).
inline double max2(double a, double b) { return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(a), _mm_set_sd(b))); }
inline double gap(double v, double lo, double hi) { return max2(max2(lo - v, v - hi), 0.0); }

// Returns early, from the box alone, when that already exceeds `limit`.
inline double lower_bound2(const Node& node, const double* q, double limit) {
  const double g0 = gap(q[0], double(node.lo[0]), double(node.hi[0]));
  const double g1 = gap(q[1], double(node.lo[1]), double(node.hi[1]));
  const double g2 = gap(q[2], double(node.lo[2]), double(node.hi[2]));
  const double box = (g0 * g0 + g1 * g1 + g2 * g2) * prune_factor;
  if (box > limit) return box;
  const double v0 = q[0] - double(node.c[0]), v1 = q[1] - double(node.c[1]), v2 = q[2] - double(node.c[2]);
  const double u = v0 * double(node.n[0]) + v1 * double(node.n[1]) + v2 * double(node.n[2]);
  const double g = gap(u, double(node.a), double(node.b));
  const double t2 = v0 * v0 + v1 * v1 + v2 * v2 - u * u;
  const double r = double(node.r);
  const double h = max2(std::sqrt(max2(t2, 0.0)) - r, 0.0);
  return max2(box, (g * g + h * h) * prune_factor);
}

// The distance as nanoflann's L2 adaptor summed it (query minus point, x then y then z), which the
// previous kd-tree compared: the same nearest sample.
inline double distance2(const double* q, const Vector3& p) {
  const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

// The points are stored in the tree's leaf order so that a leaf is one contiguous run.
struct Closest_sample_search::Impl {
  std::vector<Vector3> points;          // in slot order
  std::vector<double> x, y, z;          // the same coordinates, one array each (the leaf scans)
  std::vector<std::uint32_t> original;  // input index of each slot
  std::vector<std::uint32_t> slot_of;   // slot of each input index
  std::vector<Node> nodes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> leaves;  // slots [first, last) of each leaf
  // The bounds are of the points minus `origin` (the box centre: float precision relative to the set's
  // size, not its position), each widened by `slack`, far above the rounding of those subtractions.
  Vector3 origin = Vector3::Zero();
  double slack = 0;

  explicit Impl(const std::vector<Vector3>& input) : points(input), original(input.size()), slot_of(input.size()) {
    std::iota(original.begin(), original.end(), 0u);
    Vector3 lo = input[0], hi = lo;
    for (const Vector3& p : input) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    origin = 0.5 * (lo + hi);
    slack = 1e-12 * (origin.cwiseAbs().maxCoeff() + (hi - lo).maxCoeff());
    for (Vector3& p : points) p -= origin;
    nodes.reserve(2 * (input.size() / leaf_size + 1));
    build(0, std::uint32_t(input.size()));
    std::vector<Vector3> sorted(points.size());
    for (std::size_t k = 0; k < original.size(); ++k) {
      sorted[k] = input[original[k]];
      slot_of[original[k]] = std::uint32_t(k);
    }
    points.swap(sorted);
    x.resize(points.size()), y.resize(points.size()), z.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) x[k] = points[k][0], y[k] = points[k][1], z[k] = points[k][2];
  }

  // Builds the subtree of original[first, last) (a median split of the box's longest side) and returns
  // its node. `points` is still in input order, minus the origin, here.
  std::uint32_t build(std::uint32_t first, std::uint32_t last) {
    const std::uint32_t id = std::uint32_t(nodes.size());
    nodes.emplace_back();
    Vector3 lo = points[original[first]], hi = lo, mean = Vector3::Zero();
    for (std::uint32_t k = first; k < last; ++k) {
      const Vector3& p = points[original[k]];
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p), mean += p;
    }
    mean /= double(last - first);
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::uint32_t k = first; k < last; ++k) {
      const Vector3 d = points[original[k]] - mean;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(covariance);
    Vector3 n = eigen.eigenvectors().col(0);
    if (!n.allFinite() || !(n.norm() > 0.5)) n = Vector3::UnitZ();
    n.normalize();
    Node& node = nodes[id];
    for (int d = 0; d < 3; ++d) {
      node.lo[d] = round_down(lo[d] - slack), node.hi[d] = round_up(hi[d] + slack);
      node.c[d] = float(mean[d]), node.n[d] = float(n[d]);
    }
    // The slab from the same arithmetic as lower_bound2 on the stored centre and axis.
    double a = std::numeric_limits<double>::infinity(), b = -a, r = 0;
    for (std::uint32_t k = first; k < last; ++k) {
      const Vector3& p = points[original[k]];
      const double v0 = p[0] - double(node.c[0]), v1 = p[1] - double(node.c[1]), v2 = p[2] - double(node.c[2]);
      const double u = v0 * double(node.n[0]) + v1 * double(node.n[1]) + v2 * double(node.n[2]);
      a = std::min(a, u), b = std::max(b, u);
      r = std::max(r, std::sqrt(std::max(0.0, v0 * v0 + v1 * v1 + v2 * v2 - u * u)));
    }
    node.a = round_down(a - slack), node.b = round_up(b + slack), node.r = round_up(r + slack);
    if (last - first <= leaf_size) {
      node.link = leaf_bit | std::uint32_t(leaves.size());
      leaves.emplace_back(first, last);
      return id;
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::uint32_t middle = first + (last - first) / 2;
    // Ties on the coordinate by index: the tree does not depend on the library's nth_element.
    std::nth_element(original.begin() + first, original.begin() + middle, original.begin() + last,
                     [&](std::uint32_t i, std::uint32_t j) {
                       const double pi = points[i][axis], pj = points[j][axis];
                       return pi < pj || (pi == pj && i < j);
                     });
    build(first, middle);
    const std::uint32_t right = build(middle, last);
    nodes[id].link = right;  // `node` may have moved: the vector grew
    return id;
  }

  // The sample of smallest distance (ties: smallest input index) among those at most sqrt(best2) away,
  // starting from the candidate (best2, best).
  void nearest(const Vector3& query, double& best2, std::uint32_t& best) const {
    const double* q = query.data();
    const Vector3 shifted = query - origin;
    const double* o = shifted.data();
    struct Entry {
      std::uint32_t node;
      double bound2;
    };
    Entry stack[128];
    int top = 0;
    stack[top++] = {0, lower_bound2(nodes[0], o, best2)};
    while (top > 0) {
      const Entry e = stack[--top];
      if (e.bound2 > best2) continue;
      const Node& node = nodes[e.node];
      if (node.link & leaf_bit) {
        const auto [first, last] = leaves[node.link & ~leaf_bit];
        // Distances first (a vectorised loop over the coordinate arrays), then the minimum.
        double d2[leaf_size];
        const std::uint32_t count = last - first;
        const double *xs = x.data() + first, *ys = y.data() + first, *zs = z.data() + first;
        for (std::uint32_t k = 0; k < count; ++k) {
          const double dx = q[0] - xs[k], dy = q[1] - ys[k], dz = q[2] - zs[k];
          d2[k] = dx * dx + dy * dy + dz * dz;
        }
        for (std::uint32_t k = 0; k < count; ++k)
          if (d2[k] <= best2 && (d2[k] < best2 || original[first + k] < best)) best2 = d2[k], best = original[first + k];
        continue;
      }
      const std::uint32_t left = e.node + 1, right = node.link;
      const double bl = lower_bound2(nodes[left], o, best2), br = lower_bound2(nodes[right], o, best2);
      // The nearer child is taken first (pushed last).
      if (bl <= br) {
        if (br <= best2) stack[top++] = {right, br};
        if (bl <= best2) stack[top++] = {left, bl};
      } else {
        if (bl <= best2) stack[top++] = {left, bl};
        if (br <= best2) stack[top++] = {right, br};
      }
    }
  }
};

Closest_sample_search::Closest_sample_search(const std::vector<Vector3>& points) {
  if (!points.empty()) impl_ = std::make_shared<const Impl>(points);
}

std::size_t Closest_sample_search::nearest(const Vector3& q) const {
  double best2 = std::numeric_limits<double>::infinity();
  std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
  impl_->nearest(q, best2, best);
  return best == std::numeric_limits<std::uint32_t>::max() ? 0 : best;  // 0 for a non-finite query
}

std::size_t Closest_sample_search::nearest(const Vector3& q, std::size_t hint) const {
  if (hint >= impl_->points.size()) return nearest(q);
  // The hint is a candidate: its distance bounds the search from the start.
  double best2 = distance2(q.data(), impl_->points[impl_->slot_of[hint]]);
  std::uint32_t best = std::uint32_t(hint);
  impl_->nearest(q, best2, best);
  return best;
}

void Closest_sample_search::in_ball(const Vector3& q, double radius, std::vector<std::size_t>& out) const {
  out.clear();
  if (!impl_) return;
  const double r2 = radius * radius;
  const Vector3 shifted = q - impl_->origin;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t id = stack[--top];
    const Node& node = impl_->nodes[id];
    if (lower_bound2(node, shifted.data(), r2) > r2) continue;
    if (node.link & leaf_bit) {
      const auto [first, last] = impl_->leaves[node.link & ~leaf_bit];
      for (std::uint32_t k = first; k < last; ++k)
        if (distance2(q.data(), impl_->points[k]) < r2) out.push_back(impl_->original[k]);
      continue;
    }
    stack[top++] = node.link;
    stack[top++] = id + 1;
  }
  std::sort(out.begin(), out.end());
}

}  // namespace pmorph::internal
