// The morphological sampler Σ (Point Morphology, Sec. 3.5). See include/pmorph/sampling/morphological_sampler.h.
#include <pmorph/sampling/morphological_sampler.h>

#include <pmorph/error.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/parallel.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_sort.h>
#endif

namespace pmorph {

double morphological_spacing(double pss_support, double element_min_feature_size) {
  if (!(pss_support > 0) || !std::isfinite(pss_support))
    throw Parameter_error("morphological_spacing: pss_support must be positive and finite");
  if (!(element_min_feature_size > 0) || !std::isfinite(element_min_feature_size))
    throw Parameter_error("morphological_spacing: element_min_feature_size must be positive and finite");
  return 0.5 * std::min(pss_support, element_min_feature_size);
}

namespace internal {
namespace {

// Below this share of the normal energy along the middle direction the normals do not spread enough for a
// visible crease (a plane, or a face sample whose vicinity barely reaches the neighbouring face); above it
// along the weakest direction too, the vicinity holds a corner. For a crease whose normals differ by φ, with
// a share f of the vicinity on one side, that energy is about f (1 - f) sin²φ: 0.03 keeps 90° creases from
// f = 3 %, 30° creases from f = 14 %, and loses creases below about 20°.
constexpr double opening_share = 0.03;
// Planes of a sharp feature meet on their line (a corner's at their point): the RMS distance of the vicinity's tangent planes to
// the QEM minimiser must stay below this fraction of σ_p, or the vicinity is curved, not creased.
constexpr double sharp_residual = 0.1;
// A sharp feature's normals form tight groups, one per face: normals are grouped greedily within this angle
// of a group's first member; groups holding less than `minor_group` of the vicinity are ignored as strays.
const double group_cos = std::cos(20.0 * 3.14159265358979323846 / 180.0);
constexpr double minor_group = 0.02;
// Pooled RMS spread of the normals about their group means, relative to the smallest distance between two
// group means: a rounded edge (a cylinder, or a cylinder meeting a plane) spreads its normals continuously
// and stays above it; a crease, even with noisy normals, stays far below.
constexpr double group_tightness = 0.1;
constexpr int max_groups = 8;
// The m(π) tie-break of the elimination is evaluated on this many nearest dense neighbours.
constexpr std::size_t importance_neighbors = 8;
// Candidates of the blue-noise stage per σ_p² of surface. Sample elimination needs a candidate set a few times
// denser than its output (Yuksel 2015 uses 5x); the output has about 1.2-1.5 samples per σ_p², so ten is
// plenty, and a denser input only costs time (elimination work grows with the square of the density).
// Denser parts of the input are thinned at random (seeded) to that density; sparser ones are kept whole.
constexpr double candidate_density = 10.0;
// Relaxation of Π_2D* after the elimination: rounds of moves, a move only when it gains this factor on the
// squared distance to the nearest other sample.
constexpr int relax_rounds = 4;
constexpr double relax_gain = 1.02;
// Continuous relaxation after the discrete rounds: Jacobi rounds of tangent-plane repulsion between samples
// closer than `repulsion_reach` in 6D (about the mean spacing a blue-noise set at radius 1 reaches), each step
// at most `repulsion_step` (6D units, i.e. σ_p) and a sample never farther than `repulsion_drift` from the
// candidate it started from (so that the cells of 2 σ_p keep holding every pair closer than 1); two series
// of rounds, each followed by a fill pass.
constexpr int repulsion_series = 2;
constexpr int repulsion_rounds = 8;
constexpr double repulsion_reach = 1.6;
constexpr double repulsion_step = 0.15;
constexpr double repulsion_drift = 0.5;
// The local quadric a moved sample is put back on: fitted over candidates within this distance (units of σ_p),
// trusted up to this RMS residual (units of σ_p).
constexpr double fit_reach = 1.2;
constexpr double fit_residual = 0.06;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

template <typename Body>
bool run_loop(bool parallel, std::size_t n, Body&& body, const Progress_callback& callback,
              std::size_t chunk = 256) {
#ifdef CGAL_LINKED_WITH_TBB
  if (parallel) return chunked_for<CGAL::Parallel_tag>(n, std::forward<Body>(body), callback, chunk);
#endif
  (void)parallel;
  return chunked_for<CGAL::Sequential_tag>(n, std::forward<Body>(body), callback, chunk);
}

// Maps a sub-stage's progress [0, 1] onto [begin, end] of the whole run.
Progress_callback stage(const Progress_callback& callback, double begin, double end) {
  if (!callback) return {};
  return [&callback, begin, end](double f) { return callback(begin + (end - begin) * f); };
}

enum class Feature_kind : std::uint8_t { none, line, corner };

struct Local_analysis {
  Feature_kind kind = Feature_kind::none;
  Vector3 point = Vector3::Zero();      // p_qem (on the line closest to the sample, or the corner)
  Vector3 direction = Vector3::Zero();  // d_qem, the weakest singular direction (lines only)
  double residual = 0;                  // RMS distance of the vicinity's tangent planes to p_qem
  double importance = 0;                // m(π) of Eq. 19 against the nearest dense neighbours
  bool candidate = false;               // kept in the candidate set of the blue-noise stage
};

// Greedy grouping of unit normals (see group_cos); returns whether they form at least `min_groups` tight
// significant groups, and how many significant groups there are in `significant`.
bool tight_normal_groups(const std::vector<Vector3>& normals, const std::vector<std::size_t>& members,
                         int& significant) {
  std::array<Vector3, max_groups> leader, sum;
  std::array<double, max_groups> count{};
  int groups = 0;
  for (std::size_t j : members) {
    const Vector3& n = normals[j];
    int best = -1;
    double best_cos = group_cos;
    for (int g = 0; g < groups; ++g) {
      double c = n.dot(leader[g]);
      if (c >= best_cos) best_cos = c, best = g;
    }
    if (best < 0) {
      if (groups == max_groups) return false;  // normals spread continuously: curved, not creased
      best = groups++;
      leader[best] = n;
      sum[best].setZero();
    }
    sum[best] += n;
    count[best] += 1;
  }
  const auto total = double(members.size());
  double spread = 0;  // Σ |n - mean|² = count (1 - |mean|²) for unit normals
  std::array<Vector3, max_groups> mean;
  int kept = 0;
  for (int g = 0; g < groups; ++g) {
    Vector3 m = sum[g] / count[g];
    spread += count[g] * std::max(0.0, 1.0 - m.squaredNorm());
    if (count[g] >= minor_group * total) mean[kept++] = m.normalized();
  }
  significant = kept;
  if (kept < 2) return false;
  double min_separation = std::numeric_limits<double>::infinity();
  for (int a = 0; a < kept; ++a)
    for (int b = a + 1; b < kept; ++b) min_separation = std::min(min_separation, (mean[a] - mean[b]).norm());
  return std::sqrt(spread / total) <= group_tightness * min_separation;
}

double squared_distance_6d(const Vector3& pa, const Vector3& ca, const Vector3& pb, const Vector3& cb) {
  return (pa - pb).squaredNorm() + (ca - cb).squaredNorm();
}

// m(π) of Eq. 19, read as in Öztireli et al. 2010 with the 6D distance (PAPER-NOTES.md): one minus the
// projection of k(π, ·) onto the span of the neighbours' kernels, k(u, v) = exp(-d6(u, v)²). Folding the
// morphological weights w_ij into the kernel keeps the quadratic form a projection, so m lies in [0, 1].
double importance(std::size_t i, const std::vector<std::size_t>& nbrs, const std::vector<Vector3>& P,
                  const std::vector<Vector3>& C) {
  const auto n = Eigen::Index(nbrs.size());
  if (n == 0) return 1.0;
  Eigen::MatrixXd K(n, n);
  Eigen::VectorXd k(n);
  for (Eigen::Index a = 0; a < n; ++a) {
    k[a] = std::exp(-squared_distance_6d(P[i], C[i], P[nbrs[a]], C[nbrs[a]]));
    K(a, a) = 1.0 + 1e-9;  // tiny ridge: dense neighbours are nearly collinear in kernel space
    for (Eigen::Index b = a + 1; b < n; ++b)
      K(a, b) = K(b, a) = std::exp(-squared_distance_6d(P[nbrs[a]], C[nbrs[a]], P[nbrs[b]], C[nbrs[b]]));
  }
  const double projection = k.dot(K.ldlt().solve(k));
  return std::clamp(1.0 - projection, 0.0, 1.0);
}

// QEM of the vicinity (Garland & Heckbert 1997, Kobbelt et al. 2001) and the feature test of Sec. 3.5.
// The paper compares "the smallest singular value and the two others": we read it as λ2 / λ3 > threshold
// with λ1 ≥ λ2 ≥ λ3 the eigenvalues of A = Σ n nᵀ (its singular values, A being symmetric positive
// semi-definite), since λ1 / λ3 ≥ λ2 / λ3 makes the second ratio the binding one. Alone, that ratio also
// fires on every developable patch (a cylinder has λ3 = 0), which a dilation by a ball produces everywhere
// along rounded edges; so a line also needs visibly spread normals (opening_share), planes that meet on the
// line (sharp_residual) and normals in two tight groups (tight_normal_groups). A corner is where all three
// eigenvalues are large: its planes meet at one point, p_qem = A⁻¹ b.
Local_analysis analyse(std::size_t i, const Neighbor_search& search, const Morphological_samples& dense,
                       const Morphological_sampler_options& o, std::vector<std::size_t>& nbrs) {
  Local_analysis out;
  const std::vector<Vector3>& points = dense.cloud.points;
  const std::vector<Vector3>& normals = dense.cloud.normals;
  // Frame centred on the sample: E(x) = xᵀ A x - 2 bᵀ x + e, x relative to p_i.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vector3 b = Vector3::Zero();
  double e = 0;
  std::size_t count = 0;
  const Vector3 p = points[i];
  search.for_each_in_ball(p, o.feature_radius, [&](std::size_t j, double) {
    const Vector3& n = normals[j];
    const double offset = n.dot(points[j] - p);
    A.noalias() += n * n.transpose();
    b += offset * n;
    e += offset * offset;
    ++count;
  });
  if (count < 6) return out;
  const auto w = double(count);
  A /= w;
  b /= w;
  e /= w;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  const Vector3& lambda = eig.eigenvalues();  // ascending; they sum to 1 (unit normals)
  const Eigen::Matrix3d& V = eig.eigenvectors();
  if (lambda[1] < opening_share) return out;
  Feature_kind kind;
  int rank;
  if (lambda[0] >= opening_share) {
    kind = Feature_kind::corner;
    rank = 3;
  } else if (lambda[1] > o.feature_threshold * std::max(lambda[0], 0.0)) {
    kind = Feature_kind::line;
    rank = 2;
  } else {
    return out;  // between a line and a corner: the corner's own samples and its line extensions cover it
  }
  Vector3 x = Vector3::Zero();  // the minimiser closest to the sample: pseudo-inverse of rank `rank`
  for (int k = 3 - rank; k < 3; ++k) x += (V.col(k).dot(b) / lambda[k]) * V.col(k);
  const double residual = std::sqrt(std::max(0.0, x.dot(A * x) - 2 * b.dot(x) + e));
  if (residual > sharp_residual * o.spacing || x.norm() > o.feature_radius) return out;
  int groups = 0;
  nbrs.clear();
  search.in_ball(p, o.feature_radius, nbrs);
  if (!tight_normal_groups(normals, nbrs, groups)) return out;
  if ((kind == Feature_kind::line && groups != 2) || (kind == Feature_kind::corner && groups < 3)) return out;
  out.kind = kind;
  out.point = points[i] + x;
  out.direction = V.col(0);
  out.residual = residual;
  return out;
}

// A hash grid over a growing set of 3D points, for the (small, sequential) feature sampling.
class Point_hash_grid {
 public:
  explicit Point_hash_grid(double cell) : cell_(cell) {}
  void insert(const Vector3& p, std::uint32_t id) { cells_[key(cell_of(p))].push_back({p, id}); }
  template <typename F>
  void for_each_near(const Vector3& p, F&& f) const {  // every point within one cell size of p, and more
    const std::array<std::int64_t, 3> c = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (const auto& entry : it->second) f(entry.first, entry.second);
        }
  }

