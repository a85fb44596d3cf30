#include "benchmark_plot.h"
#include "collide_variants.h"

#include <pmorph/collision/collide.h>
#include <pmorph/collision/collision_benchmark.h>
#include <pmorph/collision/tldi.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/render/image.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/intersections.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Side_of_triangle_mesh.h>

#include <Eigen/Geometry>
#include <boost/variant/get.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <iomanip>
#include <memory>
#include <random>
#include <sstream>
#include <utility>

namespace pmorph {

namespace {

using K = CGAL::Epick;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Aabb_tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using Side = CGAL::Side_of_triangle_mesh<Triangle_mesh, K>;
constexpr double pi = 3.14159265358979323846;

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// A bounding-box hierarchy over a mesh's triangles in the model's frame, built once per model: the exact
/// ground truth walks the model's hierarchy against its posed copy's (the copy's boxes rotated into
/// enclosing world boxes), so a pose costs about the triangle pairs near the contact instead of one AABB
/// tree query per triangle of the copy (what made the full 27 900-case grid take hours).
struct Triangle_hierarchy {
  struct Node {
    Eigen::AlignedBox3d box;
    std::uint32_t first = 0, count = 0;  // leaf: triangles order[first, first + count)
    std::uint32_t left = 0;              // inner node: children left and left + 1
  };
  std::vector<Node> nodes;
  std::vector<std::uint32_t> order;
};

Triangle_hierarchy build_hierarchy(const Triangles& triangles) {
  constexpr std::uint32_t leaf_size = 4;
  Triangle_hierarchy h;
  std::vector<Eigen::AlignedBox3d> boxes(triangles.size());
  std::vector<Vector3> centres(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) boxes[t].extend(Vector3(triangles[t][k].x(), triangles[t][k].y(), triangles[t][k].z()));
    centres[t] = boxes[t].center();
  }
  h.order.resize(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) h.order[t] = std::uint32_t(t);
  h.nodes.emplace_back();
  h.nodes[0].count = std::uint32_t(triangles.size());
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    Triangle_hierarchy::Node node = h.nodes[n];
    Eigen::AlignedBox3d spread;
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      node.box.extend(boxes[h.order[k]]);
      spread.extend(centres[h.order[k]]);
    }
    if (node.count > leaf_size) {  // median split along the widest spread of the triangle centres
      int axis = 0;
      spread.sizes().maxCoeff(&axis);
      auto* first = h.order.data() + node.first;
      std::nth_element(first, first + node.count / 2, first + node.count, [&](std::uint32_t a, std::uint32_t b) {
        return centres[a][axis] < centres[b][axis] || (centres[a][axis] == centres[b][axis] && a < b);
      });
      Triangle_hierarchy::Node left, right;
      left.first = node.first;
      left.count = node.count / 2;
      right.first = node.first + left.count;
      right.count = node.count - left.count;
      node.left = std::uint32_t(h.nodes.size());
      node.count = 0;
      h.nodes.push_back(left);
      h.nodes.push_back(right);
      stack.push_back(node.left);
      stack.push_back(node.left + 1);
    }
    h.nodes[n] = node;
  }
  return h;
}

/// A model scaled into [-1, 1]^3 (largest extent 2, centred), its exact-geometry references and its points.
struct Model {
  std::string name;
  Triangle_mesh mesh;
  Triangles triangles;
  std::unique_ptr<Aabb_tree> tree;  // ray casts and distances of the diagnostics
  std::unique_ptr<Side> side;
  Triangle_hierarchy hierarchy;     // the exact ground truth's pruning
  double bounding_radius = 0;
  Splat_cloud cloud;
  double mean_radius = 0;
};

/// Uniform samples by area (deterministic for a seed): the dense point sets of the scaling study. They are
/// emitted in the mesh's face order, as a scanner or a mesh's vertex list would give them (spatially
/// coherent), not in random order; this is done once per model, never per frame.
std::vector<Vector3> sample_uniform(const Triangles& triangles, std::size_t n, std::uint64_t seed) {
  std::vector<double> cumulative;
  double total = 0;
  for (const auto& t : triangles) cumulative.push_back(total += std::sqrt(t.squared_area()));
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<std::pair<std::size_t, Vector3>> samples;
  samples.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t f =
        std::min<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), unit(random) * total) - cumulative.begin(),
                              triangles.size() - 1);
    double u = unit(random), v = unit(random);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const auto& t = triangles[f];
    const K::Point_3 p = t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]);
    samples.emplace_back(f, Vector3(p.x(), p.y(), p.z()));
  }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vector3> points;
  points.reserve(n);
  for (const auto& s : samples) points.push_back(s.second);
  return points;
}

std::unique_ptr<Model> load_model(const std::string& path, std::size_t points, std::uint64_t seed, bool oriented) {
  auto model = std::make_unique<Model>();
  model->name = path.substr(path.find_last_of('/') + 1);
  model->name = model->name.substr(0, model->name.find('.'));
  model->mesh = read_triangle_mesh(path);
  CGAL::Bbox_3 box;
  for (auto v : model->mesh.vertices()) box += model->mesh.point(v).bbox();
  const double scale = 2.0 / std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin()});
  const K::Vector_3 centre((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
  for (auto v : model->mesh.vertices()) {
    const K::Point_3 p = CGAL::ORIGIN + ((model->mesh.point(v) - CGAL::ORIGIN) - centre) * scale;
    model->mesh.point(v) = p;
    model->bounding_radius = std::max(model->bounding_radius, std::sqrt((p - CGAL::ORIGIN).squared_length()));
  }
  for (auto f : model->mesh.faces()) {
    auto h = model->mesh.halfedge(f);
    model->triangles.emplace_back(model->mesh.point(model->mesh.source(h)), model->mesh.point(model->mesh.target(h)),
                                  model->mesh.point(model->mesh.target(model->mesh.next(h))));
  }
  model->tree = std::make_unique<Aabb_tree>(model->triangles.begin(), model->triangles.end());
  model->tree->accelerate_distance_queries();
  model->side = std::make_unique<Side>(model->mesh);
  model->hierarchy = build_hierarchy(model->triangles);
  if (points > 0) {
    model->cloud.points = sample_uniform(model->triangles, points, seed);
  } else {
    for (auto v : model->mesh.vertices()) {
      const auto& p = model->mesh.point(v);
      model->cloud.points.emplace_back(p.x(), p.y(), p.z());
    }
  }
  estimate_radii(model->cloud);
  if (oriented) estimate_normals(model->cloud);
  for (double r : model->cloud.radii) model->mean_radius += r / double(model->cloud.radii.size());
  return model;
}

struct Pose {
  Eigen::Matrix3d rotation;
  Vector3 translation;
  double distance;
  std::array<double, 12> transform() const {
    std::array<double, 12> m{};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m[4 * r + c] = rotation(r, c);
      m[4 * r + 3] = translation[r];
    }
    return m;
  }
};

