// The paper's Table 2 on fandisk: pmorph dilation at d-covers 0.002 ... 0.02 against a point-based Minkowski
// sum in the style of Lien 2007, in one process, the methods run alternately at each d-cover.
//   ./build/benchmark/bench_table2 [sphere|cube|both [d-cover]] [--paper-element] [--input-spacing F]
//                                  [--literal [--literal-max-gb G]] [--write DIR]
// d-cover: the output spacing relative to the bounding-box diagonal (the paper gives no formula; see
// benchmark/README.md). Input of both methods: fandisk sampled by pmorph's mesh sampler at F of the diagonal
// (default 0.0096: ~13k points, the paper's input size; 0.002: ~300k points, bench_openvdb dilate's input);
// element scale s = 3 % of the diagonal (ball radius, cube half side). 2 threads.
// Element samples: the element's boundary at the d-cover, or with --paper-element the paper's counts (13k at
// d-cover 0.002, 669 at 0.02, interpolated on the log-log scale between them: 5,322 at 0.004, 1,634 at 0.01).
// --literal adds the paper's procedure taken literally: the superset stored in memory, then each candidate
// tested by k-d tree queries, then decimated (skipped when the stored superset would exceed G GB, default 5).
// Each method's peak memory, the point-based sums' CPU ns per candidate and pmorph's us per output point are
// printed, and after each element's table a cost model (print_cost_model) with the paper's own ratios.
// Accuracy (ball only: the exact offset of the mesh is known): |signed distance to the mesh - s| / diagonal,
// and coverage of the exact offset surface. OpenVDB (row (c)) is in bench_openvdb table2, CGAL's exact sum
// (row (b)) in bench_minkowski_nef.
#include "comparison_common.h"

#include <CGAL/Fuzzy_iso_box.h>
#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <boost/iterator/counting_iterator.hpp>

#include <array>
#include <cstdint>
#include <cstring>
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

// Resident-set peak of the process: /proc/self/status VmHWM, reset by writing 5 to /proc/self/clear_refs
// (Linux), so that each method's peak is measured alone. 0 where /proc is not available.
void reset_peak_memory() {
  if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
}

double status_gb(const char* field) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  double kb = 0;
  const std::size_t length = std::strlen(field);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, field, length) == 0) kb = std::atof(line + length);
  std::fclose(f);
  return kb / (1024.0 * 1024.0);
}

// Peak resident memory of one call above the resident memory before it, GB. A lower bound where the call
// reuses heap freed by an earlier one (glibc keeps small blocks); the literal superset's large vectors are
// fresh mappings, so its figure is the stored superset's.
template <typename F>
double peak_memory_gb(F&& f) {
  reset_peak_memory();
  const double before = status_gb("VmRSS:");
  f();
  return std::max(0.0, status_gb("VmHWM:") - before);
}

enum class Element { sphere, cube };

// The paper's element sample counts (Table 2: 13k at d-cover 0.002, 669 at 0.02), interpolated linearly in
// log(count) against log(d-cover) between them (our choice: the paper gives only the two ends), clamped outside.
std::size_t paper_element_count(double d_cover) {
  const double d = std::clamp(d_cover, 0.002, 0.02);
  const double exponent = std::log(669.0 / 13000.0) / std::log(10.0);
  return std::size_t(std::lround(13000.0 * std::pow(d / 0.002, exponent)));
}

