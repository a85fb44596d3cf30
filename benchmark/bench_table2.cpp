// The paper's Table 2 on fandisk: pmorph dilation at d-covers 0.002 ... 0.02 against a point-based Minkowski
// sum in the style of Lien 2007, in one process, the two run alternately at each d-cover.
//   ./build/benchmark/bench_table2 [sphere|cube|both [d-cover]] [--write DIR]   (one d-cover only when given)
// d-cover: the output spacing relative to the bounding-box diagonal (the paper gives no formula; see
// benchmark/README.md). Input of both methods: fandisk sampled by pmorph's mesh sampler to ~13k points (the
// paper's input size); element scale s = 3 % of the diagonal (ball radius, cube half side). 2 threads.
// Accuracy (ball only: the exact offset of the mesh is known): |signed distance to the mesh - s| / diagonal,
// and coverage of the exact offset surface. OpenVDB (row (c)) is in bench_openvdb table2, CGAL's exact sum
// (row (b)) in bench_minkowski_nef.
#include "comparison_common.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cstdint>
#include <unordered_map>

using namespace pmorph_bench;

namespace {

// Sparse grid of point indices, cell `cell`.
class Hash_grid {
 public:
  explicit Hash_grid(double cell) : cell_(cell) {}
  std::int64_t key(const Vector3& p) const { return cell_key(coords(p)); }
  std::array<std::int64_t, 3> coords(const Vector3& p) const {
    return {std::int64_t(std::floor(p.x() / cell_)), std::int64_t(std::floor(p.y() / cell_)),
            std::int64_t(std::floor(p.z() / cell_))};
  }
  static std::int64_t cell_key(const std::array<std::int64_t, 3>& c) {
    return (c[0] & 0x1fffff) | ((c[1] & 0x1fffff) << 21) | ((c[2] & 0x1fffff) << 42);
  }
  void insert(const Vector3& p, std::size_t index) { cells_[key(p)].push_back(index); }
  // Calls f(index) for every index in the 27 cells around p until f returns true; returns whether it did.
  template <typename F>
  bool any_near(const Vector3& p, F&& f) const {
    const auto c = coords(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(cell_key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second)
            if (f(i)) return true;
        }
    return false;
  }