/// The paper's protocol: B rotated about y then z (steps x steps) and centred at d_i = 3 - 0.1 i on +x.
std::vector<Pose> poses(int distances, int steps) {
  std::vector<Pose> out;
  for (int i = 0; i < distances; ++i)
    for (int sy = 0; sy < steps; ++sy)
      for (int sz = 0; sz < steps; ++sz) {
        Pose p;
        p.rotation = (Eigen::AngleAxisd(2 * pi * sz / steps, Vector3::UnitZ()) *
                      Eigen::AngleAxisd(2 * pi * sy / steps, Vector3::UnitY()))
                         .toRotationMatrix();
        p.distance = 3.0 - 0.1 * i;
        p.translation = Vector3(p.distance, 0, 0);
        out.push_back(p);
      }
  return out;
}

/// B's vertex as every exact test sees it: the rotation applied, then the translation (one rounding
/// sequence for the hierarchy walk, the containment test and the diagnostics).
K::Point_3 posed_point(const Pose& pose, const K::Point_3& p) {
  const Vector3 q = pose.rotation * Vector3(p.x(), p.y(), p.z()) + pose.translation;
  return K::Point_3(q.x(), q.y(), q.z());
}

/// Exact triangle-triangle intersection of the model with its posed copy (CGAL's filtered exact
/// predicates on the posed coordinates), pruned by the two hierarchies: the copy's node boxes are rotated
/// into enclosing world boxes (|R| times the half sizes), widened by 1e-9 against rounding, so the pruning
/// never drops an intersecting pair. Stops at the first intersecting pair.
bool meshes_intersect(const Model& m, const Pose& pose) {
  const Triangle_hierarchy& h = m.hierarchy;
  if (h.order.empty()) return false;
  const Eigen::Matrix3d abs_rotation = pose.rotation.cwiseAbs();
  auto posed_box = [&](const Eigen::AlignedBox3d& box) {
    const Vector3 c = pose.rotation * box.center() + pose.translation;
    const Vector3 e = abs_rotation * (0.5 * box.sizes()) + Vector3::Constant(1e-9);
    return Eigen::AlignedBox3d(c - e, c + e);
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0, 0}};
  while (!stack.empty()) {
    const auto [na, nb] = stack.back();
    stack.pop_back();
    const Triangle_hierarchy::Node& a = h.nodes[na];
    const Triangle_hierarchy::Node& b = h.nodes[nb];
    const Eigen::AlignedBox3d b_box = posed_box(b.box);
    if (!a.box.intersects(b_box)) continue;
    const bool leaf_a = a.count > 0, leaf_b = b.count > 0;
    if (leaf_a && leaf_b) {
      for (std::uint32_t kb = b.first; kb < b.first + b.count; ++kb) {
        const K::Triangle_3& t = m.triangles[h.order[kb]];
        const K::Triangle_3 posed(posed_point(pose, t[0]), posed_point(pose, t[1]), posed_point(pose, t[2]));
        for (std::uint32_t ka = a.first; ka < a.first + a.count; ++ka)
          if (CGAL::do_intersect(m.triangles[h.order[ka]], posed)) return true;
      }
      continue;
    }
    // Descend into the larger of the two boxes (the inner one when the other is a leaf).
    if (leaf_b || (!leaf_a && a.box.sizes().squaredNorm() >= b.box.sizes().squaredNorm())) {
      stack.emplace_back(a.left, nb);
      stack.emplace_back(a.left + 1, nb);
    } else {
      stack.emplace_back(na, b.left);
      stack.emplace_back(na, b.left + 1);
    }
  }
  return false;
}

/// Exact collision of the model with its posed copy: a triangle of the copy meets a triangle of the model
/// (PMP::do_intersect's surface test), or one contains the other (a vertex on the bounded side).
bool ground_truth(const Model& m, const Pose& pose) {
  if (pose.distance > 2 * m.bounding_radius) return false;
  if (meshes_intersect(m, pose)) return true;
  const K::Point_3 v = m.mesh.point(*m.mesh.vertices().begin());
  if ((*m.side)(posed_point(pose, v)) == CGAL::ON_BOUNDED_SIDE) return true;  // the copy inside the model
  const Vector3 back = pose.rotation.transpose() * (Vector3(v.x(), v.y(), v.z()) - pose.translation);
  return (*m.side)(K::Point_3(back.x(), back.y(), back.z())) == CGAL::ON_BOUNDED_SIDE;  // the model inside the copy
}

/// What a user would write without the TLDI: a k-d tree of B rebuilt for the frame, then every point of A
/// asks for any point of B within r_a + max r_b (early exit per point and globally), on all cores.
struct Kd_result {
  bool collides = false;
  double ms = 0;
};
Kd_result kd_tree_collide(const Splat_cloud& a, const Splat_cloud& b) {
  using Traits = CGAL::Search_traits_3<K>;
  const auto start = std::chrono::steady_clock::now();
  const auto& m = b.transform;
  std::vector<K::Point_3> pb(b.points.size());
  internal::parallel_for_each_index<CGAL::Parallel_if_available_tag>(pb.size(), [&](std::size_t i) {
    const Vector3& p = b.points[i];
    pb[i] = K::Point_3(m[0] * p.x() + m[1] * p.y() + m[2] * p.z() + m[3], m[4] * p.x() + m[5] * p.y() + m[6] * p.z() + m[7],
                       m[8] * p.x() + m[9] * p.y() + m[10] * p.z() + m[11]);
  });
  CGAL::Kd_tree<Traits> tree(pb.begin(), pb.end());
  tree.build();
  const double rb = b.radii.empty() ? b.radius : *std::max_element(b.radii.begin(), b.radii.end());
  std::atomic<bool> found{false};
  internal::chunked_for<CGAL::Parallel_if_available_tag>(
      a.points.size(),
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end && !found.load(std::memory_order_relaxed); ++i) {
          const double ra = a.radii.empty() ? a.radius : a.radii[i];
          const Vector3& p = a.points[i];
          if (tree.search_any_point(CGAL::Fuzzy_sphere<Traits>(K::Point_3(p.x(), p.y(), p.z()), ra + rb, 0)))
            found = true;
        }
      },
      {}, 1024);
  return Kd_result{found, ms_since(start)};
}

Camera benchmark_camera(int resolution) {
  Camera camera;  // eye (0,0,4) towards the origin, fov 90, near 1, far 6
  camera.width = camera.height = resolution;
  return camera;
}

