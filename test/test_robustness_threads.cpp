// Determinism across thread counts, operator by operator: the same input, parameters and seed give
// bit-identical output with the sequential code, with Parallel_tag on 1 TBB thread and on 2 TBB threads
// (issue 6 §3), for project, dilate, erode, close, open, a chain, mesh sampling, the morphological sampler,
// collide and render. Inputs are small on purpose: this suite is also what the ThreadSanitizer stage of CI
// runs (scripts/sanitize tsan), where every shared write the loops make would be reported.
#include <pmorph/collision/collide.h>
#include <pmorph/morphology/close.h>
#include <pmorph/morphology/dilate.h>
#include <pmorph/morphology/erode.h>
#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/morphology/open.h>
#include <pmorph/pss/project_points.h>
#include <pmorph/render/render_points.h>
#include <pmorph/sampling/mesh_sampling.h>
#include <pmorph/sampling/morphological_sampler.h>
#include <pmorph/sampling/voxel_shape.h>

#include "analytic_surfaces.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <iterator>
#include <utility>
#include <vector>

using namespace pmorph;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_set = CGAL::Point_set_3<K::Point_3, K::Vector_3>;
using Pwn = std::pair<K::Point_3, K::Vector_3>;

Point_set point_set(const Oriented_point_cloud& cloud) {
  Point_set ps;
  ps.add_normal_map();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vector3 &p = cloud.points[i], &n = cloud.normals[i];
    ps.insert(K::Point_3(p.x(), p.y(), p.z()), K::Vector_3(n.x(), n.y(), n.z()));
  }
  return ps;
}

// A sphere of radius 0.5 and a box beside it: smooth and creased parts, small enough for TSan.
const Oriented_point_cloud& input() {
  static const Oriented_point_cloud cloud = [] {
    Oriented_point_cloud c = pmorph_test::sample_sphere(0.5, 1200);
    const Oriented_point_cloud box = pmorph_test::sample_box(Vector3(0.3, 0.2, 0.2), 0.06);
    for (std::size_t i = 0; i < box.size(); ++i) c.push_back(box.points[i] + Vector3(1.1, 0, 0), box.normals[i]);
    return c;
  }();
  return cloud;
}

// f(parallel) with the sequential code, then with Parallel_tag on 1 and on 2 threads: all three equal.
template <typename F>
void expect_identical_whatever_the_threads(const char* what, F f) {
  const auto sequential = f(false);
  decltype(f(false)) one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = f(true);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = f(true);
  }
  EXPECT_FALSE(sequential.empty()) << what;
  EXPECT_TRUE(sequential == one) << what << ": sequential and 1 thread differ";
  EXPECT_TRUE(sequential == two) << what << ": sequential and 2 threads differ";
}

std::vector<double> flatten(const std::vector<Pwn>& out) {
  std::vector<double> v;
  for (const Pwn& p : out)
    for (int i = 0; i < 3; ++i) {
      v.push_back(p.first[i]);
      v.push_back(p.second[i]);
    }
  return v;
}

std::vector<double> flatten(const Oriented_point_cloud& c) {
  std::vector<double> v;
  for (std::size_t k = 0; k < c.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      v.push_back(c.points[k][i]);
      v.push_back(c.normals[k][i]);
    }
  return v;
}

TEST(Threads, Project) {
  const Point_set ps = point_set(input());
  expect_identical_whatever_the_threads("project", [&](bool parallel) {
    std::vector<Surface_projection> out;
    if (parallel) pmorph::project_points<CGAL::Parallel_tag>(ps, Surface_kind::apss, std::back_inserter(out));
    else pmorph::project_points<CGAL::Sequential_tag>(ps, Surface_kind::apss, std::back_inserter(out));
    std::vector<double> v;
    for (const Surface_projection& q : out)
      for (int i = 0; i < 3; ++i) {
        v.push_back(q.point[i]);
        v.push_back(q.normal[i]);
      }
    return v;
  });
}

TEST(Threads, DilateAndErode) {
  const Point_set ps = point_set(input());
  const auto np = pmorph::parameters::spacing(0.05, CGAL::parameters::random_seed(7u));
  expect_identical_whatever_the_threads("dilate", [&](bool parallel) {
    std::vector<Pwn> out;
    if (parallel) pmorph::dilate<CGAL::Parallel_tag>(ps, Ball_element(0.1), std::back_inserter(out), np);
    else pmorph::dilate<CGAL::Sequential_tag>(ps, Ball_element(0.1), std::back_inserter(out), np);
    return flatten(out);
  });
  expect_identical_whatever_the_threads("erode", [&](bool parallel) {
    std::vector<Pwn> out;
    if (parallel) pmorph::erode<CGAL::Parallel_tag>(ps, Cube_element(0.08), std::back_inserter(out), np);
    else pmorph::erode<CGAL::Sequential_tag>(ps, Cube_element(0.08), std::back_inserter(out), np);
    return flatten(out);
  });
}

