// Cancellation latency (issue 6 §3: a callback returning false stops the operation within 100 ms).
//   ./build/benchmark/bench_cancellation [points [ops...]]     (default 1000000, every operation)
//
// For every long public operation on a large input: one uncancelled run (its duration, the number of
// callback calls and the longest gap between two polls, the start and the end counting as polls), then runs
// whose callback starts returning false at 5 %, 30 % and 70 % of that duration and at the k-th call
// (k = half the calls of the uncancelled run). Per cancelled run: the latency from the first false to the
// function's return (or throw), and from the requested moment (t = 5 %... of the duration: a SIGINT arrives
// then) to the return, which adds the wait for the next poll. The worst of each is printed.
// Wall-clock figures include what the scheduler gave to other processes; the CPU columns (process CPU time,
// all threads) are the work done, the figure to read on a loaded machine.
// Inputs: a Fibonacci sphere of `points` points with exact normals (written as binary PLY and XYZ, read back
// without normals for the estimation), a torus mesh of about `points` vertices (OFF, OBJ, binary STL).
#include <pmorph/collision/collide.h>
#include <pmorph/collision/tldi.h>
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/morphology/close.h>
#include <pmorph/morphology/dilate.h>
#include <pmorph/morphology/erode.h>
#include <pmorph/morphology/morphology_sequence.h>
#include <pmorph/morphology/open.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/pss/project_points.h>
#include <pmorph/render/render_points.h>
#include <pmorph/sampling/mesh_sampling.h>
#include <pmorph/sampling/morphological_sampler.h>
#include <pmorph/structuring_element/structuring_element.h>

#include "comparison_common.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace pmorph;
using Clock = std::chrono::steady_clock;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Pwn = std::pair<K::Point_3, K::Vector_3>;
using Pwn_point_map = CGAL::First_of_pair_property_map<Pwn>;
using Pwn_normal_map = CGAL::Second_of_pair_property_map<Pwn>;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU time of the process (all threads): on a loaded machine the wall-clock latency includes the time the
// scheduler gave to others; this is the work the operation still did.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

Oriented_point_cloud fibonacci_sphere(std::size_t n, double r = 1) {
  Oriented_point_cloud cloud;
  cloud.reserve(n);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1 - 2 * (double(i) + 0.5) / double(n), s = std::sqrt(1 - z * z), a = golden * double(i);
    const Vector3 u(s * std::cos(a), s * std::sin(a), z);
    cloud.push_back(r * u, u);
  }
  return cloud;
}

// A torus (R = 1, r = 0.35) as an nu x nv quad grid split into triangles.
Triangle_soup torus(std::size_t vertices) {
  const auto nv = std::size_t(std::sqrt(double(vertices) / 3)), nu = 3 * nv;
  Triangle_soup soup;
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * double(i) / double(nu), v = 2 * M_PI * double(j) / double(nv);
      soup.vertices.emplace_back((1 + 0.35 * std::cos(v)) * std::cos(u), (1 + 0.35 * std::cos(v)) * std::sin(u),
                                 0.35 * std::sin(v));
    }
  auto id = [&](std::size_t i, std::size_t j) { return (i % nu) * nv + (j % nv); };
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      soup.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return soup;
}

void write_mesh_files(const Triangle_soup& soup, const std::string& stem) {
  {
    std::ofstream off(stem + ".off");
    off << "OFF\n" << soup.vertices.size() << ' ' << soup.triangles.size() << " 0\n";
    char line[128];
    for (const Vector3& p : soup.vertices) {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p.x(), p.y(), p.z());
      off << line;
    }
    for (const auto& t : soup.triangles) off << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  {
    std::ofstream obj(stem + ".obj");
    char line[128];
    for (const Vector3& p : soup.vertices) {
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
      obj << line;
    }
    for (const auto& t : soup.triangles) obj << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  {
    std::ofstream stl(stem + ".stl", std::ios::binary);
    const std::string header(80, ' ');
    stl.write(header.data(), 80);
    const auto n = std::uint32_t(soup.triangles.size());
    stl.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : soup.triangles) {
      float record[12] = {0, 0, 0};
      for (int v = 0; v < 3; ++v)
        for (int c = 0; c < 3; ++c) record[3 + 3 * v + c] = float(soup.vertices[t[std::size_t(v)]][c]);
      stl.write(reinterpret_cast<const char*>(record), 48);
      const std::uint16_t attributes = 0;
      stl.write(reinterpret_cast<const char*>(&attributes), 2);
    }
  }
}