std::string percent(double count, double total) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << (total > 0 ? 100.0 * count / total : 0.0);
  return s.str();
}

std::string fixed(double value, int digits = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

struct Layer_statistics {
  double mean = 0;
  std::size_t max = 0;
};
Layer_statistics layer_statistics(const Tldi& tldi) {
  std::size_t covered = 0;
  for (int j = 0; j < tldi.height(); ++j)
    for (int i = 0; i < tldi.width(); ++i) covered += tldi.number_of_layers(i, j) > 0;
  return Layer_statistics{covered ? double(tldi.total_layers()) / covered : 0.0, tldi.max_layers()};
}

double median_build_ms(const Splat_cloud& cloud, const Camera& camera, Tldi* keep = nullptr,
                       const Progress_callback& callback = {}) {
  std::vector<double> times;
  Tldi_workspace workspace;
  for (int r = 0; r < 3; ++r) {
    const auto start = std::chrono::steady_clock::now();
    Tldi tldi = build_tldi(cloud, camera, std::numeric_limits<std::size_t>::max(), true, &workspace, callback);
    times.push_back(ms_since(start));
    if (keep && r == 0) *keep = std::move(tldi);
  }
  std::sort(times.begin(), times.end());
  return times[1];
}

/// The exact answers for a pose grid, read from the cache file when a previous run left it there
/// (same model, points and grid), computed (poses in parallel, each writing its own slot) and cached
/// otherwise.
std::vector<char> cached_ground_truth(const Model& m, const std::vector<Pose>& grid, const std::string& path,
                                      const Progress_callback& callback) {
  std::vector<char> truth;
  std::ifstream in(path);
  std::string line;
  if (in && std::getline(in, line) && line.size() == grid.size() &&
      line.find_first_not_of("01") == std::string::npos) {
    for (char c : line) truth.push_back(c == '1');
    return truth;
  }
  truth.assign(grid.size(), 0);
  if (!internal::chunked_for<CGAL::Parallel_if_available_tag>(
          grid.size(),
          [&](std::size_t begin, std::size_t end) {
            for (std::size_t c = begin; c < end; ++c) truth[c] = ground_truth(m, grid[c]);
          },
          callback, 4))
    throw Operation_cancelled("bench-collision: interrupted");
  std::ofstream out(path);
  for (char c : truth) out << (c ? '1' : '0');
  out << '\n';
  return truth;
}

/// The TLDI's answers (collides) for every pose and variant, at [pose * variants + variant]: A against B
/// posed, one rasterization of B and one sweep per pose (Collision_options::all_colliding_pixels off: each
/// variant stops at its first colliding pixel); A never moves, so its tiles and fragment lists are made
/// once (the same lists every query would make: same answers). Poses run in parallel, each on one thread
/// with its own buffers, each writing its own slots: deterministic.
std::vector<char> tldi_answers(const Splat_cloud& a, const Splat_cloud& b0, const Camera& camera,
                               const std::vector<Pose>& grid, const std::vector<internal::Compression_variant>& variants,
                               const Progress_callback& callback) {
  std::vector<char> answers(grid.size() * variants.size(), 0);
  const internal::Fixed_splat_cloud fixed_a(a, camera);
  if (!internal::chunked_for<CGAL::Parallel_if_available_tag>(
          grid.size(),
          [&](std::size_t begin, std::size_t end) {
            Tldi_workspace workspace;
            Collision_options options;
            options.all_colliding_pixels = false;
            options.parallel = false;
            options.workspace = &workspace;
            Splat_cloud b = b0;
            for (std::size_t c = begin; c < end; ++c) {
              b.transform = grid[c].transform();
              const std::vector<Collision_result> results =
                  internal::collide_for_each_variant(fixed_a, b, camera, variants, options);
              for (std::size_t v = 0; v < variants.size(); ++v) answers[c * variants.size() + v] = results[v].collides;
            }
          },
          callback, 8))
    throw Operation_cancelled("bench-collision: interrupted");
  return answers;
}

/// The pixel rays of the benchmark camera (perspective), for the exact diagnostics of wrong cases.
struct Pixel_rays {
  Vector3 eye, forward, right, up;
  double half_width = 1, half_height = 1;
  int width = 1, height = 1;
  explicit Pixel_rays(const Camera& camera) : eye(camera.eye), width(camera.width), height(camera.height) {
    const Camera_view view(camera);
    forward = view.forward();
    right = view.right();
    up = view.up();
    half_height = std::tan(camera.fov_y_degrees * pi / 360.0);
    half_width = half_height * double(width) / double(height);
  }
  Vector3 direction(int i, int j) const {
    const double x = ((i + 0.5) / width * 2.0 - 1.0) * half_width;
    const double y = (1.0 - (j + 0.5) / height * 2.0) * half_height;
    return forward + x * right + y * up;
  }
};

/// View depths where the ray through pixel (i, j) crosses the model's mesh placed by `pose` (the ray is
/// taken into the model's frame, so one AABB tree serves both copies), increasing, duplicates (a ray
/// through an edge) merged.
std::vector<double> hit_depths(const Model& m, const Pose& pose, const Pixel_rays& rays, int i, int j) {
  const Vector3 origin = pose.rotation.transpose() * (rays.eye - pose.translation);
  const Vector3 direction = pose.rotation.transpose() * rays.direction(i, j);
  const K::Ray_3 ray(K::Point_3(origin.x(), origin.y(), origin.z()),
                     K::Vector_3(direction.x(), direction.y(), direction.z()));
  std::vector<Aabb_tree::Intersection_and_primitive_id<K::Ray_3>::Type> hits;
  m.tree->all_intersections(ray, std::back_inserter(hits));
  std::vector<double> depths;
  auto add = [&](const K::Point_3& p) {
    const Vector3 world = pose.rotation * Vector3(p.x(), p.y(), p.z()) + pose.translation;
    depths.push_back(rays.forward.dot(world - rays.eye));
  };
  for (const auto& hit : hits) {
    if (const K::Point_3* p = boost::get<K::Point_3>(&hit.first)) add(*p);
    if (const K::Segment_3* s = boost::get<K::Segment_3>(&hit.first)) add(s->source()), add(s->target());
  }
  std::sort(depths.begin(), depths.end());
  depths.erase(std::unique(depths.begin(), depths.end(), [](double a, double b) { return b - a < 1e-12; }),
               depths.end());
  return depths;
}

/// What the exact meshes show along the pixel rays of a case the TLDI surface test gets wrong.
struct Miss_diagnosis {
  std::size_t shared_pixels = 0;     ///< pixels where both TLDIs hold a layer
  std::size_t colliding_pixels = 0;  ///< pixels the surface test flags (main rho)
  /// FN: shared pixels whose ray is inside both meshes somewhere (hits paired entry/exit in depth order).
  std::size_t inside_both_pixels = 0;
  /// FN: shared pixels where a hit on A and a hit on B are closer in depth than the compressed tolerance
  /// rho (h_a + h_b) of the layers holding them: what layers centred exactly on the mesh would flag.
  std::size_t within_tolerance_pixels = 0;
  /// Smallest depth gap between a hit on A and a hit on B (FN: over the shared pixels; FP: over the
  /// colliding pixels, between the hits inside the overlapping layers), and rho (h_a + h_b) there.
  double exact_gap = std::numeric_limits<double>::infinity();
  double tolerance = std::numeric_limits<double>::quiet_NaN();
  /// FP: colliding pixels where A's or B's mesh has no hit inside the overlapping layer's depth range
  /// (the thickened boundary reaches past the silhouette, or the layer's surface is off the ray).
  std::size_t no_surface_pixels = 0;
  /// Smallest vertex-to-mesh distance, both ways: an upper bound of the meshes' separation (FP).
  double separation = std::numeric_limits<double>::quiet_NaN();
};

bool inside_both(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() % 2 || b.size() % 2) return false;
  for (std::size_t p = 0; p + 1 < a.size(); p += 2)
    for (std::size_t q = 0; q + 1 < b.size(); q += 2)
      if (a[p] < b[q + 1] && b[q] < a[p + 1]) return true;
  return false;
}

