// The neighbour searches (the uniform grid, the closest-sample tree of the morphology) against brute force,
// on well-behaved and degenerate inputs.
#include <pmorph/error.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/morphology/internal/closest_sample.h>
#include <pmorph/morphology/internal/poisson_disk.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

using pmorph::Vector3;
using pmorph::internal::Neighbor_search;

namespace {

std::vector<Vector3> sphere_points(std::size_t n, unsigned seed, const Vector3& offset = Vector3::Zero()) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vector3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    Vector3 v(g(rng), g(rng), g(rng));
    pts.push_back(offset + v.normalized());
  }
  return pts;
}

std::vector<Vector3> cube_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vector3> pts;
  for (std::size_t i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

std::vector<std::size_t> brute_ball(const std::vector<Vector3>& pts, const Vector3& c, double r) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if ((pts[i] - c).squaredNorm() <= r * r) out.push_back(i);
  return out;
}

std::vector<std::pair<double, std::size_t>> brute_knn(const std::vector<Vector3>& pts, const Vector3& q,
                                                      std::size_t k) {
  std::vector<std::pair<double, std::size_t>> all;
  for (std::size_t i = 0; i < pts.size(); ++i) all.emplace_back((pts[i] - q).squaredNorm(), i);
  std::sort(all.begin(), all.end());
  all.resize(std::min(k, all.size()));
  return all;
}

void check_against_brute_force(const std::vector<Vector3>& pts, const Neighbor_search& ns,
                               const std::vector<Vector3>& queries, const std::vector<double>& radii,
                               const std::vector<std::size_t>& ks) {
  ASSERT_EQ(ns.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(ns.point(i), pts[i]);
  std::vector<std::size_t> got, idx;
  std::vector<double> d2;
  for (const Vector3& q : queries) {
    for (double r : radii) {
      got.clear();
      ns.in_ball(q, r, got);
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, brute_ball(pts, q, r)) << "radius " << r;
      ns.for_each_in_ball(q, r, [&](std::size_t i, double d) { ASSERT_EQ(d, (pts[i] - q).squaredNorm()); });
    }
    for (std::size_t k : ks) {
      ns.k_nearest(q, k, idx, d2);
      auto ref = brute_knn(pts, q, k);
      ASSERT_EQ(idx.size(), ref.size());
      for (std::size_t j = 0; j < ref.size(); ++j) {
        ASSERT_EQ(idx[j], ref[j].second) << "k " << k << " rank " << j;
        ASSERT_EQ(d2[j], ref[j].first);
      }
    }
    if (!pts.empty()) {
      ASSERT_EQ(ns.nearest(q), brute_knn(pts, q, 1).front().second);
    }
  }
}

}  // namespace

TEST(NeighborSearch, SphereSamplingMatchesBruteForce) {
  auto pts = sphere_points(10000, 1);
  Neighbor_search ns(pts);
  EXPECT_GT(ns.cell_size(), 0);
  auto queries = sphere_points(60, 2);
  for (auto& q : cube_points(40, 3)) queries.push_back(1.5 * q);  // inside, outside and off the grid
  queries.emplace_back(10, -7, 3);
  check_against_brute_force(pts, ns, queries, {0, 0.005, 0.03, 0.1, 0.5, 3}, {1, 5, 30, 200});
}

TEST(NeighborSearch, DensityBasedCellSizeHoldsAFewPointsPerCell) {
  for (auto pts : {sphere_points(100000, 4), cube_points(100000, 5)}) {
    Neighbor_search ns(pts);
    // Points per occupied cell, measured independently of the grid layout.
    std::vector<std::tuple<long, long, long>> cells;
    for (const Vector3& p : pts) {
      Vector3 c = (p / ns.cell_size()).array().floor();
      cells.emplace_back(long(c.x()), long(c.y()), long(c.z()));
    }
    std::sort(cells.begin(), cells.end());
    const double occupied = double(std::unique(cells.begin(), cells.end()) - cells.begin());
    const double per_cell = double(pts.size()) / occupied;
    EXPECT_GT(per_cell, 4);
    EXPECT_LT(per_cell, 24);
  }
}

TEST(NeighborSearch, GivenCellSizesAndVolumeSampling) {
  auto pts = cube_points(5000, 6);
  auto queries = cube_points(50, 7);
  for (double h : {0.01, 0.2, 5.0}) {
    Neighbor_search ns(pts, h);
    check_against_brute_force(pts, ns, queries, {0.0, 0.05, 0.3}, {1, 7, 64, 6000});
  }
}