 private:
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

enum class Element { sphere, cube };

// The element's boundary sampled at spacing h, with outward normals (the sum's boundary lies in
// input ⊕ boundary of the element, so interior element samples would only be filtered out again).
pmorph::Oriented_point_cloud element_samples(Element e, double s, double h) {
  pmorph::Oriented_point_cloud b;
  if (e == Element::sphere) {  // Fibonacci sphere: about one sample per hexagonal cell of side h
    const std::size_t m = std::size_t(std::ceil(4 * M_PI * s * s / (std::sqrt(3.0) / 2 * h * h)));
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (std::size_t k = 0; k < m; ++k) {
      const double z = 1 - (2 * double(k) + 1) / double(m), r = std::sqrt(1 - z * z), phi = golden * double(k);
      const Vector3 n(r * std::cos(phi), r * std::sin(phi), z);
      b.push_back(s * n, n);
    }
  } else {  // a grid of spacing <= h on each face; the edge and corner samples once per face
    const int n = int(std::ceil(2 * s / h));
    for (int axis = 0; axis < 3; ++axis)
      for (int side = -1; side <= 1; side += 2)
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= n; ++j) {
            Vector3 p, normal = Vector3::Zero();
            p[axis] = side * s;
            p[(axis + 1) % 3] = -s + 2 * s * i / n;
            p[(axis + 2) % 3] = -s + 2 * s * j / n;
            normal[axis] = side;
            b.push_back(p, normal);
          }
  }
  return b;
}

struct Point_sum_report {
  std::size_t superset = 0, boundary = 0;
  double filter_seconds = 0, decimation_seconds = 0;
};

// The point-based Minkowski sum (Lien 2007, as the paper describes it in Sec. 2): every element sample added to
// every input point (the superset, N x M points, streamed rather than stored), the points inside the sum removed
// (inside: strictly inside the element translated to some other input point, i.e. closer than s in the
// element's norm, Euclidean for the ball and L-infinity for the cube, or inside the shape by the point cloud's
// normals; the survivors are the outer boundary of the union of translated elements), then decimated to the d-cover by a Poisson-disk pass (a survivor is kept
// when no kept point is closer than h, in input order). Neighbour lists in the element's reach (sorted near to
// far so most interior candidates stop at the first test) and TBB over the input points make it efficient.
pmorph::Oriented_point_cloud point_minkowski_sum(const pmorph::Oriented_point_cloud& input,
                                                 const pmorph::Oriented_point_cloud& element, Element kind, double s,
                                                 double h, Point_sum_report& report) {
  const std::size_t n = input.size();
  const double reach = kind == Element::sphere ? 2 * s : 2 * std::sqrt(3.0) * s;
  const double inside = s * (1 - 1e-12);
  std::vector<pmorph::Oriented_point_cloud> survivors(n);
  const Timing filter = timed([&] {
    Hash_grid grid(reach);
    for (std::size_t i = 0; i < n; ++i) grid.insert(input.points[i], i);
    std::vector<std::vector<std::uint32_t>> neighbours(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      const Vector3& p = input.points[i];
      std::vector<std::pair<double, std::uint32_t>> near;
      grid.any_near(p, [&](std::size_t j) {
        const double d = (input.points[j] - p).squaredNorm();
        if (j != i && d < reach * reach) near.emplace_back(d, std::uint32_t(j));
        return false;
      });
      std::sort(near.begin(), near.end());
      for (const auto& [d, j] : near) neighbours[i].push_back(j);
    });
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      const Vector3& p = input.points[i];
      for (std::size_t k = 0; k < element.size(); ++k) {
        const Vector3 x = p + element.points[k];
        bool interior = false;
        for (std::uint32_t j : neighbours[i]) {
          const Vector3 d = x - input.points[j];
          if (kind == Element::sphere ? d.squaredNorm() < inside * inside : d.cwiseAbs().maxCoeff() < inside) {
            interior = true;
            break;
          }
        }
        if (interior) continue;
        // Inside the shape itself (the sum covers it too): behind the tangent plane of the nearest sample, the
        // point cloud's inside test (it is p for the ball: every other sample is at least s away).
        std::size_t nearest = i;
        double best = (x - p).squaredNorm();
        for (std::uint32_t j : neighbours[i]) {
          const double d = (x - input.points[j]).squaredNorm();
          if (d < best) best = d, nearest = j;
        }
        if ((x - input.points[nearest]).dot(input.normals[nearest]) < 0) continue;
        survivors[i].push_back(x, element.normals[k]);
      }
    });
  });
  report.superset = n * element.size();
  report.filter_seconds = filter.wall;
  pmorph::Oriented_point_cloud out;
  const Timing decimation = timed([&] {
    Hash_grid grid(h);
    for (const pmorph::Oriented_point_cloud& c : survivors) {
      report.boundary += c.size();
      for (std::size_t k = 0; k < c.size(); ++k) {
        const Vector3& x = c.points[k];
        if (grid.any_near(x, [&](std::size_t j) { return (out.points[j] - x).squaredNorm() < h * h; })) continue;
        grid.insert(x, out.size());
        out.push_back(x, c.normals[k]);
      }
    }
  });
  report.decimation_seconds = decimation.wall;
  return out;
}

