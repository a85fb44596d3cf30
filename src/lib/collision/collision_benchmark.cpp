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
#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Side_of_triangle_mesh.h>

#include <Eigen/Geometry>

#include <algorithm>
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

/// A model scaled into [-1, 1]^3 (largest extent 2, centred), its exact-geometry references and its points.
struct Model {
  std::string name;
  Triangle_mesh mesh;
  Triangles triangles;
  std::unique_ptr<Aabb_tree> tree;
  std::unique_ptr<Side> side;
  double bounding_radius = 0;
  Splat_cloud cloud;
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

std::unique_ptr<Model> load_model(const std::string& path, std::size_t points, std::uint64_t seed) {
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
  if (points > 0) {
    model->cloud.points = sample_uniform(model->triangles, points, seed);
  } else {
    for (auto v : model->mesh.vertices()) {
      const auto& p = model->mesh.point(v);
      model->cloud.points.emplace_back(p.x(), p.y(), p.z());
    }
  }
  estimate_radii(model->cloud);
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

/// Exact collision of the model with its posed copy: a triangle of the copy meets a triangle of the model,
/// or one contains the other (a vertex on the bounded side).
bool ground_truth(const Model& m, const Pose& pose) {
  if (pose.distance > 2 * m.bounding_radius) return false;
  std::atomic<bool> hit{false};
  auto map = [&](const K::Point_3& p) {
    const Vector3 q = pose.rotation * Vector3(p.x(), p.y(), p.z()) + pose.translation;
    return K::Point_3(q.x(), q.y(), q.z());
  };
  internal::chunked_for<CGAL::Parallel_if_available_tag>(
      m.triangles.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t t = b; t < e && !hit.load(std::memory_order_relaxed); ++t) {
          const K::Triangle_3 tri(map(m.triangles[t][0]), map(m.triangles[t][1]), map(m.triangles[t][2]));
          if (m.tree->do_intersect(tri)) hit = true;
        }
      },
      {}, 2048);
  if (hit) return true;
  const K::Point_3 v = m.mesh.point(*m.mesh.vertices().begin());
  if ((*m.side)(map(v)) == CGAL::ON_BOUNDED_SIDE) return true;  // the copy inside the model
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

double median_build_ms(const Splat_cloud& cloud, const Camera& camera, Tldi* keep = nullptr) {
  std::vector<double> times;
  Tldi_workspace workspace;
  for (int r = 0; r < 3; ++r) {
    const auto start = std::chrono::steady_clock::now();
    Tldi tldi = build_tldi(cloud, camera, std::numeric_limits<std::size_t>::max(), true, &workspace);
    times.push_back(ms_since(start));
    if (keep && r == 0) *keep = std::move(tldi);
  }
  std::sort(times.begin(), times.end());
  return times[1];
}

/// The exact answers for a pose grid, read from the cache file when a previous run left it there
/// (same model, points and grid), computed (and cached) otherwise.
std::vector<char> cached_ground_truth(const Model& m, const std::vector<Pose>& grid, const std::string& path,
                                      const std::function<void()>& progress) {
  std::vector<char> truth;
  std::ifstream in(path);
  std::string line;
  if (in && std::getline(in, line) && line.size() == grid.size() &&
      line.find_first_not_of("01") == std::string::npos) {
    for (char c : line) truth.push_back(c == '1');
    return truth;
  }
  for (const Pose& pose : grid) {
    truth.push_back(ground_truth(m, pose));
    if (progress) progress();
  }
  std::ofstream out(path);
  for (char c : truth) out << (c ? '1' : '0');
  out << '\n';
  return truth;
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
  const std::size_t main_rho =
      std::size_t(std::find(rhos.begin(), rhos.end(), 0.05) - rhos.begin()) < rhos.size()
          ? std::size_t(std::find(rhos.begin(), rhos.end(), 0.05) - rhos.begin())
          : 0;
  const Camera camera = benchmark_camera(options.resolution);
  const std::vector<Pose> all_poses = poses(options.distances, options.steps);
  const std::vector<Pose> reduced_poses = poses(options.distances, options.reduced_steps);
  Collision_options collision;
  collision.all_colliding_pixels = false;  // a frame stops at its first collision, as in the paper

  std::vector<std::unique_ptr<Model>> models;
  for (const std::string& path : options.models) models.push_back(load_model(path, options.points, options.seed));
  const double total_work = double(models.size() * all_poses.size()) + 1;
  double done = 0;
  auto progress = [&] {
    if (options.callback && !options.callback(std::min(1.0, ++done / total_work)))
      throw Input_error("bench-collision: interrupted");
  };

  out << "## Collision benchmark (Radwan et al. 2014, Sec. 7)\n\n"
      << "Resolution " << options.resolution << "^2, camera (0,0,4) fov 90 near 1 far 6, " << options.distances
      << " distances x " << options.steps << " x " << options.steps << " rotations = " << all_poses.size()
      << " cases per model. Points: " << (options.points ? std::to_string(options.points) + " sampled" : "mesh vertices")
      << ", radii 0.65 x distance to the 7th neighbour.\n\n";

  struct Model_summary {
    std::size_t cases = 0, collisions = 0;
    std::vector<std::size_t> fn, fp, solid_fn, solid_fp;
    std::size_t kd_fn = 0, kd_fp = 0;
    double tldi_ms = 0, kd_ms = 0, build_ms = 0, max_error = 0, max_solid_error = 0;
    std::size_t layers_max = 0;
    double layers_mean = 0;
    std::vector<double> distance, error, solid_error, frame_ms, kd_frame_ms;  // per distance (Fig. 8, 10)
  };
  std::vector<Model_summary> summaries;
  Tldi_workspace workspace;
  collision.workspace = &workspace;
  std::vector<internal::Compression_variant> variants;
  for (int solid = 0; solid < 2; ++solid)
    for (double rho : rhos) variants.push_back({rho, solid == 1});
  const bool accuracy = wants(options, "accuracy");
  for (const auto& model : models) {
    if (!accuracy) break;
    Model_summary s;
    s.fn.assign(rhos.size(), 0);
    s.fp.assign(rhos.size(), 0);
    s.solid_fn.assign(rhos.size(), 0);
    s.solid_fp.assign(rhos.size(), 0);
    Tldi full;
    s.build_ms = median_build_ms(model->cloud, camera, &full);
    const Layer_statistics ls = layer_statistics(full);
    s.layers_mean = ls.mean;
    s.layers_max = ls.max;
    const std::vector<char> truth = cached_ground_truth(
        *model, all_poses,
        options.output_directory + "/collision_truth_" + model->name + "_" + std::to_string(model->cloud.points.size()) +
            "_" + std::to_string(options.distances) + "x" + std::to_string(options.steps) + ".txt",
        {});
    std::ofstream csv(options.output_directory + "/collision_accuracy_" + model->name + ".csv");
    csv << "distance,cases,collisions";
    for (double rho : rhos) csv << ",fn_rho" << rho << ",fp_rho" << rho;
    for (double rho : rhos) csv << ",solid_fn_rho" << rho << ",solid_fp_rho" << rho;
    csv << ",error_percent_rho" << rhos[main_rho] << ",solid_error_percent_rho" << rhos[main_rho]
        << ",tldi_ms,kd_tree_ms,kd_fn,kd_fp\n";
    // Every case either test gets wrong at the main rho, to look at (pmorph collide --transform-b).
    std::ofstream misses(options.output_directory + "/collision_misses_" + model->name + ".csv");
    misses << "distance,step_y,step_z,exact,surfaces,solid,transform_b_row_major_3x4\n";
    const std::size_t per_distance = std::size_t(options.steps) * options.steps;
    for (int i = 0; i < options.distances; ++i) {
      std::size_t collisions = 0, kd_fn = 0, kd_fp = 0;
      std::vector<std::size_t> fn(rhos.size(), 0), fp(rhos.size(), 0), sfn(rhos.size(), 0), sfp(rhos.size(), 0);
      double tldi_ms = 0, kd_ms = 0;
      for (std::size_t c = 0; c < per_distance; ++c) {
        const Pose& pose = all_poses[i * per_distance + c];
        const bool exact = truth[i * per_distance + c];
        Splat_cloud b = model->cloud;
        b.transform = pose.transform();
        // Both tests from one rasterization: results[r] the paper's, results[rhos.size() + r] solid.
        const std::vector<Collision_result> results =
            internal::collide_for_each_variant(model->cloud, b, camera, variants, collision);
        for (std::size_t r = 0; r < rhos.size(); ++r) {
          fn[r] += exact && !results[r].collides;
          fp[r] += !exact && results[r].collides;
          sfn[r] += exact && !results[rhos.size() + r].collides;
          sfp[r] += !exact && results[rhos.size() + r].collides;
        }
        const bool surfaces = results[main_rho].collides, solid = results[rhos.size() + main_rho].collides;
        if (surfaces != exact || solid != exact) {
          misses << fixed(pose.distance, 2) << ',' << c / options.steps << ',' << c % options.steps << ',' << exact
                 << ',' << surfaces << ',' << solid << ',';
          const std::array<double, 12> m = pose.transform();
          for (int k = 0; k < 12; ++k) misses << (k ? " " : "") << std::setprecision(17) << m[k];
          misses << std::setprecision(6) << '\n';
          misses.flush();
        }
        tldi_ms += results[main_rho].build_ms + results[main_rho].query_ms;
        if (options.baseline) {
          const Kd_result kd = kd_tree_collide(model->cloud, b);
          kd_ms += kd.ms;
          kd_fn += exact && !kd.collides;
          kd_fp += !exact && kd.collides;
        }
        collisions += exact;
        progress();
      }
      const double error = 100.0 * double(fn[main_rho] + fp[main_rho]) / per_distance;
      const double solid_error = 100.0 * double(sfn[main_rho] + sfp[main_rho]) / per_distance;
      s.max_error = std::max(s.max_error, error);
      s.max_solid_error = std::max(s.max_solid_error, solid_error);
      s.distance.push_back(3.0 - 0.1 * i);
      s.error.push_back(error);
      s.solid_error.push_back(solid_error);
      s.frame_ms.push_back(tldi_ms / per_distance);
      s.kd_frame_ms.push_back(options.baseline ? kd_ms / per_distance : std::nan(""));
      csv << fixed(3.0 - 0.1 * i, 2) << ',' << per_distance << ',' << collisions;
      for (std::size_t r = 0; r < rhos.size(); ++r) csv << ',' << fn[r] << ',' << fp[r];
      for (std::size_t r = 0; r < rhos.size(); ++r) csv << ',' << sfn[r] << ',' << sfp[r];
      csv << ',' << error << ',' << solid_error << ',' << tldi_ms / per_distance << ',' << kd_ms / per_distance << ','
          << kd_fn << ',' << kd_fp << '\n';
      csv.flush();
      s.cases += per_distance;
      s.collisions += collisions;
      for (std::size_t r = 0; r < rhos.size(); ++r) {
        s.fn[r] += fn[r], s.fp[r] += fp[r];
        s.solid_fn[r] += sfn[r], s.solid_fp[r] += sfp[r];
      }
      s.kd_fn += kd_fn;
      s.kd_fp += kd_fp;
      s.tldi_ms += tldi_ms;
      s.kd_ms += kd_ms;
    }
    summaries.push_back(s);
  }

  if (accuracy) {
    out << "### Table 1: false negatives / false positives (% of all cases); surfaces (the paper's test) | solid mode\n\n| rho |";
    for (const auto& m : models) out << ' ' << m->name << " FN | " << m->name << " FP |";
    for (const auto& m : models) out << ' ' << m->name << " solid FN | " << m->name << " solid FP |";
    out << "\n|---|";
    for (std::size_t k = 0; k < 2 * models.size(); ++k) out << "---|---|";
    out << '\n';
    for (std::size_t r = 0; r < rhos.size(); ++r) {
      out << "| " << rhos[r] << " |";
      for (const auto& s : summaries) out << ' ' << percent(s.fn[r], s.cases) << " | " << percent(s.fp[r], s.cases) << " |";
      for (const auto& s : summaries)
        out << ' ' << percent(s.solid_fn[r], s.cases) << " | " << percent(s.solid_fp[r], s.cases) << " |";
      out << '\n';
    }
    if (options.baseline) {
      out << "| k-d tree (balls r_a + max r_b) |";
      for (const auto& s : summaries) out << ' ' << percent(s.kd_fn, s.cases) << " | " << percent(s.kd_fp, s.cases) << " |";
      out << '\n';
    }
    out << "\n### Table 2: per model (means per case; rho " << rhos[main_rho] << ")\n\n"
        << "| model | points | full TLDI build ms | layers mean / max | collision frame ms (both TLDIs + query) "
           "| k-d tree frame ms | k-d / TLDI | error % | max error % over distances | solid error % | solid max error % "
           "| colliding cases |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < summaries.size(); ++k) {
      const auto& s = summaries[k];
      const double tldi = s.tldi_ms / s.cases, kd = s.kd_ms / s.cases;
      out << "| " << models[k]->name << " | " << models[k]->cloud.points.size() << " | " << fixed(s.build_ms) << " | "
          << fixed(s.layers_mean, 2) << " / " << s.layers_max << " | " << fixed(tldi, 2) << " | "
          << (options.baseline ? fixed(kd, 2) : "-") << " | " << (options.baseline ? fixed(kd / tldi, 2) : "-") << " | "
          << percent(s.fn[main_rho] + s.fp[main_rho], s.cases) << " | " << fixed(s.max_error, 2) << " | "
          << percent(s.solid_fn[main_rho] + s.solid_fp[main_rho], s.cases) << " | " << fixed(s.max_solid_error, 2)
          << " | " << s.collisions << " / " << s.cases << " |\n";
    }
    // Fig. 8 (error against distance: solid lines the paper's test, dashed the solid mode) and Fig. 10
    // (frame time against distance: solid lines TLDI, dashed the k-d tree); one colour per model.
    const Rgb colours[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}};
    std::vector<internal::Plot_series> fig8, fig10;
    for (std::size_t k = 0; k < summaries.size(); ++k) {
      const auto& s = summaries[k];
      const Rgb c = colours[k % 4];
      fig8.push_back({s.distance, s.error, c, false});
      fig8.push_back({s.distance, s.solid_error, c, true});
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
      estimate_radii(a);
      Tldi tldi;
      const double build = median_build_ms(a, camera, &tldi);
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
    for (std::size_t c = 0; c < reduced_poses.size(); ++c) {
      Splat_cloud b = b0;
      b.transform = reduced_poses[c].transform();
      const std::vector<Collision_result> results =
          internal::collide_for_each_variant(a, b, cam, {{rhos[main_rho], false}, {rhos[main_rho], true}}, collision);
      wrong += results[0].collides != bool(truth[c]);
      wrong_solid += results[1].collides != bool(truth[c]);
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