TEST(NeighborSearch, LargeCoordinates) {
  const Vector3 offset(1e6, -2e6, 3e6);
  auto pts = sphere_points(5000, 8, offset);
  Neighbor_search ns(pts);
  std::vector<Vector3> queries = sphere_points(40, 9, offset);
  queries.push_back(offset);
  check_against_brute_force(pts, ns, queries, {0.01, 0.1, 0.7}, {1, 16, 40});
}

TEST(NeighborSearch, DegenerateInputs) {
  // All points identical: every query ties, so order is by index.
  std::vector<Vector3> same(100, Vector3(1, 2, 3));
  Neighbor_search ns_same(same);
  check_against_brute_force(same, ns_same, {Vector3(1, 2, 3), Vector3(0, 0, 0)}, {0, 1, 10}, {1, 10, 100, 200});
  // Duplicates and a planar set.
  std::vector<Vector3> plane;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) plane.emplace_back(i * 0.1, j * 0.1, 0), plane.emplace_back(i * 0.1, j * 0.1, 0);
  Neighbor_search ns_plane(plane);
  check_against_brute_force(plane, ns_plane, {Vector3(2.5, 2.5, 0), Vector3(2.51, 2.49, 0.3), Vector3(-1, 7, 0)},
                            {0, 0.1, 0.15, 1}, {1, 4, 9, 100});
  // A far outlier with a tiny requested cell size: the grid must cap itself instead of exhausting memory.
  std::vector<Vector3> spread = sphere_points(1000, 10);
  spread.emplace_back(1e9, 1e9, -1e9);
  Neighbor_search ns_spread(spread, 1e-6);
  EXPECT_GT(ns_spread.cell_size(), 1e-6);
  check_against_brute_force(spread, ns_spread, {Vector3(0, 0, 1), Vector3(1e9, 1e9, -1e9), Vector3(0, 0, 0)},
                            {0.1, 2}, {1, 5, 1001});
  // One point, and no point.
  std::vector<Vector3> one{Vector3(0.5, 0.5, 0.5)};
  Neighbor_search ns_one(one);
  check_against_brute_force(one, ns_one, {Vector3(0, 0, 0), Vector3(0.5, 0.5, 0.5)}, {0, 1}, {1, 3});
  Neighbor_search empty(std::vector<Vector3>{});
  EXPECT_EQ(empty.size(), 0u);
  std::vector<std::size_t> out;
  empty.in_ball(Vector3::Zero(), 1, out);
  EXPECT_TRUE(out.empty());
}

TEST(NeighborSearch, NonFinitePointIsAnInputError) {
  std::vector<Vector3> pts = sphere_points(10, 11);
  pts[3].y() = std::nan("");
  EXPECT_THROW(Neighbor_search ns(pts), pmorph::Input_error);
}

TEST(NeighborSearch, ConcurrentQueriesGiveTheSequentialResults) {
  auto pts = sphere_points(50000, 12);
  Neighbor_search ns(pts);
  auto queries = sphere_points(20000, 13);
  auto run = [&](auto tag) {
    using Tag = decltype(tag);
    std::vector<std::vector<std::size_t>> balls(queries.size()), knn(queries.size());
    pmorph::internal::parallel_for_each_index<Tag>(queries.size(), [&](std::size_t i) {
      ns.in_ball(queries[i], 0.02, balls[i]);
      std::vector<double> d2;
      ns.k_nearest(queries[i], 20, knn[i], d2);
    });
    return std::make_pair(balls, knn);
  };
  auto seq = run(CGAL::Sequential_tag{});
  auto par = run(CGAL::Parallel_tag{});
  EXPECT_EQ(seq, par);  // same sets in the same order
}

// The sampler's Poisson-disk grid (cells of twice the radius, hashed) against a brute-force dart throwing
// over the same candidates in the same order: a sphere sampling (a surface through many cells), a dense
// cluster (many points per cell) and large coordinates (hash keys of far cells).
TEST(NeighborSearch, PoissonDiskGridMatchesBruteForce) {
  struct Case {
    std::vector<Vector3> candidates;
    double radius;
  };
  std::vector<Case> cases;
  cases.push_back({sphere_points(10000, 14), 0.03});
  cases.push_back({cube_points(5000, 15), 0.2});
  cases.push_back({sphere_points(5000, 16, Vector3(1e6, -2e6, 3e6)), 0.05});
  for (const Case& c : cases) {
    pmorph::internal::Poisson_disk_grid grid(c.radius);
    std::vector<Vector3> accepted;
    for (const Vector3& p : c.candidates) {
      bool covered = false;
      for (const Vector3& a : accepted) covered = covered || (a - p).squaredNorm() < c.radius * c.radius;
      ASSERT_EQ(grid.is_covered(p), covered);
      ASSERT_EQ(grid.try_insert(p), !covered);
      if (!covered) accepted.push_back(p);
    }
    EXPECT_EQ(grid.points(), accepted);
    EXPECT_GT(accepted.size(), 100u);
  }
}