/// One run under a callback: when it first said false, when the function returned, the poll times.
struct Probe {
  Clock::time_point start;
  double cut_seconds = -1;  // start returning false at this time (< 0: never)
  long cut_call = -1;       // ... or at this call (< 0: never)
  std::mutex mutex;
  long calls = 0;
  double first_false = -1, cpu_at_false = 0;
  double last_poll = 0, max_gap = 0;
  double cpu_start = 0, last_poll_cpu = 0, max_gap_cpu = 0;
  double last_fraction = -2, gap_from = 0, gap_to = 0;  // the fractions reported around the longest gap (-2: the start)

  Progress_callback callback() {
    return [this](double fraction) {
      const std::lock_guard<std::mutex> lock(mutex);
      const double t = seconds_since(start), cpu = process_cpu_seconds();
      if (t - last_poll > max_gap) {
        gap_from = last_fraction;
        gap_to = fraction;
      }
      last_fraction = fraction;
      max_gap = std::max(max_gap, t - last_poll);
      max_gap_cpu = std::max(max_gap_cpu, cpu - last_poll_cpu);
      last_poll = t;
      last_poll_cpu = cpu;
      ++calls;
      if (first_false >= 0) return false;
      if ((cut_seconds >= 0 && t >= cut_seconds) || (cut_call >= 0 && calls >= cut_call)) {
        first_false = t;
        cpu_at_false = process_cpu_seconds();
        return false;
      }
      return true;
    };
  }
};

/// `run(callback)` returns true when it completed, false when it reported cancellation (or throws
/// Operation_cancelled).
using Operation = std::function<bool(const Progress_callback&)>;

struct Row {
  std::string name, input;
  double duration = 0, max_gap = 0, max_gap_cpu = 0, worst_after_false = 0, worst_after_request = 0, worst_cpu_after_false = 0;
  long calls = 0;
  int cancelled_runs = 0, runs = 0;
};

bool run_probe(const Operation& op, Probe& probe, double& end, double* cpu_end = nullptr) {
  probe.start = Clock::now();
  probe.cpu_start = probe.last_poll_cpu = process_cpu_seconds();
  bool completed = true;
  try {
    completed = op(probe.callback());
  } catch (const Operation_cancelled&) {
    completed = false;
  }
  end = seconds_since(probe.start);
  const double cpu = process_cpu_seconds();
  if (cpu_end) *cpu_end = cpu;
  if (end - probe.last_poll > probe.max_gap) {
    probe.gap_from = probe.last_fraction;
    probe.gap_to = -1;  // the return
  }
  probe.max_gap = std::max(probe.max_gap, end - probe.last_poll);
  probe.max_gap_cpu = std::max(probe.max_gap_cpu, cpu - probe.last_poll_cpu);
  return completed;
}

Row measure(const std::string& name, const std::string& input, const Operation& op) {
  Row row;
  row.name = name;
  row.input = input;
  {
    Probe probe;
    double end = 0;
    if (!run_probe(op, probe, end)) std::printf("  %s: the uncancelled run reported a cancellation\n", name.c_str());
    row.duration = end;
    row.calls = probe.calls;
    row.max_gap = probe.max_gap;
    row.max_gap_cpu = probe.max_gap_cpu;
    std::fprintf(stderr, "%s: %.3f s, %ld calls, max gap %.1f ms (CPU %.1f ms), between the reports %g and %g (-2: the start, -1: the return)\n",
                 name.c_str(), row.duration, row.calls, 1e3 * row.max_gap, 1e3 * row.max_gap_cpu, probe.gap_from,
                 probe.gap_to);
  }
  auto cancelled_run = [&](double cut_seconds, long cut_call) {
    Probe probe;
    probe.cut_seconds = cut_seconds;
    probe.cut_call = cut_call;
    double end = 0, cpu_end = 0;
    const bool completed = run_probe(op, probe, end, &cpu_end);
    ++row.runs;
    if (probe.first_false < 0) return;  // ended before the cut
    if (completed) {
      std::printf("  %s: completed after its callback returned false at %.3f s\n", name.c_str(), probe.first_false);
      return;
    }
    ++row.cancelled_runs;
    row.worst_after_false = std::max(row.worst_after_false, end - probe.first_false);
    row.worst_cpu_after_false = std::max(row.worst_cpu_after_false, cpu_end - probe.cpu_at_false);
    const double requested = cut_seconds >= 0 ? cut_seconds : probe.first_false;
    row.worst_after_request = std::max(row.worst_after_request, end - requested);
  };
  for (double f : {0.05, 0.3, 0.7}) cancelled_run(f * row.duration, -1);
  if (row.calls >= 2) cancelled_run(-1, row.calls / 2);
  return row;
}

