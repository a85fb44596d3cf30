// Robustness of the library's operators (issue 6 §1, §3): the same result, relative to the size of the
// shape, at unit scale, at georeferenced coordinates (offset 10^6) and at micro scale (radius 10^-6); the
// memory budget refuses a request before doing any work; bad parameters and degenerate clouds give the
// documented exception or status; cancellation leaves nothing behind.
#include <pmorph/collision/collide.h>
#include <pmorph/morphology/dilate.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/structuring_element/structuring_element.h>

#include "analytic_surfaces.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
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

}  // namespace