// The morphology's closest-sample tree (boxes and slabs) against brute force: the nearest sample with ties
// to the smallest index, with and without a hint, and the ball query (strictly inside the radius).
namespace {

double distance2(const Vector3& q, const Vector3& p) {
  const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
  return dx * dx + dy * dy + dz * dz;
}

std::size_t brute_nearest(const std::vector<Vector3>& pts, const Vector3& q) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (distance2(q, pts[i]) < distance2(q, pts[best])) best = i;
  return best;
}

void check_closest_samples(const std::vector<Vector3>& pts, const std::vector<Vector3>& queries,
                           const std::vector<double>& radii) {
  const pmorph::internal::Closest_sample_search search(pts);
  std::mt19937 rng(17);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  std::vector<std::size_t> got;
  for (const Vector3& q : queries) {
    const std::size_t expected = brute_nearest(pts, q);
    ASSERT_EQ(search.nearest(q), expected);
    for (std::size_t hint : {pick(rng), pick(rng), expected, pts.size()}) ASSERT_EQ(search.nearest(q, hint), expected);
    for (double r : radii) {
      std::vector<std::size_t> ref;
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (distance2(q, pts[i]) < r * r) ref.push_back(i);
      search.in_ball(q, r, got);
      ASSERT_EQ(got, ref) << "radius " << r;
    }
  }
}

}  // namespace

TEST(ClosestSampleSearch, MatchesBruteForce) {
  // A sphere (curved patches: thick slabs near the root, thin ones at the leaves), queried on it, inside,
  // far outside and one element radius above it (the dilation's seeds).
  const auto sphere = sphere_points(20000, 18);
  std::vector<Vector3> queries = sphere_points(100, 19);
  for (const Vector3& q : sphere_points(100, 20)) queries.push_back(1.3 * q), queries.push_back(0.6 * q);
  for (const Vector3& q : cube_points(50, 21)) queries.push_back(5 * q);
  queries.push_back(sphere[123]);
  check_closest_samples(sphere, queries, {0, 0.01, 0.05, 0.4, 3});
  // A volume sampling and large coordinates.
  check_closest_samples(cube_points(5000, 22), cube_points(100, 23), {0.05, 0.3});
  const Vector3 offset(1e6, -2e6, 3e6);
  std::vector<Vector3> far_queries = sphere_points(100, 24, offset);
  for (Vector3& q : far_queries) q = offset + 1.2 * (q - offset);
  check_closest_samples(sphere_points(5000, 25, offset), far_queries, {0.01, 0.5});
}

TEST(ClosestSampleSearch, TiesAndDegenerateInputs) {
  // A doubled planar grid: every sample has a duplicate and queries over grid points tie 4 or 8 ways.
  std::vector<Vector3> plane;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) plane.emplace_back(i * 0.1, j * 0.1, 0), plane.emplace_back(i * 0.1, j * 0.1, 0);
  std::vector<Vector3> queries{Vector3(2.5, 2.5, 0), Vector3(2.55, 2.45, 0.3), Vector3(-1, 7, 0),
                               Vector3(1.05, 1.05, 0)};
  for (int k = 0; k < 40; ++k) queries.emplace_back(0.1 * k + 0.05, 0.07 * k, 0.5);
  check_closest_samples(plane, queries, {0, 0.1, 0.15, 1});
  // All points identical, a collinear set and a single point.
  check_closest_samples(std::vector<Vector3>(100, Vector3(1, 2, 3)), {Vector3(1, 2, 3), Vector3(0, 0, 0)}, {0, 1, 10});
  std::vector<Vector3> line;
  for (int i = 0; i < 1000; ++i) line.emplace_back(0.01 * i, 0.02 * i, -0.01 * i);
  check_closest_samples(line, {Vector3(3, 6, -3), Vector3(0, 1, 0), Vector3(-5, 0, 0)}, {0.05, 2});
  check_closest_samples({Vector3(0.5, 0.5, 0.5)}, {Vector3(0, 0, 0), Vector3(0.5, 0.5, 0.5)}, {0, 1});
}