/// The layer whose depth range holds z (else the one with the nearest centre), or null.
const Tldi_layer* layer_at(const Tldi& tldi, int i, int j, double z) {
  const Tldi_layer* best = nullptr;
  for (std::size_t k = 0; k < tldi.number_of_layers(i, j); ++k) {
    const Tldi_layer& l = tldi.layer(i, j, k);
    if (z >= l.near_depth() && z <= l.far_depth()) return &l;
    if (!best || std::abs(l.centre - z) < std::abs(best->centre - z)) best = &l;
  }
  return best;
}

Miss_diagnosis diagnose(const Model& m, const Tldi& tldi_a, const Pose& pose, const Camera& camera, double rho,
                        bool exact) {
  Miss_diagnosis d;
  Splat_cloud b = m.cloud;
  b.transform = pose.transform();
  const Tldi tldi_b = build_tldi(b, camera, std::numeric_limits<std::size_t>::max(), false);
  const Pixel_rays rays(camera);
  Pose identity;
  identity.rotation.setIdentity();
  identity.translation.setZero();
  identity.distance = 0;
  for (int j = 0; j < camera.height; ++j)
    for (int i = 0; i < camera.width; ++i) {
      const std::size_t na = tldi_a.number_of_layers(i, j), nb = tldi_b.number_of_layers(i, j);
      if (na == 0 || nb == 0) continue;
      ++d.shared_pixels;
      // The surface test at this pixel: the overlapping compressed layer pairs.
      std::vector<std::pair<const Tldi_layer*, const Tldi_layer*>> overlapping;
      for (std::size_t p = 0; p < na; ++p)
        for (std::size_t q = 0; q < nb; ++q) {
          const Tldi_layer &la = tldi_a.layer(i, j, p), &lb = tldi_b.layer(i, j, q);
          if (std::abs(double(la.centre) - double(lb.centre)) <= rho * (double(la.half_thickness) + lb.half_thickness))
            overlapping.emplace_back(&la, &lb);
        }
      d.colliding_pixels += !overlapping.empty();
      if (exact) {  // FN: does any ray see the interpenetration, and how close are the exact surfaces?
        const std::vector<double> za = hit_depths(m, identity, rays, i, j), zb = hit_depths(m, pose, rays, i, j);
        d.inside_both_pixels += inside_both(za, zb);
        bool within = false;
        for (double x : za)
          for (double y : zb) {
            const Tldi_layer *la = layer_at(tldi_a, i, j, x), *lb = layer_at(tldi_b, i, j, y);
            const double tolerance = rho * (double(la->half_thickness) + lb->half_thickness);
            within = within || std::abs(x - y) <= tolerance;
            if (std::abs(x - y) < d.exact_gap) d.exact_gap = std::abs(x - y), d.tolerance = tolerance;
          }
        d.within_tolerance_pixels += within;
      } else if (!overlapping.empty()) {  // FP: what lies inside the overlapping layers
        const std::vector<double> za = hit_depths(m, identity, rays, i, j), zb = hit_depths(m, pose, rays, i, j);
        bool no_surface = false;
        for (const auto& [la, lb] : overlapping) {
          bool has_a = false, has_b = false;
          for (double x : za) has_a = has_a || (x >= la->near_depth() && x <= la->far_depth());
          for (double y : zb) has_b = has_b || (y >= lb->near_depth() && y <= lb->far_depth());
          no_surface = no_surface || !has_a || !has_b;
          for (double x : za)
            for (double y : zb)
              if (x >= la->near_depth() && x <= la->far_depth() && y >= lb->near_depth() && y <= lb->far_depth() &&
                  std::abs(x - y) < d.exact_gap)
                d.exact_gap = std::abs(x - y), d.tolerance = rho * (double(la->half_thickness) + lb->half_thickness);
        }
        d.no_surface_pixels += no_surface;
      }
    }
  if (!exact) {
    double best = std::numeric_limits<double>::infinity();
    for (auto v : m.mesh.vertices()) {
      best = std::min(best, m.tree->squared_distance(posed_point(pose, m.mesh.point(v))));
      const K::Point_3& p = m.mesh.point(v);
      const Vector3 back = pose.rotation.transpose() * (Vector3(p.x(), p.y(), p.z()) - pose.translation);
      best = std::min(best, m.tree->squared_distance(K::Point_3(back.x(), back.y(), back.z())));
    }
    d.separation = std::sqrt(best);
  }
  return d;
}

bool wants(const Collision_benchmark_options& options, const std::string& part) {
  return std::find(options.parts.begin(), options.parts.end(), part) != options.parts.end();
}

}  // namespace

