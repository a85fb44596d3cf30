// The bounding-volume tree behind internal::Closest_sample_search.
#include <pmorph/morphology/internal/closest_sample.h>

#include <pmorph/internal/parallel.h>

#include <CGAL/tags.h>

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

// The traversal's form of the tree: each internal node holds the bounds of its two children side by side
// (lane 0 the left child, lane 1 the right one), so that both lower bounds come from one pass of two-lane
// SSE2 arithmetic (lower_bound2_pair). Two cache lines; the children's references are inner-node indices
// or leaf_bit | leaf index.
struct alignas(64) Child_pair {
  float lo[3][2], hi[3][2];
  float c[3][2], n[3][2];
  float a[2], b[2], r[2];
  std::uint32_t child[2];
};
static_assert(sizeof(Child_pair) == 128);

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

inline __m128d load_pair(const float* v) {
  return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(v))));
}
inline __m128d gap_pair(__m128d v, __m128d lo, __m128d hi) {
  return _mm_max_pd(_mm_max_pd(_mm_sub_pd(lo, v), _mm_sub_pd(v, hi)), _mm_setzero_pd());
}

// The squared distance from q (the query minus the origin) to both children of `pair` (lane 0 left, lane
// 1 right), bounded below by the box and by the slab; max instead of branches (the traversal's
// comparisons are unpredictable), and no early return on the box: the pass costs what one scalar box test
// did.
inline __m128d lower_bound2_pair(const Child_pair& pair, const __m128d q[3]) {
  const __m128d g0 = gap_pair(q[0], load_pair(pair.lo[0]), load_pair(pair.hi[0]));
  const __m128d g1 = gap_pair(q[1], load_pair(pair.lo[1]), load_pair(pair.hi[1]));
  const __m128d g2 = gap_pair(q[2], load_pair(pair.lo[2]), load_pair(pair.hi[2]));
  const __m128d factor = _mm_set1_pd(prune_factor);
  const __m128d box =
      _mm_mul_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(g0, g0), _mm_mul_pd(g1, g1)), _mm_mul_pd(g2, g2)), factor);
  const __m128d v0 = _mm_sub_pd(q[0], load_pair(pair.c[0]));
  const __m128d v1 = _mm_sub_pd(q[1], load_pair(pair.c[1]));
  const __m128d v2 = _mm_sub_pd(q[2], load_pair(pair.c[2]));
  const __m128d u = _mm_add_pd(_mm_add_pd(_mm_mul_pd(v0, load_pair(pair.n[0])), _mm_mul_pd(v1, load_pair(pair.n[1]))),
                               _mm_mul_pd(v2, load_pair(pair.n[2])));
  const __m128d g = gap_pair(u, load_pair(pair.a), load_pair(pair.b));
  const __m128d t2 = _mm_sub_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(v0, v0), _mm_mul_pd(v1, v1)), _mm_mul_pd(v2, v2)),
                                _mm_mul_pd(u, u));
  const __m128d h = _mm_max_pd(_mm_sub_pd(_mm_sqrt_pd(_mm_max_pd(t2, _mm_setzero_pd())), load_pair(pair.r)),
                               _mm_setzero_pd());
  const __m128d slab = _mm_mul_pd(_mm_add_pd(_mm_mul_pd(g, g), _mm_mul_pd(h, h)), factor);
  return _mm_max_pd(box, slab);
}