std::vector<Pwn> to_pwn(const Oriented_point_cloud& cloud) {
  std::vector<Pwn> pwn;
  pwn.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vector3 &p = cloud.points[i], &n = cloud.normals[i];
    pwn.emplace_back(K::Point_3(p.x(), p.y(), p.z()), K::Vector_3(n.x(), n.y(), n.z()));
  }
  return pwn;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::size_t(std::atof(argv[1])) : 1000000;
  std::set<std::string> only;
  for (int i = 2; i < argc; ++i) only.insert(argv[i]);
  // An operation runs when no name is given or one of the names is a prefix of its name ("read", "dilate").
  auto wanted = [&](const std::string& name) {
    return only.empty() || std::any_of(only.begin(), only.end(), [&](const std::string& o) { return name.rfind(o, 0) == 0; });
  };
  pmorph_bench::print_load();

  const std::string dir =
      (std::filesystem::temp_directory_path() / ("pmorph_bench_cancellation_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  const Oriented_point_cloud sphere = fibonacci_sphere(n);
  const std::string ply = dir + "/sphere.ply", xyz = dir + "/sphere.xyz", bare = dir + "/bare.xyz";
  write_point_cloud(ply, sphere);
  write_point_cloud(xyz, sphere);
  {
    Oriented_point_cloud points_only;
    points_only.points = sphere.points;
    write_point_cloud(bare, points_only);
  }
  const Triangle_soup mesh = torus(n);
  write_mesh_files(mesh, dir + "/torus");
  const std::string count = std::to_string(n / 1000) + "k pts";
  const std::string mesh_size =
      std::to_string(mesh.vertices.size() / 1000) + "k v, " + std::to_string(mesh.triangles.size() / 1000) + "k t";

  std::vector<Row> rows;
  auto add = [&](const std::string& name, const std::string& input, const Operation& op) {
    if (wanted(name)) rows.push_back(measure(name, input, op));
  };
  Read_options no_estimation;
  no_estimation.estimate_normals = false;
  add("read_point_cloud ply", count + " binary", [&](const Progress_callback& cb) {
    Read_options o = no_estimation;
    o.callback = cb;
    return !read_point_cloud(ply, o).empty();
  });
  add("read_point_cloud xyz", count + " + normals", [&](const Progress_callback& cb) {
    Read_options o = no_estimation;
    o.callback = cb;
    return !read_point_cloud(xyz, o).empty();
  });
  for (const char* ext : {"off", "obj", "stl"})
    add(std::string("read_triangle_soup ") + ext, mesh_size,
        [&, ext](const Progress_callback& cb) { return !read_triangle_soup(dir + "/torus." + ext, cb).triangles.empty(); });
  add("read_point_cloud xyz + normals", count, [&](const Progress_callback& cb) {
    Read_options o;
    o.callback = cb;
    return !read_point_cloud(bare, o).empty();
  });
  add("estimate_and_orient_normals", count, [&](const Progress_callback& cb) {
    Oriented_point_cloud c;
    c.points = sphere.points;
    estimate_and_orient_normals(c, 18, cb);
    return true;
  });
  add("make_point_set_surface apss", count, [&](const Progress_callback& cb) {
    Pss_parameters p;
    p.callback = cb;
    return make_point_set_surface(Surface_kind::apss, sphere, p) != nullptr;
  });
  add("make_point_set_surface per-point", count, [&](const Progress_callback& cb) {
    Pss_parameters p;
    p.per_point_radii = true;
    p.callback = cb;
    return make_point_set_surface(Surface_kind::apss, sphere, p) != nullptr;
  });
  std::unique_ptr<Point_set_surface> surface;
  if (wanted("project_points")) {
    surface = make_point_set_surface(Surface_kind::apss, sphere, Pss_parameters());
    add("project_points", count, [&](const Progress_callback& cb) {
      std::vector<Surface_projection> out;
      return project_points<CGAL::Parallel_if_available_tag>(sphere.points, *surface, std::back_inserter(out),
                                                             CGAL::parameters::callback(cb));
    });
  }
  // The mesh sampler at a spacing giving about n samples.
  const double mesh_area = 4 * M_PI * M_PI * 1 * 0.35;
  add("sample_triangle_soup", mesh_size + " -> " + count, [&](const Progress_callback& cb) {
    Mesh_sampling_options o;
    o.spacing = std::sqrt(2 * mesh_area / (std::sqrt(3.0) * double(n)));
    o.callback = cb;
    return !sample_triangle_soup(mesh, o).empty();
  });
  // Morphology on a smaller sphere (its output is denser than its input): about n / 10 points, element 0.05.
  const Oriented_point_cloud small = fibonacci_sphere(std::max<std::size_t>(1000, n / 10));
  const std::vector<Pwn> small_pwn = to_pwn(small);
  const std::string small_count = std::to_string(small.size() / 1000) + "k pts, ball 0.05";
  auto np = [&](const Progress_callback& cb) {
    return CGAL::parameters::point_map(Pwn_point_map()).normal_map(Pwn_normal_map()).callback(cb);
  };
  // dilate ... open: the same call (input, element, maps) through each public function.
  auto morphology = [&](const std::string& name, auto operation) {
    add(name, small_count, [&, operation](const Progress_callback& cb) {
      std::vector<Pwn> out;
      return operation(small_pwn, Ball_element(0.05), std::back_inserter(out), np(cb)).status ==
             Morphology_status::success;
    });
  };
  morphology("dilate", [](const auto&... a) { return dilate<CGAL::Parallel_if_available_tag>(a...); });
  morphology("erode", [](const auto&... a) { return erode<CGAL::Parallel_if_available_tag>(a...); });
  morphology("close", [](const auto&... a) { return close<CGAL::Parallel_if_available_tag>(a...); });
  morphology("open", [](const auto&... a) { return open<CGAL::Parallel_if_available_tag>(a...); });
  add("sequence dilate,erode,dilate", small_count, [&](const Progress_callback& cb) {
    Morphology_sequence_parameters p;
    p.callback = cb;
    Morphological_samples out;
    const Morphology_sequence steps = {{Morphology_operation::dilation, Ball_element(0.05)},
                                       {Morphology_operation::erosion, Ball_element(0.05)},
                                       {Morphology_operation::dilation, Ball_element(0.05)}};
    return apply_morphology_sequence(small, steps, p, out).status == Morphology_status::success;
  });
  // The rasterizer's users on the whole sphere, splats of twice the mean spacing.
  Camera camera;
  camera.eye = Vector3(0, 0, 3);
  Splat_cloud splats;
  splats.points = sphere.points;
  splats.radius = 2 * std::sqrt(4 * M_PI / double(n));
  add("build_tldi", count + ", 1024^2", [&](const Progress_callback& cb) {
    return build_tldi(splats, camera, std::numeric_limits<std::size_t>::max(), true, nullptr, cb).total_layers() > 0;
  });
  add("collide", count + " vs " + count, [&](const Progress_callback& cb) {
    Splat_cloud moved = splats;
    moved.transform = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0};
    Collision_options options;
    options.callback = cb;
    return collide(splats, moved, camera, options).collides;
  });
  add("render_points", count + ", 1024^2", [&](const Progress_callback& cb) {
    Render_cloud c;
    c.cloud = &sphere;
    c.radius = splats.radius;
    Render_options options;
    options.callback = cb;
    return !render_points({c}, camera, options).pixels.empty();
  });
  add("render_points, estimated radii", count + ", 1024^2", [&](const Progress_callback& cb) {
    Render_cloud c;
    c.cloud = &sphere;
    Render_options options;
    options.callback = cb;
    return !render_points({c}, camera, options).pixels.empty();
  });

  std::printf("\n| operation | input | normal duration s | callback calls | max gap between polls ms (CPU ms) | cancelled runs | worst latency after false ms (CPU ms) | worst latency after request ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %s | %.3f | %ld | %.1f (%.1f) | %d/%d | %.1f (%.1f) | %.1f |\n", r.name.c_str(), r.input.c_str(),
                r.duration, r.calls, 1e3 * r.max_gap, 1e3 * r.max_gap_cpu, r.cancelled_runs, r.runs, 1e3 * r.worst_after_false,
                1e3 * r.worst_cpu_after_false, 1e3 * r.worst_after_request);
  }
  pmorph_bench::print_load();
  std::filesystem::remove_all(dir);
  return 0;
}
