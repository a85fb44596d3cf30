// Robustness of the library's operators (issue 6 §1, §3): the same result, relative to the size of the
// shape, at unit scale, at georeferenced coordinates (offset 10^6) and at micro scale (radius 10^-6); the
// memory budget refuses a request before doing any work; bad parameters and degenerate clouds give the
// documented exception or status; cancellation leaves nothing behind.
#include <pmorph/collision/collide.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/spatial_order.h>
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/morphology/dilate.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/pss/project_points.h>
#include <pmorph/render/render_points.h>
#include <pmorph/sampling/mesh_sampling.h>
#include <pmorph/structuring_element/structuring_element.h>

#include "analytic_surfaces.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <vector>

using namespace pmorph;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

Oriented_point_cloud sphere(double r, const Vector3& c, int n = 2000) {
  Oriented_point_cloud cloud = pmorph_test::sample_sphere(r, n);
  for (Vector3& p : cloud.points) p += c;
  return cloud;
}

struct Radial_error {
  std::size_t points = 0;
  double max_relative = 0;  // max | |p - c| - R | / r
  double normal_cos = 1;    // min n . (p - c) / |p - c|
};

// Dilation (erosion) of the sphere (r, c) by a ball of 0.2 r at spacing 0.1 r: a sphere of radius 1.2 r
// (0.8 r); the error relative to r must not depend on where the sphere is or how big it is.
Radial_error dilate_sphere(double r, const Vector3& c, Morphology_side side) {
  const auto surface = make_point_set_surface(Surface_kind::apss, sphere(r, c), Pss_parameters());
  Morphology_sampling_parameters parameters;
  parameters.spacing = 0.1 * r;
  Oriented_point_cloud out;
  const Morphology_report report = sample_morphology(*surface, Ball_element(0.2 * r), side, parameters, out);
  EXPECT_EQ(report.status, Morphology_status::success);
  const double expected = side == Morphology_side::dilation ? 1.2 * r : 0.8 * r;
  Radial_error e;
  e.points = out.size();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vector3 d = out.points[i] - c;
    e.max_relative = std::max(e.max_relative, std::abs(d.norm() - expected) / r);
    e.normal_cos = std::min(e.normal_cos, out.normals[i].dot(d.normalized()));
  }
  return e;
}

TEST(Scale, DilationAndErosionAreAsGoodAtGeoreferencedAndMicroScale) {
  for (Morphology_side side : {Morphology_side::dilation, Morphology_side::erosion}) {
    const Radial_error unit = dilate_sphere(1, Vector3::Zero(), side);
    const Radial_error far = dilate_sphere(1, Vector3(1e6, -2e6, 5e5), side);
    const Radial_error micro = dilate_sphere(1e-6, Vector3::Zero(), side);
    const Radial_error micro_off = dilate_sphere(1e-6, Vector3(1e-6, 2e-6, -3e-6), side);
    std::cout << "[ figures  ] " << (side == Morphology_side::dilation ? "dilation" : "erosion")
              << " max radial error / r: unit " << unit.max_relative << " (" << unit.points << " points), offset 1e6 "
              << far.max_relative << " (" << far.points << "), r = 1e-6 " << micro.max_relative << " ("
              << micro.points << "), r = 1e-6 off-centre " << micro_off.max_relative << "\n";
    ASSERT_GT(unit.points, 100u);
    EXPECT_LT(unit.max_relative, 0.05);
    for (const Radial_error& e : {far, micro, micro_off}) {
      // Same sampling up to rounding (a few points may flip), and the same accuracy relative to r: the
      // coordinates at 10^6 carry 10^-10 of rounding, far below the method's own error.
      EXPECT_NEAR(double(e.points), double(unit.points), 0.02 * double(unit.points));
      EXPECT_LT(e.max_relative, 1.5 * unit.max_relative + 1e-6);
      EXPECT_GT(e.normal_cos, unit.normal_cos - 0.01);
    }
  }
}