 private:
  std::array<std::int64_t, 3> cell_of(const Vector3& p) const {
    return {std::int64_t(std::floor(p.x() / cell_)), std::int64_t(std::floor(p.y() / cell_)),
            std::int64_t(std::floor(p.z() / cell_))};
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    return splitmix64(std::uint64_t(c[0]) * 0x9E3779B1ull ^ std::uint64_t(c[1]) * 0x85EBCA77ull ^
                      std::uint64_t(c[2]) * 0xC2B2AE3Dull);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::pair<Vector3, std::uint32_t>>> cells_;
};

struct Feature_sample {
  Vector3 point;
  std::size_t source;  // the dense sample it was projected from: its normal and centroid are kept
};

// Π_1D*: corners first (the lowest residual wins where several samples found the same corner), then a
// Poisson-disk sampling at σ_p of the points projected onto their lines, in seeded random order. A line
// vicinity that reaches a corner's third face is neither a line nor a corner, so the last stretch of each
// crease before a corner (about the QEM radius long) has no projected points of its own: each line point
// near a corner whose line runs through that corner extends its crease to the corner with extra candidates.
std::vector<Feature_sample> sample_features(const std::vector<Local_analysis>& analysis,
                                            const Morphological_sampler_options& o, std::size_t& corners) {
  const double h = o.spacing;
  std::vector<std::size_t> corner_candidates, line_candidates;
  for (std::size_t i = 0; i < analysis.size(); ++i) {
    if (analysis[i].kind == Feature_kind::corner) corner_candidates.push_back(i);
    if (analysis[i].kind == Feature_kind::line) line_candidates.push_back(i);
  }
  std::sort(corner_candidates.begin(), corner_candidates.end(), [&](std::size_t a, std::size_t b) {
    return analysis[a].residual != analysis[b].residual ? analysis[a].residual < analysis[b].residual : a < b;
  });
  std::vector<Feature_sample> out;
  Point_hash_grid accepted(h);
  auto free_at = [&](const Vector3& p) {
    bool free = true;
    accepted.for_each_near(p, [&](const Vector3& q, std::uint32_t) { free = free && (q - p).squaredNorm() >= h * h; });
    return free;
  };
  for (std::size_t i : corner_candidates)
    if (free_at(analysis[i].point)) {
      accepted.insert(analysis[i].point, std::uint32_t(out.size()));
      out.push_back({analysis[i].point, i});
    }
  corners = out.size();

  std::vector<Feature_sample> candidates;
  candidates.reserve(line_candidates.size());
  for (std::size_t i : line_candidates) candidates.push_back({analysis[i].point, i});
  if (corners > 0) {
    const double reach = o.feature_radius + h;
    Point_hash_grid corner_grid(reach);
    for (std::size_t c = 0; c < corners; ++c) corner_grid.insert(out[c].point, std::uint32_t(c));
    const double step = 0.25 * h;
    for (std::size_t i : line_candidates) {
      const Vector3& q = analysis[i].point;
      const Vector3& d = analysis[i].direction;
      corner_grid.for_each_near(q, [&](const Vector3& c, std::uint32_t) {
        const Vector3 qc = c - q;
        const double length = qc.norm();
        if (length > reach || (qc - qc.dot(d) * d).norm() > 0.25 * h) return;
        const int pieces = int(std::ceil(length / step));
        for (int k = 1; k < pieces; ++k) candidates.push_back({q + (double(k) / pieces) * qc, i});
      });
    }
  }
  std::vector<std::pair<std::uint64_t, std::size_t>> order(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k)
    order[k] = {splitmix64(o.random_seed ^ splitmix64(0x1D00000000ull + k)), k};
  std::sort(order.begin(), order.end());
  for (const auto& entry : order) {
    const Feature_sample& f = candidates[entry.second];
    if (free_at(f.point)) {
      accepted.insert(f.point, std::uint32_t(out.size()));
      out.push_back(f);
    }
  }
  return out;
}

// The cell grid of the 2D stage. Cells are 2 σ_p wide: every pair of samples within the weights' support
// (6D distance < 2, hence 3D distance < 2 σ_p) lies in adjacent cells. Blocks of 4³ cells are processed in
// eight phases by the parity of their coordinates, so that blocks of one phase are at least a block apart,
// never interact, and can run concurrently: the result depends on the seed only, not on the thread count.
struct Cell_grid {
  static constexpr int bits = 21;
  Vector3 origin;
  double cell = 0;
  std::vector<std::size_t> order;            // dense samples sorted by (cell key, random key)
  std::vector<std::uint64_t> cell_key;       // per cell
  std::vector<std::size_t> cell_begin;       // per cell + 1, into `order`; extra cells (features only) are empty
  std::vector<std::array<std::int32_t, 27>> cell_neighbors;  // ids of the 27 cells around (self included), -1 absent
  std::vector<std::uint32_t> cell_block;     // block id per cell
  std::vector<std::vector<std::uint32_t>> block_cells;
  std::vector<std::uint8_t> block_phase;
  std::unordered_map<std::uint64_t, std::uint32_t> cell_of_key;