void run_collision_benchmark(const Collision_benchmark_options& options, std::ostream& out) {
  if (options.models.empty()) throw Parameter_error("models: at least one mesh is needed");
  if (options.distances < 1 || options.steps < 1 || options.reduced_steps < 1)
    throw Parameter_error("distances/steps: must be positive");
  const std::vector<double>& rhos = options.compression_factors;
  if (rhos.empty()) throw Parameter_error("compression factors: at least one is needed");
  // The main rho is the library's default (Collision_options), when it is among the factors.
  const double default_rho = Collision_options().compression_factor;
  const std::size_t main_rho =
      std::size_t(std::find(rhos.begin(), rhos.end(), default_rho) - rhos.begin()) < rhos.size()
          ? std::size_t(std::find(rhos.begin(), rhos.end(), default_rho) - rhos.begin())
          : 0;
  const Camera camera = benchmark_camera(options.resolution);
  const std::vector<Pose> all_poses = poses(options.distances, options.steps);
  const std::vector<Pose> reduced_poses = poses(options.distances, options.reduced_steps);
  Collision_options collision;
  collision.all_colliding_pixels = false;  // a frame stops at its first collision, as in the paper
  // The timed frames (Table 2, Fig. 10, scaling) run what `pmorph collide` runs by default: with oriented
  // splats the stack surfaces too (the configuration that meets the accuracy goals), the paper's test with
  // cylinders.
  collision.stack_surfaces = options.oriented_splats;

  std::vector<std::unique_ptr<Model>> models;
  for (const std::string& path : options.models) models.push_back(load_model(path, options.points, options.seed, options.oriented_splats));
  // Progress in units of one model's accuracy part (truth 0.2, TLDI answers 0.6, timed frames 0.1,
  // diagnostics 0.1), plus one for the other parts.
  const double total_work = double(models.size()) + 1;
  double done = 0;
  auto progress = [&](double work) {
    done += work;
    if (options.callback && !options.callback(std::min(1.0, done / total_work)))
      throw Operation_cancelled("bench-collision: interrupted");
  };
  // The callback of a parallel stage worth `work` units (called from one worker at a time).
  auto stage = [&](double work) -> Progress_callback {
    const double start = done;
    done += work;
    if (!options.callback) return {};
    return [&options, start, work, total_work](double f) {
      return options.callback(std::min(1.0, (start + f * work) / total_work));
    };
  };
  // What the single long calls (radius estimation, TLDI builds, timed frames) poll: the callback told the
  // fraction done so far, so that an interruption is honoured inside them too (a few ms per poll).
  const Progress_callback still = options.callback ? Progress_callback([&](double) {
    return options.callback(std::min(1.0, done / total_work));
  }) : Progress_callback();
  collision.callback = still;

  out << "## Collision benchmark (Radwan et al. 2014, Sec. 7)\n\n"
      << "Resolution " << options.resolution << "^2, camera (0,0,4) fov 90 near 1 far 6, " << options.distances
      << " distances x " << options.steps << " x " << options.steps << " rotations = " << all_poses.size()
      << " cases per model. Points: " << (options.points ? std::to_string(options.points) + " sampled" : "mesh vertices")
      << ", radii 0.65 x distance to the 7th neighbour"
      << (options.oriented_splats ? ", oriented splats (normals: PCA of the 10 nearest neighbours)" : "") << ".\n\n";

  // The surface test's wrong cases at the main rho, classified by what the exact meshes show.
  struct Miss_summary {
    std::size_t fn = 0, fn_no_ray_inside = 0, fn_not_within_tolerance = 0, fp = 0, fp_no_surface = 0;
    std::vector<double> fn_gaps, fp_separations;
  };
  struct Model_summary {
    std::size_t cases = 0, timed = 0, collisions = 0;
    Miss_summary misses;
    std::vector<std::size_t> fn, fp, solid_fn, solid_fp, stack_fn, stack_fp;
    std::size_t kd_fn = 0, kd_fp = 0;
    double tldi_ms = 0, kd_ms = 0, build_ms = 0, max_error = 0, max_solid_error = 0, max_stack_error = 0;
    std::size_t layers_max = 0;
    double layers_mean = 0;
    std::vector<double> distance, error, solid_error, stack_error, frame_ms, kd_frame_ms;  // per distance (Fig. 8, 10)
  };
  std::vector<Model_summary> summaries;
  Tldi_workspace workspace;
  collision.workspace = &workspace;
  std::vector<internal::Compression_variant> variants;
  // Per rho: the paper's test (layer centres, the default), the solid mode, the stack surfaces option.
  for (int set = 0; set < 3; ++set)
    for (double rho : rhos) variants.push_back({rho, set == 1, set == 2});
  const bool accuracy = wants(options, "accuracy");
  for (const auto& model : models) {
    if (!accuracy) break;
    Model_summary s;
    s.fn.assign(rhos.size(), 0);
    s.fp.assign(rhos.size(), 0);
    s.solid_fn.assign(rhos.size(), 0);
    s.solid_fp.assign(rhos.size(), 0);
    s.stack_fn.assign(rhos.size(), 0);
    s.stack_fp.assign(rhos.size(), 0);
    Tldi full;
    s.build_ms = median_build_ms(model->cloud, camera, &full);
    const Layer_statistics ls = layer_statistics(full);
    s.layers_mean = ls.mean;
    s.layers_max = ls.max;
    const std::vector<char> truth = cached_ground_truth(
        *model, all_poses,
        options.output_directory + "/collision_truth_" + model->name + "_" + std::to_string(model->cloud.points.size()) +
            "_" + std::to_string(options.distances) + "x" + std::to_string(options.steps) + ".txt",
        stage(0.2));
    // Both tests at every rho for every case (the accuracy), then the timed frames (the runtime).
    const std::vector<char> answers = tldi_answers(model->cloud, model->cloud, camera, all_poses, variants, stage(0.6));
    const std::size_t variant_count = variants.size();
    const std::size_t per_distance = std::size_t(options.steps) * options.steps;
    const std::size_t timed = std::min<std::size_t>(per_distance, std::size_t(std::max(1, options.timed_frames)));
    std::ofstream csv(options.output_directory + "/collision_accuracy_" + model->name + ".csv");
    csv << "distance,cases,collisions";
    for (double rho : rhos) csv << ",fn_rho" << rho << ",fp_rho" << rho;
    for (double rho : rhos) csv << ",solid_fn_rho" << rho << ",solid_fp_rho" << rho;
    for (double rho : rhos) csv << ",stack_fn_rho" << rho << ",stack_fp_rho" << rho;
    csv << ",error_percent_rho" << rhos[main_rho] << ",solid_error_percent_rho" << rhos[main_rho]
        << ",stack_error_percent_rho" << rhos[main_rho]
        << ",timed_frames,tldi_ms,kd_tree_ms,kd_fn,kd_fp\n";
    std::vector<std::size_t> wrong;  // cases any of the three tests gets wrong at the main rho
    for (int i = 0; i < options.distances; ++i) {
      std::size_t collisions = 0, kd_fn = 0, kd_fp = 0;
      std::vector<std::size_t> fn(rhos.size(), 0), fp(rhos.size(), 0), sfn(rhos.size(), 0), sfp(rhos.size(), 0);
      std::vector<std::size_t> kfn(rhos.size(), 0), kfp(rhos.size(), 0);
      for (std::size_t c = 0; c < per_distance; ++c) {
        const std::size_t index = i * per_distance + c;
        const bool exact = truth[index];
        const char* answer = answers.data() + index * variant_count;
        for (std::size_t r = 0; r < rhos.size(); ++r) {
          fn[r] += exact && !answer[r];
          fp[r] += !exact && answer[r];
          sfn[r] += exact && !answer[rhos.size() + r];
          sfp[r] += !exact && answer[rhos.size() + r];
          kfn[r] += exact && !answer[2 * rhos.size() + r];
          kfp[r] += !exact && answer[2 * rhos.size() + r];
        }
        if (bool(answer[main_rho]) != exact || bool(answer[rhos.size() + main_rho]) != exact ||
            bool(answer[2 * rhos.size() + main_rho]) != exact)
          wrong.push_back(index);
        collisions += exact;
      }
      // The runtime: `timed` frames spread over the distance's rotations, each the user's frame (both clouds
      // rasterized + the query at the main rho, all cores, reused buffers), one after the other.
      double tldi_ms = 0, kd_ms = 0;
      for (std::size_t k = 0; k < timed; ++k) {
        const std::size_t index = i * per_distance + k * per_distance / timed;
        Splat_cloud b = model->cloud;
        b.transform = all_poses[index].transform();
        Collision_options frame = collision;
        frame.compression_factor = rhos[main_rho];
        const Collision_result result = collide(model->cloud, b, camera, frame);
        tldi_ms += result.build_ms + result.query_ms;
        if (options.baseline) {
          const Kd_result kd = kd_tree_collide(model->cloud, b);
          kd_ms += kd.ms;
          kd_fn += truth[index] && !kd.collides;
          kd_fp += !truth[index] && kd.collides;
        }
      }
      progress(0.1 / options.distances);
      const double error = 100.0 * double(fn[main_rho] + fp[main_rho]) / per_distance;
      const double solid_error = 100.0 * double(sfn[main_rho] + sfp[main_rho]) / per_distance;
      const double stack_error = 100.0 * double(kfn[main_rho] + kfp[main_rho]) / per_distance;
      s.max_error = std::max(s.max_error, error);
      s.max_solid_error = std::max(s.max_solid_error, solid_error);
      s.max_stack_error = std::max(s.max_stack_error, stack_error);
      s.distance.push_back(3.0 - 0.1 * i);
      s.error.push_back(error);
      s.solid_error.push_back(solid_error);
      s.stack_error.push_back(stack_error);
      s.frame_ms.push_back(tldi_ms / timed);
      s.kd_frame_ms.push_back(options.baseline ? kd_ms / timed : std::nan(""));
      csv << fixed(3.0 - 0.1 * i, 2) << ',' << per_distance << ',' << collisions;
      for (std::size_t r = 0; r < rhos.size(); ++r) csv << ',' << fn[r] << ',' << fp[r];
      for (std::size_t r = 0; r < rhos.size(); ++r) csv << ',' << sfn[r] << ',' << sfp[r];
      for (std::size_t r = 0; r < rhos.size(); ++r) csv << ',' << kfn[r] << ',' << kfp[r];
      csv << ',' << error << ',' << solid_error << ',' << stack_error << ',' << timed << ',' << tldi_ms / timed << ',' << kd_ms / timed
          << ',' << kd_fn << ',' << kd_fp << '\n';
      csv.flush();
      s.cases += per_distance;
      s.timed += timed;
      s.collisions += collisions;
      for (std::size_t r = 0; r < rhos.size(); ++r) {
        s.fn[r] += fn[r], s.fp[r] += fp[r];
        s.solid_fn[r] += sfn[r], s.solid_fp[r] += sfp[r];
        s.stack_fn[r] += kfn[r], s.stack_fp[r] += kfp[r];
      }
      s.kd_fn += kd_fn;
      s.kd_fp += kd_fp;
      s.tldi_ms += tldi_ms;
      s.kd_ms += kd_ms;
    }
    // Every case any test (surfaces, solid, stack) gets wrong at the main rho, with B's transform (pmorph collide --transform-b)
    // and, for the surface test's errors, what the exact meshes show along the pixel rays.
    std::vector<Miss_diagnosis> diagnoses(wrong.size());
    if (options.diagnose_misses)
      internal::parallel_for_each_index<CGAL::Parallel_if_available_tag>(wrong.size(), [&](std::size_t k) {
        const std::size_t index = wrong[k];
        if (bool(answers[index * variant_count + main_rho]) != bool(truth[index]))
          diagnoses[k] = diagnose(*model, full, all_poses[index], camera, rhos[main_rho], truth[index]);
      });
    progress(0.1);
    std::ofstream misses(options.output_directory + "/collision_misses_" + model->name + ".csv");
    misses << "distance,step_y,step_z,exact,surfaces,solid,stack,shared_pixels,colliding_pixels,inside_both_pixels,"
              "within_tolerance_pixels,exact_gap,tolerance,no_surface_pixels,separation_upper_bound,"
              "transform_b_row_major_3x4\n";
    Miss_summary& ms = s.misses;
    for (std::size_t k = 0; k < wrong.size(); ++k) {
      const std::size_t index = wrong[k], c = index % per_distance;
      const bool exact = truth[index], surfaces = answers[index * variant_count + main_rho],
                 solid = answers[index * variant_count + rhos.size() + main_rho],
                 stack = answers[index * variant_count + 2 * rhos.size() + main_rho];
      const Miss_diagnosis& d = diagnoses[k];
      misses << fixed(all_poses[index].distance, 2) << ',' << c / options.steps << ',' << c % options.steps << ','
             << exact << ',' << surfaces << ',' << solid << ',' << stack << ',' << d.shared_pixels << ',' << d.colliding_pixels << ','
             << d.inside_both_pixels << ',' << d.within_tolerance_pixels << ',' << std::setprecision(6) << d.exact_gap
             << ',' << d.tolerance << ',' << d.no_surface_pixels << ',' << d.separation << ',';
      const std::array<double, 12> m = all_poses[index].transform();
      for (int q = 0; q < 12; ++q) misses << (q ? " " : "") << std::setprecision(17) << m[q];
      misses << std::setprecision(6) << '\n';
      if (surfaces == exact || !options.diagnose_misses) continue;
      if (exact) {
        ++ms.fn;
        ms.fn_no_ray_inside += d.inside_both_pixels == 0;
        ms.fn_not_within_tolerance += d.within_tolerance_pixels == 0;
        ms.fn_gaps.push_back(d.exact_gap);
      } else {
        ++ms.fp;
        ms.fp_no_surface += d.no_surface_pixels == d.colliding_pixels;
        ms.fp_separations.push_back(d.separation);
      }
    }
    summaries.push_back(s);
  }

  if (accuracy) {
    out << "### Table 1: false negatives / false positives (% of all cases); surfaces (the paper's test) | solid mode "
           "| stack surfaces (layer centres and the span between the front and back surfaces of stacks)\n\n| rho |";
    for (const auto& m : models) out << ' ' << m->name << " FN | " << m->name << " FP |";
    for (const auto& m : models) out << ' ' << m->name << " solid FN | " << m->name << " solid FP |";
    for (const auto& m : models) out << ' ' << m->name << " stack FN | " << m->name << " stack FP |";
    out << "\n|---|";
    for (std::size_t k = 0; k < 3 * models.size(); ++k) out << "---|---|";
    out << '\n';
    for (std::size_t r = 0; r < rhos.size(); ++r) {
      out << "| " << rhos[r] << " |";
      for (const auto& s : summaries) out << ' ' << percent(s.fn[r], s.cases) << " | " << percent(s.fp[r], s.cases) << " |";
      for (const auto& s : summaries)
        out << ' ' << percent(s.solid_fn[r], s.cases) << " | " << percent(s.solid_fp[r], s.cases) << " |";
      for (const auto& s : summaries)
        out << ' ' << percent(s.stack_fn[r], s.cases) << " | " << percent(s.stack_fp[r], s.cases) << " |";
      out << '\n';
    }
    if (options.baseline) {
      out << "| k-d tree (balls r_a + max r_b; % of the timed frames) |";
      for (const auto& s : summaries) out << ' ' << percent(s.kd_fn, s.timed) << " | " << percent(s.kd_fp, s.timed) << " |";
      out << '\n';
    }
    out << "\n### Table 2: per model (rho " << rhos[main_rho] << "; frame times: means over the "
        << std::min(options.steps * options.steps, std::max(1, options.timed_frames))
        << " timed frames per distance, one after the other on all cores; errors over all cases)\n\n"
        << "| model | points | full TLDI build ms | layers mean / max | collision frame ms (both TLDIs + query) "
           "| k-d tree frame ms | k-d / TLDI | error % | max error % over distances | solid error % | solid max error % "
           "| stack error % | stack max error % | colliding cases |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < summaries.size(); ++k) {
      const auto& s = summaries[k];
      const double tldi = s.tldi_ms / double(s.timed), kd = s.kd_ms / double(s.timed);
      out << "| " << models[k]->name << " | " << models[k]->cloud.points.size() << " | " << fixed(s.build_ms) << " | "
          << fixed(s.layers_mean, 2) << " / " << s.layers_max << " | " << fixed(tldi, 2) << " | "
          << (options.baseline ? fixed(kd, 2) : "-") << " | " << (options.baseline ? fixed(kd / tldi, 2) : "-") << " | "
          << percent(s.fn[main_rho] + s.fp[main_rho], s.cases) << " | " << fixed(s.max_error, 2) << " | "
          << percent(s.solid_fn[main_rho] + s.solid_fp[main_rho], s.cases) << " | " << fixed(s.max_solid_error, 2)
          << " | " << percent(s.stack_fn[main_rho] + s.stack_fp[main_rho], s.cases) << " | "
          << fixed(s.max_stack_error, 2)
          << " | " << s.collisions << " / " << s.cases << " |\n";
    }
    if (options.diagnose_misses) {
      // What the exact meshes show along the pixel rays of the surface test's wrong cases.
      auto median = [](std::vector<double> v) {
        if (v.empty()) return std::nan("");
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      out << "\n### Wrong cases of the surface test at rho " << rhos[main_rho]
          << " (collision_misses_<model>.csv; lengths in units of the model's mean splat radius)\n\n"
          << "| model | mean radius | FN | FN: no pixel ray inside both meshes | FN: no exact gap within rho (h_a + h_b) "
             "| FN: median smallest exact gap | FP | FP: no mesh hit inside a colliding layer pair at every colliding pixel "
             "| FP: median separation (upper bound) |\n|---|---|---|---|---|---|---|---|---|\n";
      for (std::size_t k = 0; k < summaries.size(); ++k) {
        const Miss_summary& m = summaries[k].misses;
        const double r = models[k]->mean_radius;
        out << "| " << models[k]->name << " | " << std::setprecision(4) << r << std::setprecision(6) << " | " << m.fn
            << " | " << m.fn_no_ray_inside << " | " << m.fn_not_within_tolerance << " | "
            << fixed(median(m.fn_gaps) / r, 3) << " | " << m.fp << " | " << m.fp_no_surface << " | "
            << fixed(median(m.fp_separations) / r, 3) << " |\n";
      }
    }
    // Fig. 8 (error against distance: solid lines the stack spans, the configuration the defaults answer with,
    // dashed the paper's test; the solid mode is in the CSV) and Fig. 10 (frame time against distance: solid
    // lines TLDI, dashed the k-d tree); one colour per model.
    const Rgb colours[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}};
    std::vector<internal::Plot_series> fig8, fig10;
    for (std::size_t k = 0; k < summaries.size(); ++k) {
      const auto& s = summaries[k];
      const Rgb c = colours[k % 4];
      fig8.push_back({s.distance, s.stack_error, c, false});
      fig8.push_back({s.distance, s.error, c, true});
      fig10.push_back({s.distance, s.frame_ms, c, false});
      if (options.baseline) fig10.push_back({s.distance, s.kd_frame_ms, c, true});
    }
    write_png(options.output_directory + "/collision_fig8_accuracy.png", internal::plot_lines(fig8));
    write_png(options.output_directory + "/collision_fig10_runtime.png", internal::plot_lines(fig10));
    out << "\nPer-distance accuracy error and runtime (Fig. 8, Fig. 10): collision_accuracy_<model>.csv, "
           "collision_fig8_accuracy.png, collision_fig10_runtime.png\n\n";
    out.flush();
  }

  // Build-time scaling and the dynamic frame against the k-d tree, on the first model.
  const Model& first = *models.front();
  if (wants(options, "scaling") && !options.scaling_sizes.empty()) {
    out << "### Scaling on " << first.name << " (uniform samples, resolution " << options.resolution << "^2)\n\n"
        << "| points | full TLDI build ms | ms per 100k points | layers mean / max | TLDI bytes (8 per pixel-layer) "
           "| frame peak bytes | frame: separated (d = 2.2) TLDI ms / k-d ms | frame: colliding (d = 1.0) TLDI ms / k-d ms |\n"
        << "|---|---|---|---|---|---|---|---|\n";
    std::ofstream csv(options.output_directory + "/collision_scaling.csv");
    csv << "points,build_ms,layers_mean,layers_max,tldi_bytes,frame_peak_bytes,separated_tldi_ms,separated_kd_ms,"
           "colliding_tldi_ms,colliding_kd_ms\n";
    for (std::size_t n : options.scaling_sizes) {
      Splat_cloud a;
      a.points = sample_uniform(first.triangles, n, options.seed + n);
      estimate_radii(a, 7, 0.65, 1.0, true, still);
      if (options.oriented_splats) estimate_normals(a);
      Tldi tldi;
      const double build = median_build_ms(a, camera, &tldi, still);
      const Layer_statistics ls = layer_statistics(tldi);
      double frame_ms[2] = {0, 0}, kd_ms[2] = {0, 0};
      std::size_t peak = 0;
      const double distance[2] = {2.2, 1.0};
      for (int f = 0; f < 2; ++f) {
        Pose pose;
        pose.rotation = (Eigen::AngleAxisd(0.7, Vector3::UnitZ()) * Eigen::AngleAxisd(0.4, Vector3::UnitY())).toRotationMatrix();
        pose.translation = Vector3(distance[f], 0, 0);
        Splat_cloud b = a;
        b.transform = pose.transform();
        std::vector<double> t, k;
        for (int r = 0; r < 5; ++r) {
          const Collision_result result = collide(a, b, camera, collision);
          t.push_back(result.build_ms + result.query_ms);
          peak = std::max(peak, result.peak_bytes);
          if (options.baseline) k.push_back(kd_tree_collide(a, b).ms);
        }
        std::sort(t.begin(), t.end());
        std::sort(k.begin(), k.end());
        frame_ms[f] = t[2];
        kd_ms[f] = k.empty() ? 0 : k[2];
      }
      out << "| " << n << " | " << fixed(build) << " | " << fixed(100000.0 * build / double(n), 2) << " | "
          << fixed(ls.mean, 2) << " / " << ls.max << " | " << tldi.memory_bytes() << " | " << peak << " | "
          << fixed(frame_ms[0]) << " / " << fixed(kd_ms[0]) << " (x" << fixed(kd_ms[0] / frame_ms[0], 2) << ") | "
          << fixed(frame_ms[1]) << " / " << fixed(kd_ms[1]) << " (x" << fixed(kd_ms[1] / frame_ms[1], 2) << ") |\n";
      out.flush();
      csv << n << ',' << build << ',' << ls.mean << ',' << ls.max << ',' << tldi.memory_bytes() << ',' << peak << ','
          << frame_ms[0] << ',' << kd_ms[0] << ',' << frame_ms[1] << ',' << kd_ms[1] << '\n';
    }
    out << '\n';
  }

  // Table 3 and the noise study on a reduced pose grid (ground truth computed once per pose, cached).
  if (!wants(options, "table3") && !wants(options, "noise")) {
    if (options.callback) options.callback(1.0);
    return;
  }
  const std::vector<char> truth = cached_ground_truth(
      first, reduced_poses,
      options.output_directory + "/collision_truth_" + first.name + "_" + std::to_string(first.cloud.points.size()) +
          "_" + std::to_string(options.distances) + "x" + std::to_string(options.reduced_steps) + ".txt",
      {});
  // Error % of the paper's surface test and of the solid mode over the reduced grid.
  auto error_rates = [&](const Splat_cloud& a, const Splat_cloud& b0, const Camera& cam) {
    std::size_t wrong = 0, wrong_solid = 0;
    const std::vector<char> answers =
        tldi_answers(a, b0, cam, reduced_poses, {{rhos[main_rho], false, false}, {rhos[main_rho], true, false}}, {});
    for (std::size_t c = 0; c < reduced_poses.size(); ++c) {
      wrong += bool(answers[2 * c]) != bool(truth[c]);
      wrong_solid += bool(answers[2 * c + 1]) != bool(truth[c]);
    }
    return std::make_pair(100.0 * double(wrong) / double(reduced_poses.size()),
                          100.0 * double(wrong_solid) / double(reduced_poses.size()));
  };
  if (wants(options, "table3")) {
    out << "### Table 3: " << first.name << ", full TLDI build ms (layers mean / max), error % surfaces / solid over "
        << reduced_poses.size() << " cases\n\n| resolution |";
    for (double scale : options.table3_splat_scales) out << " splat scale " << scale << " |";
    out << "\n|---|";
    for (std::size_t k = 0; k < options.table3_splat_scales.size(); ++k) out << "---|";
    out << '\n';
    for (int resolution : options.table3_resolutions) {
      out << "| " << resolution << "^2 |";
      for (double scale : options.table3_splat_scales) {
        Splat_cloud scaled = first.cloud;
        for (double& r : scaled.radii) r *= scale;
        Tldi tldi;
        const double build = median_build_ms(scaled, benchmark_camera(resolution), &tldi);
        const Layer_statistics ls = layer_statistics(tldi);
        const auto errors = error_rates(scaled, scaled, benchmark_camera(resolution));
        out << ' ' << fixed(build) << " (" << fixed(ls.mean, 2) << " / " << ls.max << "), " << fixed(errors.first, 2)
            << " / " << fixed(errors.second, 2) << " % |";
      }
      out << '\n';
      out.flush();
    }
  }
  if (wants(options, "noise")) {
    double mean_radius = 0;
    for (double r : first.cloud.radii) mean_radius += r;
    mean_radius /= double(first.cloud.radii.size());
    out << "\n### Noise (Fig. 13): " << first.name << ", Gaussian noise sigma = n x mean radius (" << mean_radius
        << ") on both copies, radii kept, error % over " << reduced_poses.size()
        << " cases\n\n| n | error % surfaces | error % solid |\n|---|---|---|\n";
    std::ofstream csv(options.output_directory + "/collision_noise.csv");
    csv << "noise_over_mean_radius,error_percent,solid_error_percent\n";
    for (double n : options.noise_levels) {
      std::mt19937_64 random(options.seed + 13);
      std::normal_distribution<double> noise(0.0, n * mean_radius);
      Splat_cloud a = first.cloud, b = first.cloud;
      if (n > 0) {
        for (Vector3& p : a.points) p += Vector3(noise(random), noise(random), noise(random));
        for (Vector3& p : b.points) p += Vector3(noise(random), noise(random), noise(random));
      }
      const auto errors = error_rates(a, b, camera);
      out << "| " << n << " | " << fixed(errors.first, 2) << " | " << fixed(errors.second, 2) << " |\n";
      csv << n << ',' << errors.first << ',' << errors.second << '\n';
      out.flush();
    }
  }
  out << '\n';
  if (options.callback) options.callback(1.0);
}

}  // namespace pmorph
