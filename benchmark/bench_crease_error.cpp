// Where the ball dilation of fandisk sampled from the mesh errs (Table 2 (c), benchmark/README.md):
//   bench_crease_error [d [ratio [sharp_edge_angle [surface [scale]]]]]
// pmorph::dilate by a ball of 3 % of the diagonal at spacing d (default 0.002) of the diagonal, from the mesh
// sampled by the stratified sampler at ratio x d (default 2/3), with the sharp edges above sharp_edge_angle
// degrees sampled too (default 0: not), point set surface `surface` (apss, spss, imls, rimls; default apss) of
// `scale` x its default support (default 1), 2 threads. The error of each output point x (|signed distance to
// the mesh - s|) is binned by the distance of x's closest mesh point to the nearest edge of dihedral angle
// above 30 degrees and by that edge's kind (convex or concave); per bin the share of the squared error and,
// for the cause, the signed distance to the mesh of the ball's centre c = x - s n (the point set surface's
// error where c was taken from it) and how often c is an input sample.
#include "comparison_common.h"

#include <pmorph/mean_spacing.h>
#include <pmorph/pss/point_set_surface.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <tbb/global_control.h>

#include <map>

using namespace pmorph_bench;

namespace {

using Segment = Kernel::Segment_3;
using Segment_tree = CGAL::AABB_tree<
    CGAL::AABB_traits<Kernel, CGAL::AABB_segment_primitive<Kernel, std::vector<Segment>::const_iterator>>>;
using Face_tree = CGAL::AABB_tree<
    CGAL::AABB_traits<Kernel, CGAL::AABB_face_graph_triangle_primitive<pmorph::Triangle_mesh>>>;

constexpr double pi = 3.14159265358979323846;
constexpr double crease_angle = 30;  // degrees: the edges the error is binned by

struct Creases {
  std::vector<Segment> edges;
  std::vector<bool> convex;
};

// The edges of dihedral angle above crease_angle; convex when the far vertex of the second face lies behind
// the first face's plane.
Creases find_creases(const pmorph::Triangle_mesh& mesh) {
  Creases c;
  for (const auto e : mesh.edges()) {
    if (mesh.is_border(e)) continue;
    const auto h0 = mesh.halfedge(e), h1 = mesh.opposite(h0);
    const auto n0 = CGAL::Polygon_mesh_processing::compute_face_normal(mesh.face(h0), mesh);
    const auto n1 = CGAL::Polygon_mesh_processing::compute_face_normal(mesh.face(h1), mesh);
    if (!(n0 * n1 < std::cos(crease_angle * pi / 180))) continue;
    const auto& a = mesh.point(mesh.source(h0));
    c.edges.emplace_back(a, mesh.point(mesh.target(h0)));
    c.convex.push_back((mesh.point(mesh.target(mesh.next(h1))) - a) * n0 < 0);
  }
  return c;
}

struct Bin {
  std::vector<double> errors;  // |e| / diagonal
  double sum_squares = 0, sum_signed = 0, sum_centre_distance = 0;
  std::size_t centre_is_sample = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const double d = argc > 1 ? std::atof(argv[1]) : 0.002;
  const double ratio = argc > 2 ? std::atof(argv[2]) : 2.0 / 3.0;
  const double sharp_edge_angle = argc > 3 ? std::atof(argv[3]) : 0;
  const pmorph::Surface_kind kind = pmorph::surface_kind_from_string(argc > 4 ? argv[4] : "apss");
  const double scale = argc > 5 ? std::atof(argv[5]) : 1;
  if (!(d > 0 && ratio > 0 && scale > 0)) {
    std::fprintf(stderr, "usage: bench_crease_error [d [ratio [sharp_edge_angle [surface [scale]]]]]\n");
    return 2;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  const Fandisk fandisk;
  const double diagonal = fandisk.diagonal(), s = 0.03 * diagonal, h = d * diagonal;
  const Creases creases = find_creases(fandisk.mesh);
  std::size_t convex = 0;
  for (const bool c : creases.convex) convex += c;
  std::printf("fandisk: %zu edges above %g degrees (%zu convex)\n", creases.edges.size(), crease_angle, convex);
  Segment_tree crease_tree(creases.edges.cbegin(), creases.edges.cend());
  crease_tree.accelerate_distance_queries();
  Face_tree face_tree(faces(fandisk.mesh).first, faces(fandisk.mesh).second, fandisk.mesh);
  face_tree.accelerate_distance_queries();

  pmorph::Mesh_sampling_options options;
  options.spacing_fraction = d * ratio;
  options.method = pmorph::Mesh_sampling_method::stratified;
  options.sharp_edge_angle = sharp_edge_angle;
  pmorph::Mesh_sampling_report sampling;
  pmorph::Oriented_point_cloud samples;
  const Timing ts = timed([&] { samples = pmorph::sample_triangle_mesh(fandisk.mesh, options, &sampling); });
  const Point_set input = to_point_set(samples);
  const double support = pmorph::default_pss_scale(samples.points);
  std::printf("input: %zu samples (%zu on sharp edges) in %.3f s wall, %.3f s CPU; %s support %.4g of the diagonal "
              "x %g\n",
              samples.size(), sampling.sharp_edge_samples, ts.wall, ts.cpu, pmorph::to_string(kind).c_str(),
              support / diagonal, scale);

  Oriented_points out;
  const auto np = pmorph::parameters::pss_scale(scale * support, pmorph::parameters::surface_kind(kind, pmorph::parameters::spacing(h)));
  const Timing t = timed([&] { pmorph::dilate<CGAL::Parallel_tag>(input, pmorph::Ball_element(s), std::back_inserter(out), np); });
  const std::vector<Vector3> points = positions(out);
  const Error_stats all = dilation_error(fandisk, points, s);
  std::printf("dilation: %zu points, %.2f s wall, %.2f s CPU; RMS %.3e, p99 %.3e, max %.3e\n\n", out.size(), t.wall,
              t.cpu, all.rms, all.p99, all.max);

  const Nearest_distance nearest_sample(samples.points);
  const double bounds[] = {0.25, 0.5, 1, 2, 4, 8, HUGE_VAL};  // distance to the nearest crease, in d-covers
  std::map<std::pair<bool, int>, Bin> bins;                    // (convex, bound)
  double total_squares = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vector3& x = points[i];
    const double e = fandisk.reference.signed_distance(x) - s;
    const auto q = face_tree.closest_point(Kernel::Point_3(x.x(), x.y(), x.z()));
    const auto hit = crease_tree.closest_point_and_primitive(q);
    const double distance = std::sqrt(CGAL::squared_distance(q, hit.first)) / h;
    int b = 0;
    while (distance > bounds[b]) ++b;
    Bin& bin = bins[{creases.convex[std::size_t(hit.second - creases.edges.cbegin())], b}];
    bin.errors.push_back(std::abs(e) / diagonal);
    bin.sum_squares += e * e;
    bin.sum_signed += e;
    const Vector3 n(out[i].second.x(), out[i].second.y(), out[i].second.z());
    const Vector3 centre = x - s * n.normalized();
    bin.sum_centre_distance += fandisk.reference.signed_distance(centre);
    bin.centre_is_sample += nearest_sample(centre) < 1e-9 * diagonal;
    total_squares += e * e;
  }
  std::printf("| nearest crease | its distance to the closest mesh point (d) | points | share of the points | share of "
              "the squared error | RMS | p99 | max | mean signed error | mean signed distance of the centre to the "
              "mesh | centre = a sample |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [key, bin] : bins) {
    const Error_stats st = error_stats(bin.errors);
    const double n = double(bin.errors.size());
    std::printf("| %s | %g-%g | %zu | %.3f | %.3f | %s | %+.2e | %+.2e | %.2f |\n", key.first ? "convex" : "concave",
                key.second == 0 ? 0.0 : bounds[key.second - 1], bounds[key.second], bin.errors.size(),
                n / double(out.size()), bin.sum_squares / total_squares, format_stats(st).c_str(),
                bin.sum_signed / n / diagonal, bin.sum_centre_distance / n / diagonal, double(bin.centre_is_sample) / n);
  }
  print_load();
  return 0;
}