  std::array<std::int64_t, 3> coords(const Vector3& p) const {
    const Vector3 r = (p - origin) / cell;
    return {std::int64_t(std::floor(r.x())), std::int64_t(std::floor(r.y())), std::int64_t(std::floor(r.z()))};
  }
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(x) << (2 * bits)) | (std::uint64_t(y) << bits) | std::uint64_t(z);
  }
  std::uint64_t key(const Vector3& p) const {
    const auto c = coords(p);
    return pack(c[0], c[1], c[2]);
  }
};

Cell_grid build_grid(const std::vector<Vector3>& points, const std::vector<Vector3>& extra,
                     const Morphological_sampler_options& o, bool parallel) {
  Cell_grid g;
  g.cell = 2 * o.spacing;
  Vector3 lo = points[0], hi = points[0];
  for (const Vector3& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // Feature samples lie within the QEM radius of a dense sample: a margin of two cells keeps them inside.
  const double margin = 2 * g.cell + o.feature_radius;
  g.origin = lo - Vector3::Constant(margin);
  const Vector3 extent = (hi - lo + Vector3::Constant(2 * margin)) / g.cell;
  if (extent.maxCoeff() >= double((1 << Cell_grid::bits) - 2))
    throw Parameter_error("morphological_sample: spacing is too small for the extent of the input (more than "
                          "2 million cells along one axis)");
  const std::size_t n = points.size();
  std::vector<std::pair<std::uint64_t, std::uint64_t>> keyed(n);  // (cell key, random key) per dense sample
  run_loop(parallel, n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) keyed[i] = {g.key(points[i]), splitmix64(o.random_seed ^ splitmix64(i))};
  }, {});
  g.order.resize(n);
  for (std::size_t i = 0; i < n; ++i) g.order[i] = i;
  // (cell key, random key, index) is a strict total order, so any sort gives the same permutation.
  auto less = [&](std::size_t a, std::size_t b) {
    if (keyed[a] != keyed[b]) return keyed[a] < keyed[b];
    return a < b;
  };
#if defined(CGAL_LINKED_WITH_TBB) && !defined(PMORPH_TSAN_THREADS)  // TSan builds: see internal/parallel.h
  if (parallel) tbb::parallel_sort(g.order.begin(), g.order.end(), less);
  else
#endif
    std::sort(g.order.begin(), g.order.end(), less);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t key = keyed[g.order[k]].first;
    if (k == 0 || key != g.cell_key.back()) {
      g.cell_of_key.emplace(key, std::uint32_t(g.cell_key.size()));
      g.cell_key.push_back(key);
      g.cell_begin.push_back(k);
    }
  }
  for (const Vector3& p : extra) {
    const std::uint64_t key = g.key(p);
    if (g.cell_of_key.emplace(key, std::uint32_t(g.cell_key.size())).second) {
      g.cell_key.push_back(key);
      g.cell_begin.push_back(n);
    }
  }
  g.cell_begin.push_back(n);
  const std::size_t cells = g.cell_key.size();
  const std::uint64_t mask = (std::uint64_t(1) << Cell_grid::bits) - 1;
  g.cell_neighbors.resize(cells);
  g.cell_block.resize(cells);
  std::unordered_map<std::uint64_t, std::uint32_t> block_of_key;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint64_t k = g.cell_key[c];
    const auto x = std::int64_t((k >> (2 * Cell_grid::bits)) & mask);
    const auto y = std::int64_t((k >> Cell_grid::bits) & mask);
    const auto z = std::int64_t(k & mask);
    int slot = 0;
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = g.cell_of_key.find(Cell_grid::pack(x + dx, y + dy, z + dz));
          g.cell_neighbors[c][slot++] = it == g.cell_of_key.end() ? -1 : std::int32_t(it->second);
        }
    const std::uint64_t block_key = Cell_grid::pack(x >> 2, y >> 2, z >> 2);
    auto inserted = block_of_key.emplace(block_key, std::uint32_t(g.block_cells.size()));
    if (inserted.second) {
      g.block_cells.emplace_back();
      g.block_phase.push_back(std::uint8_t(((x >> 2) & 1) | (((y >> 2) & 1) << 1) | (((z >> 2) & 1) << 2)));
    }
    g.cell_block[c] = inserted.first->second;
    g.block_cells[inserted.first->second].push_back(std::uint32_t(c));
  }
  return g;
}