// The running best of a scan: (d2, i) replaces (best2, best) when lexicographically smaller.
inline void take(double d2, std::uint32_t i, double& best2, std::uint32_t& best) {
  if (d2 < best2 || (d2 == best2 && i < best)) best2 = d2, best = i;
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
  std::vector<Child_pair> pairs;  // the internal nodes
  std::uint32_t root = 0;         // reference of the root (a leaf for up to leaf_size samples)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> leaves;  // slots [first, last) of each leaf
  // The bounds are of the points minus `origin` (the box centre: float precision relative to the set's
  // size, not its position), each widened by `slack`, far above the rounding of those subtractions.
  Vector3 origin = Vector3::Zero();
  double slack = 0;

  Impl(const std::vector<Vector3>& input, bool parallel)
      : points(input), original(input.size()), slot_of(input.size()) {
    std::iota(original.begin(), original.end(), 0u);
    Vector3 lo = input[0], hi = lo;
    for (const Vector3& p : input) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    origin = 0.5 * (lo + hi);
    slack = 1e-12 * (origin.cwiseAbs().maxCoeff() + (hi - lo).maxCoeff());
    for (Vector3& p : points) p -= origin;
    const auto n = std::uint32_t(input.size());
    std::vector<Node> nodes(node_count(n));
    leaves.resize(leaf_count(n));
    build(nodes, 0, n, 0, 0, parallel);
    to_pairs(nodes);
    std::vector<Vector3> sorted(points.size());
    for (std::size_t k = 0; k < original.size(); ++k) {
      sorted[k] = input[original[k]];
      slot_of[original[k]] = std::uint32_t(k);
    }
    points.swap(sorted);
    x.resize(points.size()), y.resize(points.size()), z.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) x[k] = points[k][0], y[k] = points[k][1], z[k] = points[k][2];
  }

  // The nodes are in depth-first order (the left child follows its parent) and the leaves left to right:
  // the numbers of nodes and leaves of a subtree depend only on its size, so both subtrees of a split know
  // their places in advance and are built at once, each into its own entries (the same tree whatever the
  // threads).
  static std::uint32_t node_count(std::uint32_t size) {
    return size <= leaf_size ? 1 : 1 + node_count(size / 2) + node_count(size - size / 2);
  }
  static std::uint32_t leaf_count(std::uint32_t size) {
    return size <= leaf_size ? 1 : leaf_count(size / 2) + leaf_count(size - size / 2);
  }

  // Builds the subtree of original[first, last) (a median split of the box's longest side) in node `id`
  // and the following ones, its leaves from `leaf`. `points` is still in input order, minus the origin, here.
  void build(std::vector<Node>& nodes, std::uint32_t first, std::uint32_t last, std::uint32_t id, std::uint32_t leaf,
             bool parallel) {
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
    // The slab from the same arithmetic as lower_bound2_pair on the stored centre and axis.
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
      node.link = leaf_bit | leaf;
      leaves[leaf] = {first, last};
      return;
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
    const std::uint32_t right = id + 1 + node_count(middle - first);
    node.link = right;
    const std::uint32_t right_leaf = leaf + leaf_count(middle - first);
    auto child = [&](std::size_t k) {
      if (k == 0) build(nodes, first, middle, id + 1, leaf, parallel);
      else build(nodes, middle, last, right, right_leaf, parallel);
    };
    // Subtrees below this size are not worth a task.
    constexpr std::uint32_t parallel_size = 1u << 14;
    auto children = [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) child(k);
    };
    if (parallel && last - first > parallel_size) chunked_for<CGAL::Parallel_tag>(2, children, {}, 1);
    else children(0, 2);
  }

  // Moves the bounds of each internal node's children into the node (Child_pair), in preorder: a left
  // child still follows its parent.
  void to_pairs(const std::vector<Node>& nodes) {
    std::vector<std::uint32_t> ref(nodes.size());
    std::uint32_t inner = 0;
    for (std::size_t id = 0; id < nodes.size(); ++id) ref[id] = nodes[id].link & leaf_bit ? nodes[id].link : inner++;
    pairs.resize(inner);
    for (std::size_t id = 0; id < nodes.size(); ++id) {
      if (nodes[id].link & leaf_bit) continue;
      Child_pair& pair = pairs[ref[id]];
      const std::uint32_t children[2] = {std::uint32_t(id + 1), nodes[id].link};
      for (int lane = 0; lane < 2; ++lane) {
        const Node& c = nodes[children[lane]];
        for (int d = 0; d < 3; ++d) {
          pair.lo[d][lane] = c.lo[d], pair.hi[d][lane] = c.hi[d];
          pair.c[d][lane] = c.c[d], pair.n[d][lane] = c.n[d];
        }
        pair.a[lane] = c.a, pair.b[lane] = c.b, pair.r[lane] = c.r;
        pair.child[lane] = ref[children[lane]];
      }
    }
    root = ref[0];
  }

  // The sample of smallest distance (ties: smallest input index) among those at most sqrt(best2) away,
  // starting from the candidate (best2, best).
  void nearest(const Vector3& query, double& best2, std::uint32_t& best) const {
    const double* q = query.data();
    const Vector3 shifted = query - origin;
    const __m128d o[3] = {_mm_set1_pd(shifted[0]), _mm_set1_pd(shifted[1]), _mm_set1_pd(shifted[2])};
    const __m128d qx = _mm_set1_pd(q[0]), qy = _mm_set1_pd(q[1]), qz = _mm_set1_pd(q[2]);
    struct Entry {
      std::uint32_t ref;
      double bound2;
    };
    Entry stack[128];
    int top = 0;
    stack[top++] = {root, 0.0};
    while (top > 0) {
      const Entry e = stack[--top];
      if (e.bound2 > best2) continue;
      if (e.ref & leaf_bit) {
        const auto [first, last] = leaves[e.ref & ~leaf_bit];
        // Distances and their minimum two at a time; most leaves reached hold no closer sample, and only
        // those that do are scanned for the winner (ties by index). minpd returns its second operand
        // when the first is NaN: a NaN distance never becomes the minimum, as it never passes the test below.
        double d2[leaf_size];
        const std::uint32_t count = last - first;
        const double *xs = x.data() + first, *ys = y.data() + first, *zs = z.data() + first;
        __m128d lowest2 = _mm_set1_pd(std::numeric_limits<double>::infinity());
        std::uint32_t k = 0;
        for (; k + 2 <= count; k += 2) {
          const __m128d dx = _mm_sub_pd(qx, _mm_loadu_pd(xs + k));
          const __m128d dy = _mm_sub_pd(qy, _mm_loadu_pd(ys + k));
          const __m128d dz = _mm_sub_pd(qz, _mm_loadu_pd(zs + k));
          const __m128d d = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
          _mm_storeu_pd(d2 + k, d);
          lowest2 = _mm_min_pd(d, lowest2);
        }
        double lowest = _mm_cvtsd_f64(_mm_min_sd(_mm_unpackhi_pd(lowest2, lowest2), lowest2));
        for (; k < count; ++k) {
          const double dx = q[0] - xs[k], dy = q[1] - ys[k], dz = q[2] - zs[k];
          d2[k] = dx * dx + dy * dy + dz * dz;
          if (d2[k] < lowest) lowest = d2[k];
        }
        if (!(lowest <= best2)) continue;
        // The winner is the sample at the minimum of lowest index (the running test of a scan, d < best2
        // or equal with a lower index, keeps the same one): a vectorised search for the equal distances.
        const __m128d target = _mm_set1_pd(lowest);
        for (k = 0; k + 2 <= count; k += 2) {
          const int equal = _mm_movemask_pd(_mm_cmpeq_pd(_mm_loadu_pd(d2 + k), target));
          if (equal & 1) take(lowest, original[first + k], best2, best);
          if (equal & 2) take(lowest, original[first + k + 1], best2, best);
        }
        for (; k < count; ++k)
          if (d2[k] == lowest) take(lowest, original[first + k], best2, best);
        continue;
      }
      const Child_pair& pair = pairs[e.ref];
      alignas(16) double bound[2];
      _mm_store_pd(bound, lower_bound2_pair(pair, o));
      const double bl = bound[0], br = bound[1];
      const std::uint32_t left = pair.child[0], right = pair.child[1];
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

Closest_sample_search::Closest_sample_search(const std::vector<Vector3>& points, bool parallel) {
  if (!points.empty()) impl_ = std::make_shared<const Impl>(points, parallel);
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
  const __m128d radius2 = _mm_set1_pd(r2);
  const __m128d qx = _mm_set1_pd(q[0]), qy = _mm_set1_pd(q[1]), qz = _mm_set1_pd(q[2]);
  const Vector3 shifted = q - impl_->origin;
  const __m128d o[3] = {_mm_set1_pd(shifted[0]), _mm_set1_pd(shifted[1]), _mm_set1_pd(shifted[2])};
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = impl_->root;
  while (top > 0) {
    const std::uint32_t ref = stack[--top];
    if (ref & leaf_bit) {
      // Two distances at a time from the coordinate arrays, summed as distance2() sums them (the same set).
      const auto [first, last] = impl_->leaves[ref & ~leaf_bit];
      const double *xs = impl_->x.data(), *ys = impl_->y.data(), *zs = impl_->z.data();
      std::uint32_t k = first;
      for (; k + 2 <= last; k += 2) {
        const __m128d dx = _mm_sub_pd(qx, _mm_loadu_pd(xs + k));
        const __m128d dy = _mm_sub_pd(qy, _mm_loadu_pd(ys + k));
        const __m128d dz = _mm_sub_pd(qz, _mm_loadu_pd(zs + k));
        const __m128d d = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
        const int inside = _mm_movemask_pd(_mm_cmplt_pd(d, radius2));
        if (inside & 1) out.push_back(impl_->original[k]);
        if (inside & 2) out.push_back(impl_->original[k + 1]);
      }
      for (; k < last; ++k)
        if (distance2(q.data(), impl_->points[k]) < r2) out.push_back(impl_->original[k]);
      continue;
    }
    const Child_pair& pair = impl_->pairs[ref];
    alignas(16) double bound[2];
    _mm_store_pd(bound, lower_bound2_pair(pair, o));
    if (bound[1] <= r2) stack[top++] = pair.child[1];
    if (bound[0] <= r2) stack[top++] = pair.child[0];
  }
  std::sort(out.begin(), out.end());
}

}  // namespace pmorph::internal