// The budget check runs before any projection: a request of ~10^9 points fails at once, through the
// sampling parameters, the CGAL-style entry (named parameter max_points) and the sequences.
TEST(MemoryBudget, RefusesBeforeAnyWork) {
  const Oriented_point_cloud cloud = sphere(1, Vector3::Zero());
  const auto surface = make_point_set_surface(Surface_kind::apss, cloud, Pss_parameters());
  Morphology_sampling_parameters parameters;
  parameters.spacing = 1.2e-4;
  int calls = 0;
  parameters.callback = [&](double) { return ++calls > 0; };
  Oriented_point_cloud out;
  try {
    sample_morphology(*surface, Ball_element(0.1), Morphology_side::dilation, parameters, out);
    ADD_FAILURE() << "no Parameter_error";
  } catch (const Parameter_error& e) {
    const std::string message = e.what();
    std::cout << "[ message  ] " << message << "\n";
    EXPECT_NE(message.find("max_points"), std::string::npos);
    EXPECT_NE(message.find("GB"), std::string::npos);
  }
  EXPECT_EQ(calls, 0);
  // The estimate itself: the input area over the packing of the output, larger for a dilation.
  const Morphology_output_estimate erosion =
      morphology_output_estimate(cloud, 0.08, 0.008, Morphology_side::erosion, 0.1);
  const Morphology_output_estimate dilation =
      morphology_output_estimate(cloud, 0.08, 0.008, Morphology_side::dilation, 0.1);
  EXPECT_DOUBLE_EQ(erosion.points, 2000.0 * 100);
  EXPECT_GT(dilation.points, erosion.points);
  EXPECT_GT(dilation.bytes, 48 * dilation.points);

  std::vector<std::pair<K::Point_3, K::Vector_3>> pwn, result;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    pwn.emplace_back(K::Point_3(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()),
                     K::Vector_3(cloud.normals[i].x(), cloud.normals[i].y(), cloud.normals[i].z()));
  const auto np = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<decltype(pwn)::value_type>())
                      .normal_map(CGAL::Second_of_pair_property_map<decltype(pwn)::value_type>());
  EXPECT_THROW(pmorph::dilate<CGAL::Sequential_tag>(pwn, Ball_element(0.1), std::back_inserter(result),
                                                    pmorph::parameters::max_points(std::size_t(1000),
                                                        pmorph::parameters::spacing(0.01, np))),
               Parameter_error);
  EXPECT_TRUE(result.empty());

  Morphology_sequence_parameters sequence;
  sequence.spacing = 3.6e-4;
  Morphological_samples samples;
  EXPECT_THROW(apply_morphology_sequence(cloud, {{Morphology_operation::closing, Ball_element(0.1)}}, sequence, samples),
               Parameter_error);
}

// Parameters out of their domain: Parameter_error naming the parameter.
TEST(BadParameters, SizesSpacingsAndExponents) {
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(Ball_element{bad}, Parameter_error) << bad;
    EXPECT_THROW(make_structuring_element("cube", bad), Parameter_error) << bad;
  }
  EXPECT_THROW(make_structuring_element("lp:0.5", 1), Parameter_error);
  EXPECT_THROW(make_structuring_element("lp:-3", 1), Parameter_error);
  EXPECT_THROW(make_structuring_element("lp:nan", 1), Parameter_error);
  EXPECT_THROW(make_structuring_element("lp:", 1), Parameter_error);
  EXPECT_THROW(Lp_norm{std::numeric_limits<double>::infinity()}, Parameter_error);
  EXPECT_THROW(make_structuring_element("lp:1e400", 1), Parameter_error);  // strtod overflows to inf
  const auto surface = make_point_set_surface(Surface_kind::apss, sphere(1, Vector3::Zero(), 500), Pss_parameters());
  Oriented_point_cloud out;
  for (double bad : {-0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    Morphology_sampling_parameters parameters;
    parameters.spacing = bad;
    EXPECT_THROW(sample_morphology(*surface, Ball_element(0.1), Morphology_side::dilation, parameters, out),
                 Parameter_error)
        << bad;
  }
}

// Collision: resolutions 0 and above 16384, degenerate cameras and empty clouds (the frustum and
// behind-the-camera cases are in test_tldi.cpp).
TEST(BadParameters, CollisionCamerasAndEmptyClouds) {
  Splat_cloud a;
  a.points = sphere(0.5, Vector3::Zero(), 800).points;
  estimate_radii(a);
  Camera camera;
  camera.width = camera.height = 64;
  const Splat_cloud empty;
  const Collision_result none = collide(empty, empty, camera);
  EXPECT_FALSE(none.collides);
  EXPECT_FALSE(none.distance.has_value());
  EXPECT_EQ(none.shared_pixels, 0u);
  EXPECT_TRUE(collide(a, a, camera).collides);
  const auto bad = [&](const std::function<void(Camera&)>& change) {
    Camera c = camera;
    change(c);
    EXPECT_THROW(collide(a, a, c), Parameter_error);
  };
  bad([](Camera& c) { c.width = c.height = 0; });
  bad([](Camera& c) { c.width = c.height = 16385; });
  bad([](Camera& c) { c.up = c.centre - c.eye; });
  bad([](Camera& c) { c.near_plane = c.far_plane; });
  bad([](Camera& c) { c.fov_y_degrees = 180; });
  bad([](Camera& c) { c.eye.x() = std::nan(""); });
}