enum Status : std::uint8_t { live = 0, selected = 1, eliminated = 2 };

// Π_2D*: weighted sample elimination (Yuksel 2015) in the 6D metric of Eq. 17-18, instead of the paper's
// randomized linear scan with local gradient ascent of Σ m(π) (Öztireli et al. 2010). Both aim at a
// blue-noise set in the 6D metric; elimination gets there in one pass without a linear solve per candidate
// and gives a better minimum distance than a scan. Each block removes, while any of its samples has another
// (or a fixed sample: Π_1D*, earlier blocks) within 6D distance 1, the sample of highest weight
// Σ (1 - d/2)^8 over its neighbours within 2. Ties (regular dense grids) go to the lower m(π) of Eq. 19,
// then the seeded random key. A fill pass then re-admits, in the same seeded order, every eliminated sample
// that ended up farther than 1 from all kept ones, so the result is a maximal Poisson-disk set at radius σ_p.
class Blue_noise_2d {
 public:
  // Works on slots (positions in grid.order), so that a cell's samples are contiguous in memory: blocks
  // running concurrently then write to disjoint stretches of the state arrays.
  Blue_noise_2d(const Cell_grid& grid, const std::vector<Vector3>& P, const std::vector<Vector3>& C,
                const std::vector<Vector3>& normals, const std::vector<double>& importance,
                const std::vector<Vector3>& fixed_points, const std::vector<Vector3>& fixed_P,
                const std::vector<Vector3>& fixed_C, std::uint64_t seed)
      : g_(grid), fixed_P_(fixed_P), fixed_C_(fixed_C), status_(grid.order.size(), live),
        moved_(grid.order.size(), 0), local_(grid.order.size(), 0), fixed_in_cell_(grid.cell_key.size()),
        kept_in_cell_(grid.cell_key.size()) {
    const std::size_t n = g_.order.size();
    P_.resize(n), C_.resize(n), N_.resize(n), importance_.resize(n), key_.resize(n), cell_of_slot_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = g_.order[k];
      P_[k] = P[i], C_[k] = C[i], N_[k] = normals[i], importance_[k] = importance[i];
      key_[k] = splitmix64(seed ^ splitmix64(i));
    }
    for (std::size_t c = 0; c + 1 < g_.cell_begin.size(); ++c)
      for (std::size_t k = g_.cell_begin[c]; k < g_.cell_begin[c + 1]; ++k) cell_of_slot_[k] = std::uint32_t(c);
    for (std::size_t f = 0; f < fixed_P_.size(); ++f)
      fixed_in_cell_[g_.cell_of_key.at(g_.key(fixed_points[f]))].push_back(std::uint32_t(f));
    P0_ = P_, C0_ = C_;
    fit_of_slot_.assign(n, none);
    fit_fresh_.assign(n, 0);
  }

  bool run(bool parallel, const Progress_callback& callback) {
    std::array<std::vector<std::uint32_t>, 8> phases;
    for (std::size_t b = 0; b < g_.block_cells.size(); ++b) phases[g_.block_phase[b]].push_back(std::uint32_t(b));
    // Elimination, fill, then relaxation rounds each followed by a fill; elimination takes most of the time.
    // Progress: these discrete passes up to 0.85, the continuous relaxation after them.
    const Progress_callback discrete = stage(callback, 0.0, 0.85);
    constexpr int passes = 2 + 2 * relax_rounds;
    for (int pass = 0; pass < passes; ++pass) {
      std::atomic<bool> relaxed{false};
      for (int ph = 0; ph < 8; ++ph) {
        const double begin = pass == 0 ? 0.8 * ph / 8 : 0.8 + 0.2 * (pass - 1 + double(ph) / 8) / (passes - 1);
        const double end = begin + (pass == 0 ? 0.8 : 0.2 / (passes - 1)) / 8;
        const std::vector<std::uint32_t>& blocks = phases[ph];
        bool ok = run_loop(parallel, blocks.size(), [&](std::size_t b, std::size_t e) {
          for (std::size_t k = b; k < e; ++k) {
            if (pass == 0) eliminate(blocks[k]);
            else if (pass % 2 == 1) fill(blocks[k]);
            else if (relax(blocks[k])) relaxed.store(true, std::memory_order_relaxed);
          }
        }, stage(discrete, begin, end), 1);
        if (!ok) return false;
      }
      // A relaxation pass that moves no sample leaves the state of the fill before it, where another fill
      // admits nothing and another relaxation moves nothing: the remaining passes would repeat it.
      if (pass >= 2 && pass % 2 == 0 && !relaxed) break;
    }
    for (int series = 0; series < repulsion_series; ++series) {
      bool series_moved = false;
      // A round that moves no sample leaves the state as it found it, so the rest of the series would
      // repeat it: skipped. (In the goal-size closing no local fit is trusted, and no sample ever moves.)
      for (int round = 0; round < repulsion_rounds; ++round) {
        const double done = double(series * repulsion_rounds + round) / (repulsion_series * repulsion_rounds);
        bool moved_any = false;
        if ((callback && !callback(0.85 + 0.15 * done)) || !repulse(parallel, moved_any)) return false;
        if (!moved_any) break;
        series_moved = true;
      }
      // Nothing moved since the last fill: this fill and every later series would repeat it.
      if (!series_moved) break;
      for (int ph = 0; ph < 8; ++ph) {
        const std::vector<std::uint32_t>& blocks = phases[ph];
        if (!run_loop(parallel, blocks.size(), [&](std::size_t b, std::size_t e) {
              for (std::size_t k = b; k < e; ++k) fill(blocks[k]);
            }, {}, 1))
          return false;
      }
    }
    return true;
  }

  // Kept slots in a deterministic order: cells in key order, random order inside.
  std::vector<std::size_t> kept() const {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < g_.order.size(); ++k)
      if (status_[k] == selected) out.push_back(k);
    return out;
  }
  std::size_t candidate(std::size_t slot) const { return g_.order[slot]; }
  // Whether the relaxation moved the slot off its candidate; if so, its scaled position, centre and normal.
  bool moved(std::size_t slot) const { return moved_[slot] != 0; }
  const Vector3& position(std::size_t slot) const { return P_[slot]; }
  const Vector3& centroid(std::size_t slot) const { return C_[slot]; }
  const Vector3& normal(std::size_t slot) const { return N_[slot]; }

 private:
  // Calls f(d6²) for every fixed or already kept sample in the cells around cell c; f returns false to stop.
  template <typename F>
  void for_each_kept_near(std::uint32_t c, const Vector3& p, const Vector3& cc, F&& f) const {
    for (std::int32_t nc : g_.cell_neighbors[c]) {
      if (nc < 0) continue;
      for (std::uint32_t fi : fixed_in_cell_[nc])
        if (!f(squared_distance_6d(p, cc, fixed_P_[fi], fixed_C_[fi]))) return;
      for (std::uint32_t k : kept_in_cell_[nc])
        if (!f(squared_distance_6d(p, cc, P_[k], C_[k]))) return;
    }
  }

  // Smallest d6² from slot k's position to the fixed and kept samples near it other than slot `skip`
  // (capped at 4: farther ones are not looked at); stops early once at or below `floor`.
  double nearest_kept(std::size_t k, std::size_t skip, double floor) const {
    double best = 4.0;
    const std::uint32_t c = cell_of_slot_[k];
    for (std::int32_t nc : g_.cell_neighbors[c]) {
      if (nc < 0) continue;
      for (std::uint32_t fi : fixed_in_cell_[nc])
        best = std::min(best, squared_distance_6d(P_[k], C_[k], fixed_P_[fi], fixed_C_[fi]));
      for (std::uint32_t j : kept_in_cell_[nc])
        if (j != skip) best = std::min(best, squared_distance_6d(P_[k], C_[k], P_[j], C_[j]));
      if (best <= floor) return best;
    }
    return best;
  }

  bool conflicts_with_kept(std::size_t k) const {
    bool conflict = false;
    for_each_kept_near(cell_of_slot_[k], P_[k], C_[k], [&](double d2) { return !(conflict = d2 < 1.0); });
    return conflict;
  }

  // Yuksel 2015's elimination weight (1 - d / 2)^8 (his alpha = 8), d the 6D distance in units of σ_p.
  static double weight(double d2) {
    const double x = 1.0 - 0.5 * std::sqrt(d2), x2 = x * x, x4 = x2 * x2;
    return x4 * x4;
  }

  void eliminate(std::uint32_t block) {
    std::vector<std::size_t> members;  // slots
    for (std::uint32_t c : g_.block_cells[block])
      for (std::size_t k = g_.cell_begin[c]; k < g_.cell_begin[c + 1]; ++k) {
        if (conflicts_with_kept(k)) status_[k] = eliminated;
        else members.push_back(k);
      }
    const std::size_t n = members.size();
    for (std::size_t a = 0; a < n; ++a) local_[members[a]] = std::uint32_t(a);
    std::vector<double> w(n, 0.0);
    std::vector<std::uint32_t> conflicts(n, 0);
    struct Neighbor { std::uint32_t local; float weight; bool conflict; };
    std::vector<std::size_t> first(n + 1, 0);
    std::vector<Neighbor> nbrs;
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t k = members[a];
      const std::uint32_t c = cell_of_slot_[k];
      const Vector3 p = P_[k], cc = C_[k];
      for_each_kept_near(c, p, cc, [&](double d2) {
        if (d2 < 4.0) w[a] += weight(d2);
        return true;
      });
      for (std::int32_t nc : g_.cell_neighbors[c]) {
        if (nc < 0 || g_.cell_block[nc] != block) continue;
        for (std::size_t j = g_.cell_begin[nc]; j < g_.cell_begin[nc + 1]; ++j) {
          const double d2 = squared_distance_6d(p, cc, P_[j], C_[j]);
          if (d2 >= 4.0 || j == k || status_[j] != live) continue;
          const double wt = weight(d2);
          nbrs.push_back({local_[j], float(wt), d2 < 1.0});
          w[a] += wt;
          if (d2 < 1.0) ++conflicts[a];
        }
      }
      first[a + 1] = nbrs.size();
    }
    struct Entry {
      double w, m;
      std::uint64_t key;
      std::uint32_t local;
      bool operator<(const Entry& o) const {  // max-heap: highest weight, then lowest importance, then key
        if (w != o.w) return w < o.w;
        if (m != o.m) return m > o.m;
        return key < o.key;
      }
    };
    std::vector<Entry> heap;
    auto push = [&](std::size_t a) {
      heap.push_back({w[a], importance_[members[a]], key_[members[a]], std::uint32_t(a)});
      std::push_heap(heap.begin(), heap.end());
    };
    for (std::size_t a = 0; a < n; ++a)
      if (conflicts[a] > 0) heap.push_back({w[a], importance_[members[a]], key_[members[a]], std::uint32_t(a)});
    std::make_heap(heap.begin(), heap.end());
    // Weights only decrease, so an entry whose weight is out of date sits too high: it is re-queued with its
    // current weight when it surfaces, instead of on every update.
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end());
      const Entry top = heap.back();
      heap.pop_back();
      const std::size_t a = top.local;
      if (status_[members[a]] != live || conflicts[a] == 0) continue;
      if (top.w != w[a]) {
        push(a);
        continue;
      }
      status_[members[a]] = eliminated;
      for (std::size_t k = first[a]; k < first[a + 1]; ++k) {
        const Neighbor& nb = nbrs[k];
        w[nb.local] -= nb.weight;
        if (nb.conflict) --conflicts[nb.local];
      }
    }
    for (std::size_t k : members)
      if (status_[k] == live) {
        status_[k] = selected;
        kept_in_cell_[cell_of_slot_[k]].push_back(std::uint32_t(k));
      }
  }

  // A discrete farthest-point optimisation (Schlömer et al. 2011) over the candidates: each kept sample of
  // the block moves to the candidate within 6D distance 1 of it (same block, so only this block's cells
  // change) that lies farthest from all other kept and fixed samples, if that is farther than where it is.
  // A maximal Poisson-disk set has holes up to its radius wide next to pairs at the radius itself; moving
  // samples into them evens the spacing (every move keeps the set's minimum distance >= 1), and the fill
  // pass after it re-admits candidates in the holes the moves leave. Returns whether a sample moved.
  bool relax(std::uint32_t block) {
    bool moved = false;
    for (std::uint32_t c : g_.block_cells[block]) {
      const std::vector<std::uint32_t> members = kept_in_cell_[c];  // copy: moves edit the lists
      for (std::uint32_t k : members) {
        const double here = nearest_kept(k, k, 0.0);
        double best = here;
        std::size_t target = k;
        for (std::int32_t nc : g_.cell_neighbors[c]) {
          if (nc < 0 || g_.cell_block[nc] != block) continue;
          for (std::size_t j = g_.cell_begin[nc]; j < g_.cell_begin[nc + 1]; ++j) {
            if (status_[j] != eliminated || squared_distance_6d(P_[k], C_[k], P_[j], C_[j]) >= 1.0) continue;
            const double there = nearest_kept(j, k, best);
            if (there > best) best = there, target = j;
          }
        }
        if (target == k || best < here * relax_gain) continue;
        status_[k] = eliminated;
        status_[target] = selected;
        std::vector<std::uint32_t>& from = kept_in_cell_[c];
        from.erase(std::find(from.begin(), from.end(), k));
        kept_in_cell_[cell_of_slot_[target]].push_back(std::uint32_t(target));
        moved = true;
      }
    }
    return moved;
  }

  // The point of the surface for a moved position p of slot k. The candidate q nearest to (p, C_k) in 6D (so
  // on k's own sheet) gives a frame (its tangent plane); over the candidates within `fit_reach` of q in space
  // and 2 in 6D (the same sheet: two sides of a thin sheet are farther apart), least squares fit a height
  // z(u, v) = a + b u + c v + d u² + e uv + f v² above that plane (an MLS-style local quadric: the error of
  // the projection is of third order in the distance, and the fit averages the candidates' own noise) and
  // the centre as an affine function of (u, v). p lands on the
  // quadric above its (u, v), with the quadric's normal and the fitted centre. Where the fit leaves an RMS
  // residual above `fit_residual` (a crease or a corner in reach, or noise) the sample does not move: false.
  // The cells around k's cell hold q and its neighbours: k never drifts more than `repulsion_drift` from
  // its own candidate. The fit depends on q and q's normal only: it is made once (local_fit) and kept until q
  // itself moves (about 1.2 M fits per Σ at the goal size were 74 k distinct ones).
  std::size_t nearest_candidate(std::size_t k, const Vector3& p) const {
    std::size_t q = k;
    double best = std::numeric_limits<double>::infinity();
    for (std::int32_t nc : g_.cell_neighbors[cell_of_slot_[k]]) {
      if (nc < 0) continue;
      for (std::size_t j = g_.cell_begin[nc]; j < g_.cell_begin[nc + 1]; ++j) {
        const double d2 = squared_distance_6d(p, C_[k], P0_[j], C0_[j]);
        if (d2 < best) best = d2, q = j;
      }
    }
    return q;
  }

  struct Local_fit {
    Vector3 t1, t2;
    Eigen::Matrix<double, 6, 1> height;  // z(u, v) coefficients
    Eigen::Matrix3d center;              // centre offset = centerᵀ (1, u, v)
    bool valid = false;
  };

  Local_fit local_fit(std::size_t q) const {
    Local_fit fit;
    const Vector3& n = N_[q];
    fit.t1 = n.unitOrthogonal(), fit.t2 = n.cross(fit.t1);
    const Vector3 &t1 = fit.t1, &t2 = fit.t2;
    using Vector6 = Eigen::Matrix<double, 6, 1>;
    Eigen::Matrix<double, 6, 6> AtA = Eigen::Matrix<double, 6, 6>::Zero();
    Vector6 Atz = Vector6::Zero();
    Eigen::Matrix3d UtU = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d UtC = Eigen::Matrix3d::Zero();
    double zz = 0;
    int count = 0;
    for (std::int32_t nc : g_.cell_neighbors[cell_of_slot_[q]]) {
      if (nc < 0) continue;
      for (std::size_t j = g_.cell_begin[nc]; j < g_.cell_begin[nc + 1]; ++j) {
        const Vector3 d = P0_[j] - P0_[q];
        if (d.squaredNorm() >= fit_reach * fit_reach ||
            squared_distance_6d(P0_[q], C0_[q], P0_[j], C0_[j]) >= 4.0)
          continue;
        const double u = d.dot(t1), v = d.dot(t2), z = d.dot(n);
        Vector6 row;
        row << 1, u, v, u * u, u * v, v * v;
        AtA.noalias() += row * row.transpose();
        Atz += z * row;
        zz += z * z;
        const Vector3 lin(1, u, v);
        UtU.noalias() += lin * lin.transpose();
        UtC.noalias() += lin * (C0_[j] - C0_[q]).transpose();
        ++count;
      }
    }
    if (count < 10) return fit;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> height(AtA);
    if (height.info() != Eigen::Success || !(height.rcond() > 1e-9)) return fit;
    fit.height = height.solve(Atz);
    // Σ (z - rowᵀ coef)² = zᵀz - coefᵀ Aᵀz at the least-squares optimum.
    const double residual = std::sqrt(std::max(0.0, zz - fit.height.dot(Atz)) / count);
    if (residual > fit_residual) return fit;
    const Eigen::LDLT<Eigen::Matrix3d> affine(UtU);
    if (affine.info() != Eigen::Success || !(affine.rcond() > 1e-9)) return fit;
    fit.center = affine.solve(UtC);
    fit.valid = true;
    return fit;
  }

  bool surface_point(std::size_t q, const Local_fit& fit, const Vector3& p, Vector3& out_p, Vector3& out_c,
                     Vector3& out_n) const {
    if (!fit.valid) return false;
    const Vector3& n = N_[q];
    const Vector3 &t1 = fit.t1, &t2 = fit.t2;
    const Eigen::Matrix<double, 6, 1>& coef = fit.height;
    const Vector3 d = p - P0_[q];
    const double u = d.dot(t1), v = d.dot(t2);
    const double z = coef[0] + coef[1] * u + coef[2] * v + coef[3] * u * u + coef[4] * u * v + coef[5] * v * v;
    const double gu = coef[1] + 2 * coef[3] * u + coef[4] * v, gv = coef[2] + coef[4] * u + 2 * coef[5] * v;
    out_p = P0_[q] + u * t1 + v * t2 + z * n;
    out_n = (n - gu * t1 - gv * t2).normalized();
    out_c = C0_[q] + fit.center.transpose() * Vector3(1, u, v);
    return true;
  }

  // One Jacobi round of the continuous relaxation: every kept sample moves in its tangent plane away from the
  // kept and fixed samples closer than `repulsion_reach` in 6D, by Σ (1 - d / reach)² along the 3D direction
  // from each (scaled), capped at `repulsion_step`, and lands on the surface (surface_point). All moves are
  // computed from the positions before the round; a moved sample that ends closer than 1 (6D) to another
  // sample's new position or to Π_1D* goes back where it was, and that check repeats until no sample goes
  // back (back where they were, all samples are at least 1 apart). Each sample writes its own slot only.
  bool repulse(bool parallel, bool& moved_any) {
    const std::vector<std::size_t> kept_slots = kept();
    const std::size_t m = kept_slots.size();
    std::vector<Vector3> new_P(m), new_C(m), new_N(m);
    std::vector<std::uint8_t> moving(m, 0);
    std::vector<std::uint32_t> frame(m, none);  // the candidate whose fit a moving sample lands on
    const double reach2 = repulsion_reach * repulsion_reach;
    bool ok = run_loop(parallel, m, [&](std::size_t b, std::size_t e) {
      for (std::size_t a = b; a < e; ++a) {
        const std::size_t k = kept_slots[a];
        Vector3 force = Vector3::Zero();
        auto push = [&](const Vector3& p, const Vector3& c) {
          const double d2 = squared_distance_6d(P_[k], C_[k], p, c);
          const Vector3 away = P_[k] - p;
          const double len = away.norm();
          if (d2 >= reach2 || len == 0) return;
          const double x = 1 - std::sqrt(d2) / repulsion_reach;
          force += (x * x / len) * away;
        };
        for (std::int32_t nc : g_.cell_neighbors[cell_of_slot_[k]]) {
          if (nc < 0) continue;
          for (std::uint32_t fi : fixed_in_cell_[nc]) push(fixed_P_[fi], fixed_C_[fi]);
          for (std::uint32_t j : kept_in_cell_[nc])
            if (j != k) push(P_[j], C_[j]);
        }
        force -= force.dot(N_[k]) * N_[k];
        const double len = force.norm();
        if (len == 0) continue;
        Vector3 target = P_[k] + (std::min(len, repulsion_step) / len) * force;
        const Vector3 drift = target - P0_[k];
        if (drift.norm() > repulsion_drift) target = P0_[k] + (repulsion_drift / drift.norm()) * drift;
        new_P[a] = target;
        frame[a] = std::uint32_t(nearest_candidate(k, target));
      }
    }, {}, 64);
    if (!ok) return false;
    // The fits not made yet, in a fixed order, then made in parallel; then every sample lands.
    std::vector<std::uint32_t> missing;
    for (std::size_t a = 0; a < m; ++a) {
      const std::uint32_t q = frame[a];
      if (q == none || fit_fresh_[q]) continue;
      if (fit_of_slot_[q] == none) {
        fit_of_slot_[q] = std::uint32_t(fits_.size());
        fits_.emplace_back();
      }
      fit_fresh_[q] = 1;
      missing.push_back(q);
    }
    ok = run_loop(parallel, missing.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) fits_[fit_of_slot_[missing[i]]] = local_fit(missing[i]);
    }, {}, 64);
    if (!ok) return false;
    ok = run_loop(parallel, m, [&](std::size_t b, std::size_t e) {
      for (std::size_t a = b; a < e; ++a) {
        const std::uint32_t q = frame[a];
        if (q == none) continue;
        const Vector3 target = new_P[a];
        moving[a] = surface_point(q, fits_[fit_of_slot_[q]], target, new_P[a], new_C[a], new_N[a]);
      }
    }, {}, 64);
    if (!ok) return false;
    // Index of each kept slot in kept_slots, for the check against new positions.
    for (std::size_t a = 0; a < m; ++a) local_[kept_slots[a]] = std::uint32_t(a);
    auto position_of = [&](std::size_t a) -> const Vector3& { return moving[a] ? new_P[a] : P_[kept_slots[a]]; };
    auto centroid_of = [&](std::size_t a) -> const Vector3& { return moving[a] ? new_C[a] : C_[kept_slots[a]]; };
    std::vector<std::uint8_t> back(m, 0);
    for (bool changed = true; changed;) {
      ok = run_loop(parallel, m, [&](std::size_t b, std::size_t e) {
        for (std::size_t a = b; a < e; ++a) {
          back[a] = 0;
          if (!moving[a]) continue;
          const std::size_t k = kept_slots[a];
          bool conflict = false;
          for (std::int32_t nc : g_.cell_neighbors[cell_of_slot_[k]]) {
            if (nc < 0 || conflict) continue;
            for (std::uint32_t fi : fixed_in_cell_[nc])
              conflict = conflict || squared_distance_6d(new_P[a], new_C[a], fixed_P_[fi], fixed_C_[fi]) < 1.0;
            for (std::uint32_t j : kept_in_cell_[nc]) {
              const std::uint32_t aj = local_[j];
              conflict = conflict || (aj != a && squared_distance_6d(new_P[a], new_C[a], position_of(aj), centroid_of(aj)) < 1.0);
            }
          }
          back[a] = conflict;
        }
      }, {}, 64);
      if (!ok) return false;
      changed = false;
      for (std::size_t a = 0; a < m; ++a)
        if (back[a]) moving[a] = 0, changed = true;
    }
    for (std::size_t a = 0; a < m; ++a)
      if (moving[a]) {
        const std::size_t k = kept_slots[a];
        P_[k] = new_P[a], C_[k] = new_C[a], N_[k] = new_N[a];
        moved_any = true;
        moved_[k] = 1;
        fit_fresh_[k] = 0;  // its fit's frame is its normal
      }
    return true;
  }

  void fill(std::uint32_t block) {
    for (std::uint32_t c : g_.block_cells[block])
      for (std::size_t k = g_.cell_begin[c]; k < g_.cell_begin[c + 1]; ++k) {
        if (status_[k] != eliminated || conflicts_with_kept(k)) continue;
        status_[k] = selected;
        kept_in_cell_[c].push_back(std::uint32_t(k));
      }
  }

  const Cell_grid& g_;
  const std::vector<Vector3>& fixed_P_;
  const std::vector<Vector3>& fixed_C_;
  std::vector<Vector3> P_, C_, N_;  // per slot: position / σ_p, centroid / σ_c, normal (moved by the relaxation)
  std::vector<Vector3> P0_, C0_;    // per slot: the candidate's own position / σ_p and centroid / σ_c
  std::vector<double> importance_;
  std::vector<std::uint64_t> key_;
  std::vector<std::uint8_t> status_;
  std::vector<std::uint8_t> moved_;   // per slot: moved off its candidate by the continuous relaxation
  static constexpr std::uint32_t none = ~std::uint32_t(0);
  std::vector<std::uint32_t> fit_of_slot_;  // per slot: its Local_fit in fits_, none before the first use
  std::vector<Local_fit> fits_;
  std::vector<std::uint8_t> fit_fresh_;
  std::vector<std::uint32_t> local_;  // per slot, its index in its block's elimination (blocks are disjoint)
  std::vector<std::uint32_t> cell_of_slot_;
  std::vector<std::vector<std::uint32_t>> fixed_in_cell_;
  std::vector<std::vector<std::uint32_t>> kept_in_cell_;  // written only by the block owning the cell
};