// The element's boundary with outward normals (the sum's boundary lies in input ⊕ boundary of the element, so
// interior element samples would only be filtered out again): sampled at spacing h when count is 0, else with
// about `count` samples (the sphere exactly, the cube with the nearest 6 (n + 1)^2).
pmorph::Oriented_point_cloud element_samples(Element e, double s, double h, std::size_t count) {
  pmorph::Oriented_point_cloud b;
  if (e == Element::sphere) {  // Fibonacci sphere: about one sample per hexagonal cell of side h
    const std::size_t m =
        count > 0 ? count : std::size_t(std::ceil(4 * M_PI * s * s / (std::sqrt(3.0) / 2 * h * h)));
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (std::size_t k = 0; k < m; ++k) {
      const double z = 1 - (2 * double(k) + 1) / double(m), r = std::sqrt(1 - z * z), phi = golden * double(k);
      const Vector3 n(r * std::cos(phi), r * std::sin(phi), z);
      b.push_back(s * n, n);
    }
  } else {  // a grid of spacing <= h on each face; the edge and corner samples once per face
    const int n = count > 0 ? std::max(1, int(std::lround(std::sqrt(double(count) / 6))) - 1)
                            : int(std::ceil(2 * s / h));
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
  double filter_seconds = 0, filter_cpu = 0, decimation_seconds = 0, peak_gb = 0;
};

// The final decimation of both point-based sums: a Poisson-disk pass at the d-cover h over the survivors in
// superset order (a survivor is kept when no kept point is closer than h).
class Poisson_disk_decimation {
 public:
  explicit Poisson_disk_decimation(double h) : h_(h), grid_(h) {}
  void offer(const Vector3& x, const Vector3& normal) {
    if (grid_.any_near(x, [&](std::size_t j) { return (out_.points[j] - x).squaredNorm() < h_ * h_; })) return;
    grid_.insert(x, out_.size());
    out_.push_back(x, normal);
  }
  pmorph::Oriented_point_cloud& result() { return out_; }

 private:
  double h_;
  Hash_grid grid_;
  pmorph::Oriented_point_cloud out_;
};

// The point-based Minkowski sum (Lien 2007, as the paper describes it in Sec. 2): every element sample added to
// every input point (the superset, N x M points, streamed rather than stored), the points inside the sum removed
// (inside: strictly inside the element translated to some other input point, i.e. closer than s in the
// element's norm, Euclidean for the ball and L-infinity for the cube, or inside the shape by the point cloud's
// normals; the survivors are the outer boundary of the union of translated elements), then decimated to the
// d-cover by a Poisson-disk pass. Neighbour lists in the element's reach (sorted near to far so most interior
// candidates stop at the first test; built per input point, so memory stays O(threads x list) for dense input)
// and TBB over the input points make it efficient.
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
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      const Vector3& p = input.points[i];
      std::vector<std::pair<double, std::uint32_t>> near;
      grid.any_near(p, [&](std::size_t j) {
        const double d = (input.points[j] - p).squaredNorm();
        if (j != i && d < reach * reach) near.emplace_back(d, std::uint32_t(j));
        return false;
      });
      std::sort(near.begin(), near.end());
      for (std::size_t k = 0; k < element.size(); ++k) {
        const Vector3 x = p + element.points[k];
        bool interior = false;
        for (const auto& [dp, j] : near) {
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
        for (const auto& [dp, j] : near) {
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
  report.filter_cpu = filter.cpu;
  Poisson_disk_decimation decimation(h);
  report.decimation_seconds = timed([&] {
                                for (const pmorph::Oriented_point_cloud& c : survivors) {
                                  report.boundary += c.size();
                                  for (std::size_t k = 0; k < c.size(); ++k) decimation.offer(c.points[k], c.normals[k]);
                                }
                              }).wall;
  return std::move(decimation.result());
}

// Bytes the literal procedure stores per superset point: its position and its survivor flag (the input point
// and element sample it came from are its index / M and index % M).
constexpr double literal_bytes_per_candidate = sizeof(Vector3) + sizeof(std::uint8_t);

// The same sum done literally as the paper's Sec. 2 words it: "at each point of the input point set, all SE
// points are added to the output" (the N x M superset stored in memory), then "this superset is decimated to
// remove all the points that do not belong to the dilation". What "belong" is tested as (our choice, the same
// as point_minkowski_sum's so that the two differ only in how they are done): a candidate x = p_i + e_k is on
// the boundary of the sum when no input point lies strictly inside the element centred at x (the elements are
// symmetric, so this is "x not strictly inside the element translated to any input point"; p_i itself lies
// on x's element boundary and is excluded by the 1e-12 margin), asked of a CGAL k-d tree of the input points
// by a fuzzy sphere (ball) or iso box (cube) range query that stops at the first point found; and when it is,
// that it is not inside the shape: in front of the tangent plane of the k-d tree's nearest input point
// (Euclidean, as point_minkowski_sum). The survivors, in superset order, then go through the same Poisson-disk
// pass at the d-cover, so both sums give the same output up to ties at distance exactly s (the fingerprint
// line checks it). No neighbour lists, no near-to-far order: every candidate costs a tree descent. TBB over the
// candidates and over the superset's construction.
pmorph::Oriented_point_cloud literal_point_minkowski_sum(const pmorph::Oriented_point_cloud& input,
                                                         const pmorph::Oriented_point_cloud& element, Element kind,
                                                         double s, double h, Point_sum_report& report) {
  using Point = Kernel::Point_3;
  using Base_traits = CGAL::Search_traits_3<Kernel>;
  using Point_map = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<std::size_t, Point_map, Base_traits>;
  using Distance = CGAL::Distance_adapter<std::size_t, Point_map, CGAL::Euclidean_distance<Base_traits>>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits, Distance>;
  using Tree = Search::Tree;
  const std::size_t n = input.size(), m = element.size(), count = n * m;
  const double inside = s * (1 - 1e-12);
  std::vector<Point> sites;
  sites.reserve(n);
  for (const Vector3& p : input.points) sites.emplace_back(p.x(), p.y(), p.z());
  const Point_map point_map = CGAL::make_property_map(sites);
  const Traits traits(point_map);
  std::vector<Vector3> superset;
  std::vector<std::uint8_t> survives;
  const Timing filter = timed([&] {
    superset.resize(count);
    survives.resize(count);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      for (std::size_t k = 0; k < m; ++k) superset[i * m + k] = input.points[i] + element.points[k];
    });
    Tree tree(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(n), Tree::Splitter(),
              traits);
    tree.build();
    const Distance distance(point_map);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t c = r.begin(); c != r.end(); ++c) {
        const Vector3& x = superset[c];
        const Point q(x.x(), x.y(), x.z());
        bool interior;
        if (kind == Element::sphere) {
          interior = bool(tree.search_any_point(CGAL::Fuzzy_sphere<Traits>(q, inside, 0, traits)));
        } else {
          const Point lo(x.x() - inside, x.y() - inside, x.z() - inside);
          const Point hi(x.x() + inside, x.y() + inside, x.z() + inside);
          interior = bool(tree.search_any_point(CGAL::Fuzzy_iso_box<Traits>(lo, hi, 0, traits)));
        }
        if (interior) {
          survives[c] = 0;
          continue;
        }
        const Search nearest(tree, q, 1, 0, true, distance);
        const std::size_t j = nearest.begin()->first;
        survives[c] = (x - input.points[j]).dot(input.normals[j]) >= 0;
      }
    });
  });
  report.superset = count;
  report.filter_seconds = filter.wall;
  report.filter_cpu = filter.cpu;
  Poisson_disk_decimation decimation(h);
  report.decimation_seconds = timed([&] {
                                for (std::size_t c = 0; c < count; ++c)
                                  if (survives[c]) {
                                    ++report.boundary;
                                    decimation.offer(superset[c], element.normals[c % m]);
                                  }
                              }).wall;
  return std::move(decimation.result());
}