// Degenerate clouds: a result (possibly empty, with its status) or Input_error, never a crash.
TEST(DegenerateClouds, DilationGivesAResultOrAnInputError) {
  std::vector<std::pair<std::string, Oriented_point_cloud>> cases;
  Oriented_point_cloud one, same, line, plane, duplicates = sphere(1, Vector3::Zero(), 300), unoriented = duplicates;
  one.push_back(Vector3(1, 2, 3), Vector3(0, 0, 1));
  for (int i = 0; i < 40; ++i) same.push_back(Vector3(1, 2, 3), Vector3(0, 0, 1));
  for (int i = 0; i < 40; ++i) line.push_back(Vector3(0.02 * i, 0, 0), Vector3(0, 0, 1));
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) plane.push_back(Vector3(0.05 * i, 0.05 * j, 0), Vector3(0, 0, 1));
  for (std::size_t i = 0, n = duplicates.size(); i < n; ++i) duplicates.push_back(duplicates.points[i], duplicates.normals[i]);
  for (std::size_t i = 0; i < unoriented.size(); i += 2) unoriented.normals[i] = -unoriented.normals[i];
  cases = {{"one point", one},   {"identical points", same}, {"collinear", line},
           {"coplanar", plane},  {"duplicates", duplicates}, {"unoriented normals", unoriented}};
  for (const auto& [name, cloud] : cases) {
    try {
      const auto surface = make_point_set_surface(Surface_kind::apss, cloud, Pss_parameters());
      Morphology_sampling_parameters parameters;
      parameters.spacing = 0.05;
      Oriented_point_cloud out;
      const Morphology_report r = sample_morphology(*surface, Ball_element(0.1), Morphology_side::dilation, parameters, out);
      for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_TRUE(out.points[i].allFinite()) << name;
        EXPECT_NEAR(out.normals[i].norm(), 1, 1e-9) << name;
      }
      std::cout << "[ outcome  ] " << name << ": " << to_string(r.status) << ", " << out.size() << " points "
                << r.message << "\n";
    } catch (const Input_error& e) {
      std::cout << "[ outcome  ] " << name << ": Input_error: " << e.what() << "\n";
    } catch (const Parameter_error& e) {
      std::cout << "[ outcome  ] " << name << ": Parameter_error: " << e.what() << "\n";
    }
  }
  // The duplicated sphere is the sphere: its dilation is a sphere of radius 1.1.
  const auto surface = make_point_set_surface(Surface_kind::apss, duplicates, Pss_parameters());
  Morphology_sampling_parameters parameters;
  parameters.spacing = 0.1;
  Oriented_point_cloud out;
  sample_morphology(*surface, Ball_element(0.1), Morphology_side::dilation, parameters, out);
  ASSERT_GT(out.size(), 100u);
  for (const Vector3& p : out.points) EXPECT_NEAR(p.norm(), 1.1, 0.02);
}

// Four samples 5 apart and a ball of 0.1: the closing would work on the surface of separate caps around the
// samples. The sequences refuse it with the sizes in the message; an element of a quarter of the spacing or
// more is accepted; a dilation alone still gives its caps.
TEST(DegenerateClouds, SequencesRefuseSamplesIsolatedAtTheElementScale) {
  Oriented_point_cloud sparse;
  sparse.push_back(Vector3(0, 0, 0), Vector3(0, 0, 1));
  sparse.push_back(Vector3(5, 0, 0), Vector3(1, 0, 0));
  sparse.push_back(Vector3(0, 5, 0), Vector3(0, 1, 0));
  sparse.push_back(Vector3(0, 0, 5), Vector3(0, 0, 1));
  Morphological_samples out;
  for (Morphology_operation operation : {Morphology_operation::closing, Morphology_operation::opening}) {
    try {
      apply_morphology_sequence(sparse, {{operation, Ball_element(0.1)}}, Morphology_sequence_parameters(), out);
      ADD_FAILURE() << "no Parameter_error for " << to_string(operation);
    } catch (const Parameter_error& e) {
      const std::string message = e.what();
      std::cout << "[ message  ] " << message << "\n";
      EXPECT_NE(message.find("element scale: 0.1 is too small"), std::string::npos) << message;
      EXPECT_NE(message.find("6.03"), std::string::npos) << message;  // mean distance to the 3 others
    }
    EXPECT_EQ(out.size(), 0u);
  }
  // Just above a quarter of the mean spacing (6.036 / 4 = 1.509): the check lets it through.
  Morphology_sequence_parameters coarse;
  coarse.spacing = 0.5;
  EXPECT_NO_THROW(apply_morphology_sequence(sparse, {{Morphology_operation::closing, Ball_element(1.6)}}, coarse, out));
  const auto surface = make_point_set_surface(Surface_kind::apss, sparse, Pss_parameters());
  Morphology_sampling_parameters parameters;
  parameters.spacing = 0.05;
  Oriented_point_cloud caps;
  EXPECT_EQ(sample_morphology(*surface, Ball_element(0.1), Morphology_side::dilation, parameters, caps).status,
            Morphology_status::success);
  for (const Vector3& p : caps.points) {
    double nearest = HUGE_VAL;
    for (const Vector3& q : sparse.points) nearest = std::min(nearest, (p - q).norm());
    EXPECT_NEAR(nearest, 0.1, 1e-6);
  }
}