void validate(const Morphological_samples& dense, const Morphological_sampler_options& o) {
  if (!(o.spacing > 0) || !std::isfinite(o.spacing))
    throw Parameter_error("morphological_sample: spacing must be positive and finite");
  if (!(o.centroid_scale >= 0) || !std::isfinite(o.centroid_scale))
    throw Parameter_error("morphological_sample: centroid_scale must be positive and finite (0: default)");
  if (!(o.feature_threshold > 1) || !std::isfinite(o.feature_threshold))
    throw Parameter_error("morphological_sample: feature_threshold must be a finite ratio above 1");
  if (!(o.feature_radius >= 0) || !std::isfinite(o.feature_radius))
    throw Parameter_error("morphological_sample: feature_radius must be positive and finite (0: default)");
  const std::size_t n = dense.cloud.size();
  if (n == 0) return;
  if (!dense.cloud.has_normals())
    throw Input_error("morphological_sample: the dense sampling has " + std::to_string(dense.cloud.normals.size()) +
                      " normals for " + std::to_string(n) + " points");
  if (dense.centroids.size() != n)
    throw Input_error("morphological_sample: the dense sampling has " + std::to_string(dense.centroids.size()) +
                      " centroids for " + std::to_string(n) + " points");
  for (std::size_t i = 0; i < n; ++i) {
    if (!dense.cloud.points[i].allFinite() || !dense.centroids[i].allFinite())
      throw Input_error("morphological_sample: sample " + std::to_string(i) + " has a non-finite coordinate");
    const double len = dense.cloud.normals[i].norm();
    if (!(std::abs(len - 1) < 1e-3))
      throw Input_error("morphological_sample: the normal of sample " + std::to_string(i) + " is not unit length");
  }
}

}  // namespace