void run(const Fandisk& fandisk, const pmorph::Oriented_point_cloud& samples, Element kind,
         const std::vector<double>& d_covers, const std::string& write_dir) {
  const double diagonal = fandisk.diagonal(), s = 0.03 * diagonal;
  const Point_set input = to_point_set(samples);
  const bool exact = kind == Element::sphere;
  std::vector<Vector3> reference;
  // From an independent, finer sampling: the input's own offsets p + s n are exactly pmorph's seeds, which
  // would make its coverage look perfect (p99 0.00 at d-cover 0.002).
  if (exact) reference = fandisk.reference.offset_surface_points(fandisk.sample(0.004), s, 2);
  const char* element_name = kind == Element::sphere ? "ball" : "cube";
  std::printf("\n### %s s = 3 %% of the diagonal, input %zu samples, 2 threads%s\n\n", element_name, samples.size(),
              exact ? "" : " (no exact reference for the cube: times and sizes only)");
  std::printf("| d-cover | method | element samples | superset | boundary survivors | output | wall s | CPU s | "
              "RMS | p99 | max | coverage p99 / max (d-covers) | point-based / pmorph wall |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (double d : d_covers) {
    const double h = d * diagonal;
    const pmorph::Oriented_point_cloud element = element_samples(kind, s, h);
    Point_sum_report rep;
    pmorph::Oriented_point_cloud sum;
    const Timing tb = timed([&] { sum = point_minkowski_sum(samples, element, kind, s, h, rep); });
    Oriented_points pout;
    const Timing tp = timed([&] {
      if (kind == Element::sphere) {
        pmorph::dilate<CGAL::Parallel_tag>(input, pmorph::Ball_element(s), std::back_inserter(pout),
                                           pmorph::parameters::spacing(h));
      } else {
        pmorph::dilate<CGAL::Parallel_tag>(input, pmorph::Cube_element(s), std::back_inserter(pout),
                                           pmorph::parameters::spacing(h));
      }
    });
    const std::vector<Vector3> ppos = positions(pout);
    std::string eb = " | | ", ep = " | | ", cb, cp;
    if (exact) {
      eb = format_stats(dilation_error(fandisk, sum.points, s));
      ep = format_stats(dilation_error(fandisk, ppos, s));
      char b[64];
      auto c = coverage(reference, sum.points, h);
      std::snprintf(b, sizeof b, "%.2f / %.2f", c.first, c.second);
      cb = b;
      c = coverage(reference, ppos, h);
      std::snprintf(b, sizeof b, "%.2f / %.2f", c.first, c.second);
      cp = b;
    }
    std::printf("| %.3f | point-based | %zu | %zu | %zu | %zu | %.2f (filter %.2f, decimation %.2f) | %.2f | %s | %s | |\n",
                d, element.size(), rep.superset, rep.boundary, sum.size(), tb.wall, rep.filter_seconds,
                rep.decimation_seconds, tb.cpu, eb.c_str(), cb.c_str());
    std::printf("| %.3f | pmorph | - | - | - | %zu | %.2f | %.2f | %s | %s | %.2f |\n", d, pout.size(), tp.wall, tp.cpu,
                ep.c_str(), cp.c_str(), tb.wall / tp.wall);
    std::fflush(stdout);
    if (!write_dir.empty()) {
      char tag[64];
      std::snprintf(tag, sizeof tag, "%s_%.3f", element_name, d);
      pmorph::write_point_cloud(write_dir + "/table2_pointsum_" + tag + ".ply", sum);
      pmorph::write_point_cloud(write_dir + "/table2_pmorph_" + tag + ".ply", to_cloud(pout));
    }
  }
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) std::printf("(load average at this point: %.2f %.2f %.2f)\n", load[0], load[1], load[2]);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const std::string write_dir = take_write_option(args);
  const std::string what = args.empty() ? "both" : args[0];
  if (what != "sphere" && what != "cube" && what != "both") {
    std::fprintf(stderr, "usage: bench_table2 [sphere|cube|both [d-cover]] [--write DIR]\n");
    return 2;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  const Fandisk fandisk;
  const pmorph::Oriented_point_cloud samples = fandisk.sample(0.0096);  // ~13k points, the paper's input size
  std::printf("fandisk: diagonal %.6g, input %zu samples (pmorph mesh sampler, spacing 0.96 %% of the diagonal)\n",
              fandisk.diagonal(), samples.size());
  std::vector<double> d_covers{0.002, 0.004, 0.01, 0.02};
  if (args.size() > 1) d_covers = {std::atof(args[1].c_str())};
  if (what != "cube") run(fandisk, samples, Element::sphere, d_covers, write_dir);
  if (what != "sphere") run(fandisk, samples, Element::cube, d_covers, write_dir);
  return 0;
}