// Cancellation: the callback's refusal ends the work with the cancelled status and an empty output, from
// the first report on and from a late one.
TEST(Cancellation, MorphologyAndSequencesLeaveNothing) {
  const Oriented_point_cloud cloud = sphere(1, Vector3::Zero(), 1500);
  const auto surface = make_point_set_surface(Surface_kind::apss, cloud, Pss_parameters());
  for (double stop_at : {0.0, 0.6}) {
    Morphology_sampling_parameters parameters;
    parameters.spacing = 0.05;
    parameters.callback = [stop_at](double t) { return t < stop_at; };
    Oriented_point_cloud out;
    const Morphology_report r = sample_morphology(*surface, Ball_element(0.1), Morphology_side::dilation, parameters, out);
    EXPECT_EQ(r.status, Morphology_status::cancelled) << stop_at;
    EXPECT_TRUE(out.empty());
    Morphology_sequence_parameters sequence;
    sequence.spacing = 0.08;
    sequence.callback = parameters.callback;
    Morphological_samples samples;
    const Morphology_sequence_report s =
        apply_morphology_sequence(cloud, {{Morphology_operation::opening, Ball_element(0.2)}}, sequence, samples);
    EXPECT_EQ(s.status, Morphology_status::cancelled) << stop_at;
    EXPECT_EQ(samples.size(), 0u);
  }
}

// A callback that refuses every report from the first one at or beyond `at` on, and records the reports
// that still came after the refusal: the work done after the cancellation, as a fraction of the whole.
class Canceller {
 public:
  explicit Canceller(double at) : at_(at) {}
  Progress_callback callback() {
    return [this](double t) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (refused_at_ < 0 && t >= at_) {
        refused_at_ = t;
        return false;
      }
      if (refused_at_ < 0) return true;
      ++calls_after_;
      latest_after_ = std::max(latest_after_, t);
      return false;
    };
  }
  /// The fraction at which the operation was refused (-1: never asked).
  double refused_at() const { return refused_at_; }
  /// How far the operation went after the refusal, in fraction of the whole (0: no report after it).
  double work_after() const { return calls_after_ == 0 ? 0 : std::max(0.0, latest_after_ - refused_at_); }

 private:
  double at_, refused_at_ = -1, latest_after_ = 0;
  int calls_after_ = 0;
  std::mutex mutex_;
};

// Runs `f(callback)` with a Canceller at each of `cuts` (0: the first report, and where each stage starts):
// Operation_cancelled every time, the first report made before any work, and nothing more than one poll's
// worth of work after the refusal (the parallel loops may finish the chunks they had started).
template <typename F>
void expect_cancelled(const std::string& what, std::initializer_list<double> cuts, F f) {
  for (double at : cuts) {
    Canceller canceller(at);
    EXPECT_THROW(f(canceller.callback()), Operation_cancelled) << what << " cut at " << at;
    EXPECT_GE(canceller.refused_at(), at) << what << ": the callback never reached " << at;
    if (at == 0) {
      EXPECT_EQ(canceller.refused_at(), 0.0) << what << ": the first poll comes before any work";
    }
    EXPECT_LE(canceller.work_after(), 0.05) << what << " cut at " << at;
  }
}

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("pmorph_robustness_" + std::to_string(::getpid()) + "_" + name)).string();
}