Morphological_samples morphological_sample(const Morphological_samples& dense,
                                           const Morphological_sampler_options& options, bool parallel,
                                           const Progress_callback& callback) {
  Morphological_sampler_options o = options;
  validate(dense, o);
  if (o.centroid_scale == 0) o.centroid_scale = 2 * o.spacing;
  if (o.feature_radius == 0) o.feature_radius = 2.5 * o.spacing;
  Morphological_samples out;
  const std::size_t n = dense.size();
  if (n == 0) return out;
  const std::vector<Vector3>& points = dense.cloud.points;

  // Scaled coordinates: the 6D distance of Eq. 17-18 is the Euclidean distance of (p / σ_p, c* / σ_c).
  std::vector<Vector3> P(n), C(n);
  for (std::size_t i = 0; i < n; ++i) {
    P[i] = points[i] / o.spacing;
    C[i] = dense.centroids[i] / o.centroid_scale;
  }

  // Per sample: the QEM feature test of its vicinity and its importance m(π).
  const Neighbor_search search(points);
  std::vector<Local_analysis> analysis(n);
  bool ok = run_loop(parallel, n, [&](std::size_t b, std::size_t e) {
    std::vector<std::size_t> nbrs, nearest;
    std::vector<double> d2;
    for (std::size_t i = b; i < e; ++i) {
      search.k_nearest(points[i], importance_neighbors + 1, nearest, d2);
      // Surface density of the sample's own side from its k nearest: (same-side count) / (π r_k²) per unit
      // area (the other side of a thin sheet is another surface and must not thin this one).
      const double r2 = d2.empty() ? 0.0 : d2.back();
      std::size_t same_side = 0;
      for (std::size_t j : nearest) same_side += j != i && dense.cloud.normals[j].dot(dense.cloud.normals[i]) > 0;
      // No distinct neighbour (a lone point, or copies of one): nothing to thin against, keep it.
      const double per_cell = r2 > 0 ? double(same_side) / (3.14159265358979323846 * r2) * o.spacing * o.spacing
                                     : 0.0;
      const double keep = std::min(1.0, candidate_density / per_cell);
      if (double(splitmix64(o.random_seed ^ splitmix64(i ^ 0xC4D1DA7Eull)) >> 11) * 0x1.0p-53 >= keep) continue;
      // Candidates only: the others serve as neighbours (QEM vicinities, kernels) but are never output.
      if (o.detect_features) analysis[i] = analyse(i, search, dense, o, nbrs);
      analysis[i].candidate = true;
      nearest.erase(std::remove(nearest.begin(), nearest.end(), i), nearest.end());
      if (nearest.size() > importance_neighbors) nearest.resize(importance_neighbors);
      analysis[i].importance = importance(i, nearest, P, C);
    }
  }, stage(callback, 0.0, 0.45), 64);
  if (!ok) return {};

  std::size_t corners = 0;
  const std::vector<Feature_sample> features =
      o.detect_features ? sample_features(analysis, o, corners) : std::vector<Feature_sample>();
  if (callback && !callback(0.5)) return {};
  std::vector<Vector3> fixed_points(features.size()), fixed_P(features.size()), fixed_C(features.size());
  for (std::size_t f = 0; f < features.size(); ++f) {
    fixed_points[f] = features[f].point;
    fixed_P[f] = features[f].point / o.spacing;
    fixed_C[f] = C[features[f].source];
  }

  // The blue-noise stage sees the candidates only (feature samples lie within the QEM radius of one).
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < n; ++i)
    if (analysis[i].candidate) candidates.push_back(i);
  std::vector<Vector3> cand_points(candidates.size()), cand_P(candidates.size()), cand_C(candidates.size());
  std::vector<double> cand_importance(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::size_t i = candidates[k];
    cand_points[k] = points[i], cand_P[k] = P[i], cand_C[k] = C[i], cand_importance[k] = analysis[i].importance;
  }
  out.cloud.reserve(features.size());
  out.centroids.reserve(features.size());
  for (const Feature_sample& f : features) {
    out.cloud.push_back(f.point, dense.cloud.normals[f.source]);
    out.centroids.push_back(dense.centroids[f.source]);
  }
  if (!candidates.empty()) {
    const Cell_grid grid = build_grid(cand_points, fixed_points, o, parallel);
    std::vector<Vector3> cand_normals(candidates.size());
    for (std::size_t k = 0; k < candidates.size(); ++k) cand_normals[k] = dense.cloud.normals[candidates[k]];
    Blue_noise_2d blue_noise(grid, cand_P, cand_C, cand_normals, cand_importance, fixed_points, fixed_P, fixed_C,
                             o.random_seed);
    if (!blue_noise.run(parallel, stage(callback, 0.5, 1.0))) return {};
    for (std::size_t slot : blue_noise.kept()) {
      if (blue_noise.moved(slot)) {
        out.cloud.push_back(blue_noise.position(slot) * o.spacing, blue_noise.normal(slot));
        out.centroids.push_back(blue_noise.centroid(slot) * o.centroid_scale);
      } else {
        const std::size_t i = candidates[blue_noise.candidate(slot)];
        out.cloud.push_back(points[i], dense.cloud.normals[i]);
        out.centroids.push_back(dense.centroids[i]);
      }
    }
  }
  out.feature_count = features.size();
  out.corner_count = corners;
  return out;
}

}  // namespace internal
}  // namespace pmorph