// One d-cover's figures for the cost model printed after each element's table.
struct Cost_row {
  double d_cover = 0, candidates = 0, paper_candidates = 0, pmorph_cpu = 0, pmorph_outputs = 0;
  double efficient_cpu = 0, efficient_ns = 0, literal_cpu = 0, literal_ns = 0;  // literal 0: not run
};

// The paper's own point-based / pmorph time ratio (its Table 2 gives the point-based sum at two d-covers only).
const char* paper_ratio(double d_cover) {
  if (std::abs(d_cover - 0.002) < 1e-9) return "120 (300 s / 2.5 s, 13k x 13k)";
  if (std::abs(d_cover - 0.02) < 1e-9) return "23 (8 s / 0.35 s, 13k x 669)";
  return "-";
}

// Cost model: a point-based sum costs about N x M candidates times c (ns per candidate: its filter's measured CPU
// time over N x M, so it includes the per-input-point neighbour lists, which dominate at small M; the decimation
// is small beside it), pmorph its output count times its CPU time per output point t_out; so the ratio is
// N M c / (outputs x t_out), and pmorph is 100x faster only against a baseline slower than
// 100 x pmorph CPU / (N M) per candidate (given at our M and at the paper's; c itself at the paper's M is
// measured by --paper-element, not extrapolated: it falls with M as the neighbour lists are amortized).
void print_cost_model(const std::vector<Cost_row>& rows) {
  std::printf("\nCost model (CPU time, 2 threads): point-based ~ N x M x c, pmorph = outputs x t_out\n\n");
  std::printf("| d-cover | N x M candidates | c efficient ns | c literal ns | pmorph t_out us | efficient / pmorph CPU | "
              "literal / pmorph CPU | c for 100x, ns | N x M at the paper's M | c for 100x at the paper's M, ns | "
              "the paper's ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Cost_row& r : rows) {
    char literal_ns[32] = "-", literal_ratio[32] = "-";
    if (r.literal_cpu > 0) {
      std::snprintf(literal_ns, sizeof literal_ns, "%.0f", r.literal_ns);
      std::snprintf(literal_ratio, sizeof literal_ratio, "%.2f", r.literal_cpu / r.pmorph_cpu);
    }
    std::printf("| %.3f | %.1fM | %.0f | %s | %.1f | %.2f | %s | %.0f | %.1fM | %.0f | %s |\n", r.d_cover,
                r.candidates / 1e6, r.efficient_ns, literal_ns, 1e6 * r.pmorph_cpu / r.pmorph_outputs,
                r.efficient_cpu / r.pmorph_cpu, literal_ratio, 100 * 1e9 * r.pmorph_cpu / r.candidates,
                r.paper_candidates / 1e6, 100 * 1e9 * r.pmorph_cpu / r.paper_candidates,
                paper_ratio(r.d_cover));
  }
  std::fflush(stdout);
}