// A point file without normals, large enough for several polls of the parser (one per 65536 lines).
std::string write_xyz(const std::string& name, int n) {
  const Oriented_point_cloud cloud = pmorph_test::sample_sphere(1, n);
  std::string text;
  char line[96];
  for (const Vector3& p : cloud.points) {
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    text += line;
  }
  const std::string path = temporary_path(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Reading: the file's loading, the parser (every 65536 lines), the normal estimation (grid, neighbours, jet
// fit, MST); cancelled at the end too, nothing is returned.
TEST(Cancellation, ReadingStopsWhileLoadingParsingAndEstimatingNormals) {
  const std::string large = write_xyz("large.xyz", 200000), small = write_xyz("small.xyz", 3000);
  Read_options options;
  options.estimate_normals = false;
  // No estimation: loading 0-30 %, parsing 30-100 %, polled at lines 0, 65536, 131072, 196608.
  expect_cancelled("parsing", {0.0, 0.3, 0.5}, [&](const Progress_callback& callback) {
    options.callback = callback;
    return read_point_cloud(large, options);
  });
  // With the estimation: reading 0-25 %, the estimation 25-100 % (below), a last poll at 100 %.
  options.estimate_normals = true;
  expect_cancelled("normal estimation", {0.25, 0.5, 0.999}, [&](const Progress_callback& callback) {
    options.callback = callback;
    return read_point_cloud(small, options);
  });
  options.callback = {};
  const Oriented_point_cloud read = read_point_cloud(small, options);
  EXPECT_EQ(read.size(), 3000u);
  EXPECT_TRUE(read.has_normals());
  Oriented_point_cloud unchanged = read;
  unchanged.normals.clear();
  expect_cancelled("estimate_and_orient_normals", {0.0, 0.5}, [&](const Progress_callback& callback) {
    return estimate_and_orient_normals(unchanged, 18, callback);
  });
  EXPECT_FALSE(unchanged.has_normals());  // untouched by the cancelled estimation
  std::filesystem::remove(large);
  std::filesystem::remove(small);
}

// The space-filling-curve order of a query batch is sorted in polled blocks and merges: it is still the
// Morton order (keys recomputed here bit by bit, ties by index), it stops at the refused poll, and
// project_points turns a refusal before or inside it into `false` with nothing written.
TEST(Cancellation, SpatialOrderPollsAndKeepsTheMortonOrder) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vector3> points(300000);
  for (Vector3& p : points) p = Vector3(u(rng), u(rng), u(rng));
  for (std::size_t i = 0; i < 1000; ++i) points[2 * i + 1] = points[2 * i];  // equal keys: ties by index
  const double cell = 0.01;
  auto morton = [&](const Vector3& p) {
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const auto c = std::uint64_t(std::floor(p[a] * (1 / cell)));
      for (int bit = 0; bit < 21; ++bit) key |= ((c >> bit) & 1u) << (3 * bit + a);
    }
    return key;
  };
  Vector3 lo = points[0];
  for (const Vector3& p : points) lo = lo.cwiseMin(p);
  int calls = 0;
  std::vector<std::size_t> order;
  ASSERT_TRUE(internal::spatial_order(points, cell, [&](double) { return ++calls > 0; }, order));
  EXPECT_GE(calls, 10);  // the keys, 5 blocks, 3 merge levels
  ASSERT_EQ(order.size(), points.size());
  std::vector<char> seen(points.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    ASSERT_LT(order[k], points.size());
    ASSERT_FALSE(seen[order[k]]) << k;
    seen[order[k]] = 1;
    if (k == 0) continue;
    const std::uint64_t a = morton(points[order[k - 1]] - lo), b = morton(points[order[k]] - lo);
    ASSERT_TRUE(a < b || (a == b && order[k - 1] < order[k])) << k;
  }
  EXPECT_EQ(order, internal::spatial_order(points, cell));
  for (int k : {1, calls / 2, calls}) {
    int seen_calls = 0;
    std::vector<std::size_t> cut;
    EXPECT_FALSE(internal::spatial_order(points, cell, [&](double) { return ++seen_calls < k; }, cut)) << k;
    EXPECT_EQ(seen_calls, k);
  }

  const Oriented_point_cloud cloud = sphere(1, Vector3::Zero(), 2000);
  const auto surface = make_point_set_surface(Surface_kind::apss, cloud, Pss_parameters());
  std::vector<Vector3> queries(200000);
  for (Vector3& q : queries) q = Vector3(u(rng), u(rng), u(rng)) * 2 - Vector3::Ones();
  for (double stop_at : {0.0, 0.02}) {  // the first poll; inside the sort (0-5 %)
    std::vector<Surface_projection> out;
    double refused = -1;
    EXPECT_FALSE(project_points<CGAL::Sequential_tag>(queries, *surface, std::back_inserter(out),
                                                      CGAL::parameters::callback(std::function<bool(double)>([&](double t) {
                                                        if (t < stop_at) return true;
                                                        if (refused < 0) refused = t;
                                                        return false;
                                                      }))));
    EXPECT_TRUE(out.empty());
    EXPECT_GE(refused, stop_at);
    EXPECT_LT(refused, 0.05) << "no poll inside the sort";
  }
}