TEST(Threads, CloseOpenAndChain) {
  const Point_set ps = point_set(input());
  const auto np = pmorph::parameters::spacing(0.06, CGAL::parameters::random_seed(3u));
  expect_identical_whatever_the_threads("close", [&](bool parallel) {
    std::vector<Pwn> out;
    if (parallel) pmorph::close<CGAL::Parallel_tag>(ps, Ball_element(0.1), std::back_inserter(out), np);
    else pmorph::close<CGAL::Sequential_tag>(ps, Ball_element(0.1), std::back_inserter(out), np);
    return flatten(out);
  });
  expect_identical_whatever_the_threads("open", [&](bool parallel) {
    std::vector<Pwn> out;
    if (parallel) pmorph::open<CGAL::Parallel_tag>(ps, Ball_element(0.08), std::back_inserter(out), np);
    else pmorph::open<CGAL::Sequential_tag>(ps, Ball_element(0.08), std::back_inserter(out), np);
    return flatten(out);
  });
  expect_identical_whatever_the_threads("chain", [&](bool parallel) {
    Morphology_sequence_parameters parameters;
    parameters.spacing = 0.06;
    parameters.random_seed = 5;
    parameters.parallel = parallel;
    parameters.resample_result = true;
    const Morphology_sequence chain{{Morphology_operation::dilation, Octahedron_element(0.1)},
                                    {Morphology_operation::erosion, Ball_element(0.08)}};
    Morphological_samples out;
    apply_morphology_sequence(input(), chain, parameters, out);
    std::vector<double> v = flatten(out.cloud);
    for (const Vector3& c : out.centroids) v.insert(v.end(), {c.x(), c.y(), c.z()});
    v.push_back(double(out.feature_count));
    return v;
  });
}

TEST(Threads, MeshSampling) {
  const Triangle_soup soup = demo_bracket_soup();
  expect_identical_whatever_the_threads("sample", [&](bool) {
    Mesh_sampling_options options;
    options.spacing_fraction = 0.02;
    options.seed = 9;
    return flatten(sample_triangle_soup(soup, options));
  });
}

TEST(Threads, CollideAndRender) {
  const Oriented_point_cloud& cloud = input();
  Oriented_point_cloud a, b;
  for (std::size_t i = 0; i < cloud.size(); ++i) (cloud.points[i].x() < 0.7 ? a : b).push_back(cloud.points[i], cloud.normals[i]);
  Camera camera;
  camera.eye = Vector3(0.5, 0.3, 4);
  camera.centre = Vector3(0.5, 0, 0);
  camera.width = camera.height = 160;
  expect_identical_whatever_the_threads("collide", [&](bool parallel) {
    Splat_cloud sa, sb;
    sa.points = a.points;
    sb.points = b.points;
    estimate_radii(sa, 7, 0.65, 1.0, parallel);
    estimate_radii(sb, 7, 0.65, 1.0, parallel);
    Collision_options options;
    options.parallel = parallel;
    const Collision_result r = collide(sa, sb, camera, options);
    std::vector<double> v(sa.radii.begin(), sa.radii.end());
    v.insert(v.end(), sb.radii.begin(), sb.radii.end());
    v.push_back(r.collides);
    v.push_back(r.distance ? *r.distance : -1);
    v.push_back(double(r.shared_pixels));
    v.push_back(double(r.layers_a));
    v.push_back(double(r.layers_b));
    for (std::uint32_t p : r.colliding_pixels) v.push_back(p);
    return v;
  });
  expect_identical_whatever_the_threads("render", [&](bool parallel) {
    Render_options options;
    options.parallel = parallel;
    std::vector<Render_cloud> items(1);
    items[0].cloud = &cloud;
    const Image image = render_points(items, camera, options);
    std::vector<unsigned char> bytes(image.pixels.size() * sizeof(Rgb));
    std::memcpy(bytes.data(), image.pixels.data(), bytes.size());
    return bytes;
  });
}

}  // namespace