struct Options {
  bool paper_element = false, literal = false;
  double input_spacing = 0.0096, literal_max_gb = 5;
  std::string write_dir;
};

// Fingerprint of a point set (FNV-1a over the coordinates' bits, in output order):
// the two point-based sums give the same output when their survivors and order agree.
std::uint64_t fingerprint(const pmorph::Oriented_point_cloud& c) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const Vector3& p : c.points)
    for (int a = 0; a < 3; ++a) {
      std::uint64_t bits;
      std::memcpy(&bits, &p[a], sizeof bits);
      hash = (hash ^ bits) * 1099511628211ull;
    }
  return hash;
}

void run(const Fandisk& fandisk, const pmorph::Oriented_point_cloud& samples, Element kind,
         const std::vector<double>& d_covers, const Options& options) {
  const double diagonal = fandisk.diagonal(), s = 0.03 * diagonal;
  const Point_set input = to_point_set(samples);
  const bool exact = kind == Element::sphere;
  std::vector<Vector3> reference;
  // From an independent, finer sampling: the input's own offsets p + s n are exactly pmorph's seeds, which
  // would make its coverage look perfect (p99 0.00 at d-cover 0.002).
  if (exact) reference = fandisk.reference.offset_surface_points(fandisk.sample(0.004), s, 2);
  const char* element_name = kind == Element::sphere ? "ball" : "cube";
  std::printf("\n### %s s = 3 %% of the diagonal, input %zu samples, element samples %s, 2 threads%s\n\n",
              element_name, samples.size(), options.paper_element ? "the paper's counts" : "at the d-cover",
              exact ? "" : " (no exact reference for the cube: times and sizes only)");
  std::printf("| d-cover | method | element samples | superset | boundary survivors | output | wall s | CPU s | "
              "peak memory MB | ns / candidate (CPU) | us / output point (CPU) | RMS | p99 | max | "
              "coverage p99 / max (d-covers) | point-based / pmorph wall | CPU ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  std::vector<Cost_row> cost_rows;
  for (double d : d_covers) {
    const double h = d * diagonal;
    const pmorph::Oriented_point_cloud element =
        element_samples(kind, s, h, options.paper_element ? paper_element_count(d) : 0);
    auto accuracy = [&](const std::vector<Vector3>& points) {
      if (!exact) return std::string(" | | | ");
      char b[64];
      const auto c = coverage(reference, points, h);
      std::snprintf(b, sizeof b, " | %.2f / %.2f", c.first, c.second);
      return format_stats(dilation_error(fandisk, points, s)) + b;
    };
    Oriented_points pout;
    Timing tp;
    const double pmorph_gb = peak_memory_gb([&] {
      tp = timed([&] {
        if (kind == Element::sphere) {
          pmorph::dilate<CGAL::Parallel_tag>(input, pmorph::Ball_element(s), std::back_inserter(pout),
                                             pmorph::parameters::spacing(h));
        } else {
          pmorph::dilate<CGAL::Parallel_tag>(input, pmorph::Cube_element(s), std::back_inserter(pout),
                                             pmorph::parameters::spacing(h));
        }
      });
    });
    auto print_sum = [&](const char* name, const pmorph::Oriented_point_cloud& sum, const Point_sum_report& rep,
                         const Timing& t) {
      std::printf("| %.3f | %s | %zu | %zu | %zu | %zu | %.2f (filter %.2f, decimation %.2f) | %.2f | %.0f | %.2f | "
                  "| %s | %.2f | %.2f |\n",
                  d, name, element.size(), rep.superset, rep.boundary, sum.size(), t.wall, rep.filter_seconds,
                  rep.decimation_seconds, t.cpu, 1024 * rep.peak_gb, 1e9 * rep.filter_cpu / double(rep.superset),
                  accuracy(sum.points).c_str(), t.wall / tp.wall, t.cpu / tp.cpu);
      std::fflush(stdout);
    };
    Point_sum_report rep;
    pmorph::Oriented_point_cloud sum;
    Timing tb;
    rep.peak_gb = peak_memory_gb([&] { tb = timed([&] { sum = point_minkowski_sum(samples, element, kind, s, h, rep); }); });
    print_sum("point-based (efficient)", sum, rep, tb);
    Cost_row cost;
    cost.d_cover = d;
    cost.candidates = double(rep.superset);
    cost.paper_candidates = double(samples.size()) * double(element_samples(kind, s, h, paper_element_count(d)).size());
    cost.pmorph_cpu = tp.cpu;
    cost.pmorph_outputs = double(pout.size());
    cost.efficient_cpu = tb.cpu;
    cost.efficient_ns = 1e9 * rep.filter_cpu / double(rep.superset);
    if (options.literal) {
      const double need_gb = literal_bytes_per_candidate * double(samples.size() * element.size()) / 1073741824.0;
      if (need_gb > options.literal_max_gb) {
        std::printf("| %.3f | point-based (literal) | %zu | %zu | skipped: the stored superset would take %.1f GB "
                    "(> --literal-max-gb %.1f) | | | | | | | | | | | | |\n",
                    d, element.size(), samples.size() * element.size(), need_gb, options.literal_max_gb);
      } else {
        Point_sum_report lrep;
        pmorph::Oriented_point_cloud lsum;
        Timing tl;
        lrep.peak_gb = peak_memory_gb(
            [&] { tl = timed([&] { lsum = literal_point_minkowski_sum(samples, element, kind, s, h, lrep); }); });
        print_sum("point-based (literal)", lsum, lrep, tl);
        cost.literal_cpu = tl.cpu;
        cost.literal_ns = 1e9 * lrep.filter_cpu / double(lrep.superset);
        std::printf("(literal output %s the efficient one's: %zu / %zu points, fingerprints %016llx / %016llx)\n",
                    fingerprint(lsum) == fingerprint(sum) ? "identical to" : "differs from", lsum.size(), sum.size(),
                    static_cast<unsigned long long>(fingerprint(lsum)),
                    static_cast<unsigned long long>(fingerprint(sum)));
      }
    }
    const std::vector<Vector3> ppos = positions(pout);
    std::printf("| %.3f | pmorph | - | - | - | %zu | %.2f | %.2f | %.0f | | %.2f | %s | | |\n", d, pout.size(), tp.wall,
                tp.cpu, 1024 * pmorph_gb, 1e6 * tp.cpu / double(pout.size()), accuracy(ppos).c_str());
    print_load();
    if (!options.write_dir.empty()) {
      char tag[64];
      std::snprintf(tag, sizeof tag, "%s_%.3f", element_name, d);
      pmorph::write_point_cloud(options.write_dir + "/table2_pointsum_" + tag + ".ply", sum);
      pmorph::write_point_cloud(options.write_dir + "/table2_pmorph_" + tag + ".ply", to_cloud(pout));
    }
    cost_rows.push_back(cost);
  }
  print_cost_model(cost_rows);
}

// Removes `--name` (flag) or `--name VALUE` from args; returns whether it was there.
bool take_option(std::vector<std::string>& args, const std::string& name, std::string* value) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] != name) continue;
    const std::size_t width = value ? 2 : 1;
    if (value) {
      if (i + 1 >= args.size()) return false;
      *value = args[i + 1];
    }
    args.erase(args.begin() + std::ptrdiff_t(i), args.begin() + std::ptrdiff_t(i + width));
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  Options options;
  std::string value;
  if (take_option(args, "--write", &value)) options.write_dir = value;
  options.paper_element = take_option(args, "--paper-element", nullptr);
  options.literal = take_option(args, "--literal", nullptr);
  if (take_option(args, "--input-spacing", &value)) options.input_spacing = std::atof(value.c_str());
  if (take_option(args, "--literal-max-gb", &value)) options.literal_max_gb = std::atof(value.c_str());
  const std::string what = args.empty() ? "both" : args[0];
  if ((what != "sphere" && what != "cube" && what != "both") || args.size() > 2 || !(options.input_spacing > 0)) {
    std::fprintf(stderr,
                 "usage: bench_table2 [sphere|cube|both [d-cover]] [--paper-element] [--input-spacing F] "
                 "[--literal [--literal-max-gb G]] [--write DIR]\n");
    return 2;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  const Fandisk fandisk;
  pmorph::Oriented_point_cloud samples;
  const Timing ts = timed([&] { samples = fandisk.sample(options.input_spacing); });
  std::printf("fandisk: diagonal %.6g, input %zu samples (pmorph mesh sampler, spacing %.3g %% of the diagonal, "
              "%.1f s, not counted)\n",
              fandisk.diagonal(), samples.size(), 100 * options.input_spacing, ts.wall);
  print_load();
  std::vector<double> d_covers{0.002, 0.004, 0.01, 0.02};
  if (args.size() > 1) d_covers = {std::atof(args[1].c_str())};
  if (what != "cube") run(fandisk, samples, Element::sphere, d_covers, options);
  if (what != "sphere") run(fandisk, samples, Element::cube, d_covers, options);
  return 0;
}