// Point set surfaces: the grid, the default scale's neighbour search, the per-point radii; the functions
// with a report turn it into their cancelled status.
TEST(Cancellation, SurfaceConstructionAndMeshSamplingStop) {
  const Oriented_point_cloud cloud = sphere(1, Vector3::Zero(), 30000);
  for (bool per_point : {false, true}) {
    expect_cancelled(per_point ? "per-point radii" : "global scale", {0.0, 0.1, 0.5}, [&](const Progress_callback& callback) {
      Pss_parameters parameters;
      parameters.per_point_radii = per_point;
      parameters.callback = callback;
      return make_point_set_surface(Surface_kind::apss, cloud, parameters);
    });
  }
  Pss_parameters with_callback;
  with_callback.callback = [](double) { return true; };
  EXPECT_FALSE(make_point_set_surface(Surface_kind::apss, cloud, with_callback)->parameters().callback);  // not kept

  std::vector<std::pair<K::Point_3, K::Vector_3>> pwn, result;
  for (std::size_t i = 0; i < 3000; ++i)
    pwn.emplace_back(K::Point_3(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()),
                     K::Vector_3(cloud.normals[i].x(), cloud.normals[i].y(), cloud.normals[i].z()));
  int calls = 0;
  const Morphology_report report = pmorph::dilate<CGAL::Sequential_tag>(
      pwn, Ball_element(0.1), std::back_inserter(result),
      CGAL::parameters::point_map(CGAL::First_of_pair_property_map<decltype(pwn)::value_type>())
          .normal_map(CGAL::Second_of_pair_property_map<decltype(pwn)::value_type>())
          .callback(std::function<bool(double)>([&](double) { return ++calls < 1; })));
  EXPECT_EQ(report.status, Morphology_status::cancelled);
  EXPECT_EQ(calls, 1);  // the surface's first poll
  EXPECT_TRUE(result.empty());

  // Mesh sampling of a unit cube at spacing 0.02: ~17 000 samples from ~87 000 candidates. Candidates
  // 0-10 % (polled every 65536), weights 10-50 %, elimination 50-100 %, a last poll at 100 %.
  Triangle_soup cube;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1));
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  Mesh_sampling_options sampling;
  sampling.spacing = 0.02;
  expect_cancelled("mesh sampling", {0.0, 0.05, 0.1, 0.3, 0.5, 0.999}, [&](const Progress_callback& callback) {
    sampling.callback = callback;
    return sample_triangle_soup(cube, sampling);
  });
}


// The rasterizer's users (issue 6 §3): build_tldi, collide (the engine form, the rho sweep, the many-cloud
// form and the CGAL-style entry with its radius estimation) and render_points poll before any work and
// inside every pass (projection, binning, tiles), and throw Operation_cancelled: nothing is returned.
// A callback that never refuses changes nothing, and a workspace used by a cancelled build gives the same
// TLDI afterwards.
TEST(Cancellation, TldiCollisionAndRenderingStop) {
  const Oriented_point_cloud cloud = sphere(1, Vector3::Zero(), 40000);
  Splat_cloud a;
  a.points = cloud.points;
  a.radius = 2 * std::sqrt(4 * M_PI / double(cloud.size()));
  Splat_cloud b = a;
  b.transform = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0};
  Camera camera;
  camera.eye = Vector3(0, 0, 3);
  camera.width = camera.height = 512;
  // Cuts: the first poll, inside the projection (0-30 %), the binning (30-40 %), the tiles (40-100 %).
  const auto cuts = {0.0, 0.1, 0.35, 0.5, 0.9};
  expect_cancelled("build_tldi", cuts, [&](const Progress_callback& callback) {
    return build_tldi(a, camera, std::numeric_limits<std::size_t>::max(), true, nullptr, callback);
  });
  Collision_options options;
  expect_cancelled("collide", cuts, [&](const Progress_callback& callback) {
    options.callback = callback;
    return collide(a, b, camera, options);
  });
  expect_cancelled("collide_for_each_compression", {0.0, 0.5}, [&](const Progress_callback& callback) {
    options.callback = callback;
    return collide_for_each_compression(a, b, camera, {0.0, 0.05, 0.2}, options);
  });
  expect_cancelled("collide_many", {0.0, 0.5}, [&](const Progress_callback& callback) {
    options.callback = callback;
    return collide_many(a, {b, b}, camera, options);
  });
  Render_cloud item;
  item.cloud = &cloud;
  item.radius = a.radius;
  Render_options render;
  expect_cancelled("render_points", cuts, [&](const Progress_callback& callback) {
    render.callback = callback;
    return render_points({item}, camera, render);
  });
  // Estimated radii: their neighbour grid and queries take the first half of the run.
  Render_cloud estimated;
  estimated.cloud = &cloud;
  expect_cancelled("render_points, estimated radii", {0.0, 0.1, 0.3, 0.7}, [&](const Progress_callback& callback) {
    render.callback = callback;
    return render_points({estimated}, camera, render);
  });
  CGAL::Point_set_3<K::Point_3> points;
  for (const Vector3& p : cloud.points) points.insert(K::Point_3(p.x(), p.y(), p.z()));
  expect_cancelled("build_tldi (point range, estimated radii)", {0.0, 0.2, 0.7}, [&](const Progress_callback& callback) {
    return build_tldi(points, camera, CGAL::parameters::callback(callback));
  });
  expect_cancelled("collide (point ranges, estimated radii)", {0.0, 0.1, 0.3, 0.7}, [&](const Progress_callback& callback) {
    return collide(points, points, camera, CGAL::parameters::callback(callback));
  });

  // The polls do not change the answers.
  int calls = 0;
  const Progress_callback counting = [&](double) { return ++calls > 0; };
  Collision_options plain;
  const Collision_result reference = collide(a, b, camera, plain);
  ASSERT_TRUE(reference.collides);
  plain.callback = counting;
  const Collision_result polled = collide(a, b, camera, plain);
  EXPECT_GE(calls, 4);  // the start, the end of each pass
  EXPECT_EQ(polled.colliding_pixels, reference.colliding_pixels);
  EXPECT_EQ(polled.shared_pixels, reference.shared_pixels);
  Render_options quiet;
  const Image picture = render_points({item}, camera, quiet);
  quiet.callback = counting;
  const Image polled_picture = render_points({item}, camera, quiet);
  ASSERT_EQ(polled_picture.pixels.size(), picture.pixels.size());
  EXPECT_EQ(std::memcmp(polled_picture.pixels.data(), picture.pixels.data(), picture.pixels.size() * sizeof(Rgb)), 0);
  const Tldi tldi = build_tldi(a, camera);
  Tldi_workspace workspace;
  EXPECT_THROW(build_tldi(a, camera, std::numeric_limits<std::size_t>::max(), true, &workspace,
                          [](double t) { return t < 0.7; }),
               Operation_cancelled);
  const Tldi again = build_tldi(a, camera, std::numeric_limits<std::size_t>::max(), true, &workspace, counting);
  ASSERT_EQ(again.total_layers(), tldi.total_layers());
  ASSERT_GT(tldi.covered_pixels(), 1000u);
  EXPECT_EQ(again.covered_pixels(), tldi.covered_pixels());
  for (int j = 0; j < camera.height; j += 7)
    for (int i = 0; i < camera.width; i += 7) {
      ASSERT_EQ(again.number_of_layers(i, j), tldi.number_of_layers(i, j)) << i << ' ' << j;
      for (std::size_t k = 0; k < tldi.number_of_layers(i, j); ++k) {
        EXPECT_EQ(again.layer(i, j, k).centre, tldi.layer(i, j, k).centre);
        EXPECT_EQ(again.layer(i, j, k).half_thickness, tldi.layer(i, j, k).half_thickness);
      }
    }
}

// The sections that used to be polled only before and after (issue 6 §3) now poll inside: a cut at `at`
// is refused at a poll that comes before `section_end`, the end of the section holding `at`.
template <typename F>
void expect_stopped_inside(const std::string& what, double at, double section_end, F f) {
  Canceller canceller(at);
  EXPECT_THROW(f(canceller.callback()), Operation_cancelled) << what;
  EXPECT_GE(canceller.refused_at(), at) << what;
  EXPECT_LT(canceller.refused_at(), section_end) << what << ": no poll inside the section";
  EXPECT_LE(canceller.work_after(), 0.05) << what;
}

// The grid: a callback counting calls, refusing at the k-th: the construction throws at that call.
TEST(Cancellation, NeighborGridConstructionPollsInside) {
  const Oriented_point_cloud cloud = sphere(1, Vector3::Zero(), 300000);
  int calls = 0;
  internal::Neighbor_search counted(cloud.points, 0, [&](double) { return ++calls > 0; });
  EXPECT_EQ(counted.size(), cloud.size());
  // Bounding box (5 polls), two layouts (3 passes of 5 polls and the prefix sum over their cells, each).
  ASSERT_GE(calls, 20);
  for (int k : {2, calls / 2, calls - 1}) {
    int seen = 0;
    EXPECT_THROW(internal::Neighbor_search(cloud.points, 0, [&](double) { return ++seen < k; }), Operation_cancelled) << k;
    EXPECT_EQ(seen, k);  // nothing polled after the refusal
  }
  // Through the point set surface (grid 0-10 %: the second layout is 5-10 %) and the mesh sampler (the
  // candidates' grid 10-20 %; a unit cube at spacing 0.01: 350 000 candidates).
  expect_stopped_inside("surface grid", 0.06, 0.1, [&](const Progress_callback& callback) {
    Pss_parameters parameters;
    parameters.callback = callback;
    return make_point_set_surface(Surface_kind::apss, cloud, parameters);
  });
  Triangle_soup cube;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1));
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  expect_stopped_inside("mesh sampler grid", 0.12, 0.2, [&](const Progress_callback& callback) {
    Mesh_sampling_options sampling;
    sampling.spacing = 0.01;
    sampling.callback = callback;
    return sample_triangle_soup(cube, sampling);
  });
}

// Normal estimation, each stage: the grid 0-5 %, the neighbours 5-25 %, the jet fit 25-70 % (parallel
// loops: their last report closes the section), the MST's graph 70-73 %, Prim 73-100 %.
TEST(Cancellation, NormalEstimationPollsInEveryStage) {
  Oriented_point_cloud cloud;
  cloud.points = sphere(1, Vector3::Zero(), 30000).points;
  const std::vector<std::pair<double, double>> cuts = {{0.01, 0.05}, {0.06, 0.25 + 1e-12}, {0.3, 0.7 + 1e-12},
                                                       {0.701, 0.73}, {0.75, 1.0}, {0.95, 1.0}};
  for (const auto& [at, end] : cuts)
    expect_stopped_inside("normal estimation at " + std::to_string(at), at, end,
                          [&](const Progress_callback& callback) { return estimate_and_orient_normals(cloud, 18, callback); });
  EXPECT_FALSE(cloud.has_normals());
}

// A torus mesh of about `vertices` vertices written as OFF, OBJ and binary STL.
std::vector<std::string> write_torus_meshes(std::size_t vertices) {
  const auto nv = std::size_t(std::sqrt(double(vertices) / 3)), nu = 3 * nv;
  std::vector<Vector3> v;
  std::vector<std::array<std::size_t, 3>> t;
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      const double a = 2 * M_PI * double(i) / double(nu), b = 2 * M_PI * double(j) / double(nv);
      v.emplace_back((1 + 0.35 * std::cos(b)) * std::cos(a), (1 + 0.35 * std::cos(b)) * std::sin(a), 0.35 * std::sin(b));
      auto id = [&](std::size_t x, std::size_t y) { return (x % nu) * nv + (y % nv); };
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const std::string off = temporary_path("torus.off"), obj = temporary_path("torus.obj"), stl = temporary_path("torus.stl");
  std::string text = "OFF\n" + std::to_string(v.size()) + " " + std::to_string(t.size()) + " 0\n", obj_text;
  char line[96];
  for (const Vector3& p : v) {
    std::snprintf(line, sizeof line, "%.7g %.7g %.7g\n", p.x(), p.y(), p.z());
    text += line;
    obj_text += "v ";
    obj_text += line;
  }
  for (const auto& f : t) {
    text += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
    obj_text += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  }
  std::ofstream(off, std::ios::binary) << text;
  std::ofstream(obj, std::ios::binary) << obj_text;
  std::string bytes(80, ' ');
  const auto count = std::uint32_t(t.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : t) {
    float record[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) record[3 + 3 * k + c] = float(v[f[std::size_t(k)]][c]);
    bytes.append(reinterpret_cast<const char*>(record), 48);
    bytes.append(2, '\0');
  }
  std::ofstream(stl, std::ios::binary) << bytes;
  return {off, obj, stl};
}

// Mesh files: loading 0-30 %, parsing 30-100 % polled every 65536 vertices, faces or triangles; through
// read_point_cloud (the mesh 0-20 %, its sampling 20-100 %) too.
TEST(Cancellation, MeshParsingPollsInside) {
  const std::vector<std::string> paths = write_torus_meshes(100000);
  for (const std::string& path : paths) {
    EXPECT_EQ(read_triangle_soup(path).triangles.size(), 2 * 182u * 546u) << path;
    expect_stopped_inside(path + " parsing", 0.5, 1.0, [&](const Progress_callback& callback) {
      return read_triangle_soup(path, callback);
    });
    expect_stopped_inside(path + " read_point_cloud", 0.1, 0.2, [&](const Progress_callback& callback) {
      Read_options options;
      options.sample_spacing = 0.05;
      options.callback = callback;
      return read_point_cloud(path, options);
    });
    std::filesystem::remove(path);
  }
}

}  // namespace
