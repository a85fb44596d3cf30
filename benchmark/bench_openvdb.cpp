// pmorph against OpenVDB 10 level sets on fandisk, in one process, the two methods run alternately:
//   dilate [repeats]      ball dilation at s = 3 % of the diagonal, spacing = voxel = 0.3 % (issue 3, "End to end"),
//                         1 and 2 threads: pmorph::dilate on the mesh sampled at 0.2 % against
//                         meshToSignedDistanceField + volumeToMesh at iso = s;
//   close-open [repeats [dense]]  closing and opening at the same s and resolution: pmorph::close / pmorph::open
//                         (or, given `dense`, apply_morphology_sequence with dense_oversampling = dense) against
//                         SDF -> levelSetRebuild at iso +-s (the SDF of the dilation / erosion) -> volumeToMesh at -+s;
//   profile [repeats [input spacing]]  pmorph::dilate of the end-to-end case alone, 1 and 2 threads, with its time
//                         breakdown (Morphology_report) and a hash of the output (bit-identity across versions and
//                         threads); `input` and `spacing` (fractions of the diagonal, default 0.002 0.003) choose
//                         another case, e.g. `profile 1 0.0096 0.002` for Table 2's finest d-cover;
//   table2 [threads [ratio [angle]]]  ball dilation at d-covers 0.002 ... 0.02 (spacing = voxel = d x diagonal),
//                         pmorph from the paper's 13k-point input and from the mesh sampled at ratio x d (default 2/3)
//                         by the Poisson-disk sampler, the stratified one, and the stratified one with the sharp edges
//                         above `angle` degrees (default 30) sampled too, `threads` threads (default 2) (Table 2 (c));
//   vdb-sweep [k ...]     OpenVDB's closing and opening alone at voxel = 0.3 % / k (default k = 1 1.5 2), 2 threads,
//                         with their errors: the voxel at which OpenVDB reaches pmorph's accuracy, and its time;
// optional last arguments --sharp-edges ANGLE (dilate, close-open, profile: pmorph's input also samples the
// edges sharper than ANGLE degrees, Mesh_sampling_options::sharp_edge_angle; the references keep the plain
// samples), then --write DIR: the outputs as PLY (pmorph) and OFF (OpenVDB) for `pmorph render`.
// Accuracy: dilation |signed distance to the mesh - s|; closing / opening |distance to the exact boundary of the
// dilation / erosion - s| (Offset_boundary_reference); over pmorph's points and OpenVDB's mesh vertices alike,
// relative to the diagonal.
#include "comparison_common.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <CGAL/IO/polygon_soup_io.h>

#include <tbb/global_control.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>

using namespace pmorph_bench;

namespace {

using Tag = CGAL::Parallel_tag;

struct Vdb_mesh {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
};

Vdb_mesh to_vdb(const pmorph::Triangle_mesh& mesh) {
  Vdb_mesh m;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    m.points.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  }
  for (auto f : mesh.faces()) {
    std::array<unsigned, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) t[std::size_t(k++)] = unsigned(v.idx());
    m.triangles.emplace_back(t[0], t[1], t[2]);
  }
  return m;
}

std::vector<Vector3> vertices(const Vdb_mesh& m) {
  std::vector<Vector3> v;
  v.reserve(m.points.size());
  for (const auto& p : m.points) v.emplace_back(p.x(), p.y(), p.z());
  return v;
}

void write_vdb_mesh(const std::string& path, const Vdb_mesh& m) {
  std::vector<Kernel::Point_3> points;
  for (const auto& p : m.points) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& t : m.triangles) polygons.push_back({t[0], t[1], t[2]});
  for (const auto& q : m.quads) polygons.push_back({q[0], q[1], q[2], q[3]});
  CGAL::IO::write_polygon_soup(path, points, polygons);
}

// The narrow band must reach the iso-value s plus the stencil of the mesher.
float band(double s, double voxel) { return float(std::ceil(s / voxel) + 3); }

enum class Operation { dilation, closing, opening };

const char* name(Operation op) {
  return op == Operation::dilation ? "dilation" : op == Operation::closing ? "closing" : "opening";
}

// OpenVDB's level-set pipeline for the operation, from the exact mesh.
Vdb_mesh openvdb_morphology(const Vdb_mesh& input, Operation op, double s, double voxel) {
  const auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  const float wide = band(s, voxel), narrow = 3;
  Vdb_mesh out;
  switch (op) {
    case Operation::dilation: {
      const auto sdf = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(*xform, input.points, input.triangles,
                                                                                     input.quads, wide, narrow);
      openvdb::tools::volumeToMesh(*sdf, out.points, out.triangles, out.quads, s);
      break;
    }
    case Operation::closing: {  // erosion of the dilation: the SDF of the dilation, its iso-surface at -s
      const auto sdf = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(*xform, input.points, input.triangles,
                                                                                     input.quads, wide, narrow);
      const auto dilated = openvdb::tools::levelSetRebuild(*sdf, float(s), narrow, wide);
      openvdb::tools::volumeToMesh(*dilated, out.points, out.triangles, out.quads, -s);
      break;
    }
    case Operation::opening: {  // dilation of the erosion
      const auto sdf = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(*xform, input.points, input.triangles,
                                                                                     input.quads, narrow, wide);
      const auto eroded = openvdb::tools::levelSetRebuild(*sdf, float(-s), wide, narrow);
      openvdb::tools::volumeToMesh(*eroded, out.points, out.triangles, out.quads, s);
      break;
    }
  }
  return out;
}

// The closing's and opening's dense steps: 0 = pmorph::close / pmorph::open (the library's default, σ_p / 3),
// otherwise apply_morphology_sequence with this dense_oversampling (bench_closing_opening's 1.5).
double dense_oversampling = 0;

// `report` receives the dilation's report (its time breakdown), `sequence` the closing's or opening's.
Oriented_points pmorph_morphology(const Point_set& input, Operation op, double s, double spacing,
                                  pmorph::Morphology_report* report = nullptr,
                                  pmorph::Morphology_sequence_report* sequence = nullptr) {
  Oriented_points out;
  const auto np = pmorph::parameters::spacing(spacing);
  const pmorph::Ball_element ball(s);
  if (op == Operation::dilation) {
    const pmorph::Morphology_report r = pmorph::dilate<Tag>(input, ball, std::back_inserter(out), np);
    if (report) *report = r;
  } else if (dense_oversampling > 0) {
    pmorph::Oriented_point_cloud cloud;
    for (const auto i : input) cloud.push_back(Vector3(input.point(i).x(), input.point(i).y(), input.point(i).z()),
                                               Vector3(input.normal(i).x(), input.normal(i).y(), input.normal(i).z()));
    pmorph::Morphology_sequence_parameters parameters;
    parameters.spacing = spacing;
    parameters.dense_oversampling = dense_oversampling;
    pmorph::Morphological_samples result;
    const pmorph::Morphology_sequence_report r = pmorph::apply_morphology_sequence(
        cloud, {{op == Operation::closing ? pmorph::Morphology_operation::closing : pmorph::Morphology_operation::opening,
                 pmorph::Any_structuring_element(ball)}},
        parameters, result);
    for (std::size_t i = 0; i < result.size(); ++i) {
      const Vector3 &p = result.cloud.points[i], &n = result.cloud.normals[i];
      out.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(n.x(), n.y(), n.z()));
    }
    if (sequence) *sequence = r;
  } else {
    const pmorph::Morphology_sequence_report r = op == Operation::closing
                                                     ? pmorph::close<Tag>(input, ball, std::back_inserter(out), np)
                                                     : pmorph::open<Tag>(input, ball, std::back_inserter(out), np);
    if (sequence) *sequence = r;
  }
  return out;
}

// Where a closing's or opening's wall time went: per elementary step its PSS input, the dense sampling
// (with the dilation's breakdown) and Σ.
void print_sequence_breakdown(const pmorph::Morphology_sequence_report& report) {
  double steps = 0;
  for (const pmorph::Morphology_step_report& st : report.steps) {
    const pmorph::Morphology_report& m = st.morphology;
    std::printf("  %s step: %zu input points, dense sampling %.2f s (projector set-up %.2f, projections %.2f: %zu "
                "starts, %zu P_SE, %d rounds; selection %.2f) -> %zu points, sampler %.2f s -> %zu (%zu feature)\n",
                pmorph::to_string(st.side).c_str(), st.input_points, st.morphology_seconds, m.setup_seconds,
                m.projection_seconds, m.number_of_candidates, m.number_of_projections, m.rounds,
                m.selection_seconds, m.number_of_points, st.sampler_seconds, st.resampled_points, st.feature_points);
    steps += st.morphology_seconds + st.sampler_seconds;
  }
  std::printf("  total %.2f s, of which point set surfaces and the rest %.2f s\n", report.seconds, report.seconds - steps);
  std::fflush(stdout);
}

struct Row {
  std::string method;
  int threads = 0;
  std::vector<Timing> runs;
  std::size_t size = 0;
  Error_stats error;
  std::pair<double, double> cover{0, 0};
  double best() const {
    double b = 1e300;
    for (const Timing& t : runs) b = std::min(b, t.wall);
    return b;
  }
  double best_cpu() const {
    double b = 1e300;
    for (const Timing& t : runs) b = std::min(b, t.cpu);
    return b;
  }
};

std::string all_walls(const Row& r) {
  std::string s;
  for (const Timing& t : r.runs) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%.2f", s.empty() ? "" : " / ", t.wall);
    s += b;
  }
  return s;
}

// FNV-1a over the bytes of the output (positions, normals): equal hashes = bit-identical outputs.
std::uint64_t output_hash(const Oriented_points& out) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& [p, n] : out)
    for (const double v : {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()}) {
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &v, sizeof v);
      for (const unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
    }
  return h;
}

// Where pmorph::dilate's wall time went (Morphology_report), beside the run's wall and CPU time.
void print_breakdown(const pmorph::Morphology_report& report, const Timing& run, const Oriented_points& out) {
  const double parts =
      report.surface_seconds + report.setup_seconds + report.projection_seconds + report.selection_seconds;
  std::printf("  pmorph wall s: point set surface %.2f, projector set-up %.2f, projections %.2f (%zu P^inf starts, "
              "%zu P_SE, %d growing rounds), Poisson-disk selection %.2f, rest (input copy, output) %.2f; total "
              "%.2f wall, %.2f CPU; %zu points, output hash %016llx\n",
              report.surface_seconds, report.setup_seconds, report.projection_seconds, report.number_of_candidates,
              report.number_of_projections, report.rounds, report.selection_seconds, run.wall - parts, run.wall,
              run.cpu, out.size(), static_cast<unsigned long long>(output_hash(out)));
  std::fflush(stdout);
}

// pmorph and OpenVDB for one operation, 1 and 2 threads, `repeats` alternate runs each; accuracy of the last.
void compare(const Fandisk& fandisk, const Point_set& input, const Vdb_mesh& mesh, Operation op, double s,
             double spacing, int repeats, const std::function<Error_stats(const std::vector<Vector3>&)>& error,
             const std::vector<Vector3>* exact, const std::string& write_dir) {
  std::printf("\n### %s, ball s = %.4g (%.3g of the diagonal), spacing = voxel = %.4g (%.3g)\n\n", name(op), s,
              s / fandisk.diagonal(), spacing, spacing / fandisk.diagonal());
  std::printf("| method | threads | wall s (best) | wall s (runs) | CPU s (best) | output | RMS | p99 | max |%s\n",
              exact ? " coverage p99 / max (spacings) |" : "");
  std::printf("|---|---|---|---|---|---|---|---|---|%s\n", exact ? "---|" : "");
  std::fflush(stdout);
  std::vector<Row> rows;
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    Row p{"pmorph", threads, {}, 0, {}, {}}, v{"OpenVDB", threads, {}, 0, {}, {}};
    Oriented_points pout;
    Vdb_mesh vout;
    pmorph::Morphology_report report;
    pmorph::Morphology_sequence_report sequence;
    for (int r = 0; r < repeats; ++r) {
      p.runs.push_back(timed([&] { pout = pmorph_morphology(input, op, s, spacing, &report, &sequence); }));
      v.runs.push_back(timed([&] { vout = openvdb_morphology(mesh, op, s, spacing); }));
    }
    const std::vector<Vector3> ppos = positions(pout), vpos = vertices(vout);
    p.size = ppos.size();
    v.size = vpos.size();
    p.error = error(ppos);
    v.error = error(vpos);
    if (exact) {
      p.cover = coverage(*exact, ppos, spacing);
      v.cover = coverage(*exact, vpos, spacing);
    }
    for (const Row* row : {&p, &v}) {
      std::printf("| %s | %d | %.2f | %s | %.2f | %zu | %s |", row->method.c_str(), row->threads, row->best(),
                  all_walls(*row).c_str(), row->best_cpu(), row->size, format_stats(row->error).c_str());
      if (exact) std::printf(" %.2f / %.2f |", row->cover.first, row->cover.second);
      std::printf("\n");
    }
    if (op == Operation::dilation) print_breakdown(report, p.runs.back(), pout);
    else {
      print_sequence_breakdown(sequence);
      std::printf("  output hash %016llx\n", static_cast<unsigned long long>(output_hash(pout)));
    }
    std::fflush(stdout);
    rows.push_back(p);
    rows.push_back(v);
    if (!write_dir.empty() && threads == 2) {
      pmorph::write_point_cloud(write_dir + "/pmorph_" + name(op) + ".ply", to_cloud(pout));
      write_vdb_mesh(write_dir + "/openvdb_" + name(op) + ".off", vout);
    }
  }
  std::printf("\nOpenVDB wall / pmorph wall (best runs): 1 thread %.2f, 2 threads %.2f; pmorph 1 -> 2 threads %.2fx, "
              "OpenVDB %.2fx\n",
              rows[1].best() / rows[0].best(), rows[3].best() / rows[2].best(), rows[0].best() / rows[2].best(),
              rows[1].best() / rows[3].best());
  print_load();
}

// OpenVDB alone at voxels finer than pmorph's spacing, 2 threads: the voxel at which the level set's error
// reaches pmorph's (closing RMS 6.7e-5, opening 1.4e-4 at the goal size) and what that costs, so that
// "faster at equal accuracy" is measured rather than assumed.
void openvdb_voxel_sweep(const Fandisk& fandisk, const Vdb_mesh& mesh, const Offset_boundary_reference& dilated,
                         const Offset_boundary_reference& eroded, double s, double h, const std::vector<double>& divisors) {
  const double diagonal = fandisk.diagonal();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  std::printf("\n### OpenVDB alone, 2 threads, voxel = spacing / k\n\n");
  std::printf("| operation | k | voxel (of the diagonal) | wall s | CPU s | vertices | RMS | p99 | max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (Operation op : {Operation::closing, Operation::opening}) {
    for (double k : divisors) {
      Vdb_mesh out;
      const Timing t = timed([&] { out = openvdb_morphology(mesh, op, s, h / k); });
      const std::vector<Vector3> x = vertices(out);
      const Error_stats e = op == Operation::closing ? dilated.error(x, s, diagonal) : eroded.error(x, s, diagonal);
      std::printf("| %s | %.3g | %.3g | %.2f | %.2f | %zu | %s |\n", name(op), k, h / k / diagonal, t.wall, t.cpu,
                  x.size(), format_stats(e).c_str());
      std::fflush(stdout);
    }
  }
  print_load();
}

// Row (c) of Table 2. pmorph four times: from the paper's 13k-point input (its error is then the input's, RMS
// ~1e-3), and from the mesh like OpenVDB, sampled at `ratio` (default 2/3) of the d-cover (the ratio of
// `dilate`: input 0.2 %, spacing 0.3 %) so that the accuracies are comparable, once by the default Poisson-disk
// sampler (sample elimination), once by the stratified one and once by the stratified one with samples on the
// sharp edges (OpenVDB has them exactly; without them the convex edges carry 99 % of pmorph's squared error at
// 0.002, benchmark/README.md, Table 2); the sampling time is given beside the
// dilation's and counted in those rows' ratios (OpenVDB's time includes its mesh-to-volume step).
void table2(const Fandisk& fandisk, const Vdb_mesh& mesh, double ratio, double sharp_edge_angle, int threads,
            const std::string& write_dir) {
  const double diagonal = fandisk.diagonal(), s = 0.03 * diagonal;
  const pmorph::Oriented_point_cloud samples = fandisk.sample(0.0096);  // ~13k points, the paper's input size
  const Point_set input = to_point_set(samples);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  std::printf("\n### Table 2 (c): ball dilation s = 3 %%, pmorph from %zu samples and from the mesh sampled at %.3g of "
              "the d-cover, OpenVDB from the exact mesh, %d thread%s\n\n",
              samples.size(), ratio, threads, threads == 1 ? "" : "s");
  std::printf("| d-cover | method | input | output | wall s | CPU s | RMS | p99 | max | OpenVDB / pmorph wall "
              "(mesh rows: dilation alone / with sampling) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (double d : {0.002, 0.004, 0.01, 0.02}) {
    const double h = d * diagonal;
    Oriented_points pout;
    Vdb_mesh vout;
    const Timing tp = timed([&] { pout = pmorph_morphology(input, Operation::dilation, s, h); });
    const Timing tv = timed([&] { vout = openvdb_morphology(mesh, Operation::dilation, s, h); });
    const Error_stats ep = dilation_error(fandisk, positions(pout), s), ev = dilation_error(fandisk, vertices(vout), s);
    std::printf("| %.3f | pmorph (13k points) | %zu points | %zu | %.2f | %.2f | %s | %.2f |\n", d, samples.size(),
                pout.size(), tp.wall, tp.cpu, format_stats(ep).c_str(), tv.wall / tp.wall);
    char tag[32];
    std::snprintf(tag, sizeof tag, "%.3f", d);
    const std::pair<pmorph::Mesh_sampling_method, double> samplers[] = {
        {pmorph::Mesh_sampling_method::sample_elimination, 0},
        {pmorph::Mesh_sampling_method::stratified, 0},
        {pmorph::Mesh_sampling_method::stratified, sharp_edge_angle}};
    for (const auto& [method, angle] : samplers) {
      const bool stratified = method == pmorph::Mesh_sampling_method::stratified;
      Oriented_points mout;
      pmorph::Oriented_point_cloud fine;
      Point_set fine_input;
      pmorph::Mesh_sampling_report sampling;
      const Timing ts = timed([&] {
        pmorph::Mesh_sampling_options options;
        options.spacing_fraction = d * ratio;
        options.method = method;
        options.sharp_edge_angle = angle;
        fine = pmorph::sample_triangle_mesh(fandisk.mesh, options, &sampling);
        fine_input = to_point_set(fine);
      });
      const Timing tm = timed([&] { mout = pmorph_morphology(fine_input, Operation::dilation, s, h); });
      const Error_stats em = dilation_error(fandisk, positions(mout), s);
      char sharp[64] = "";
      if (angle > 0) std::snprintf(sharp, sizeof sharp, " + sharp edges > %g deg", angle);
      std::printf("| %.3f | pmorph (mesh, %s at %.4f%s) | %zu points | %zu | %.2f + %.2f sampling | %.2f + %.2f | %s | "
                  "%.2f / %.2f |\n",
                  d, stratified ? "stratified" : "Poisson disk", d * ratio, sharp, fine.size(), mout.size(), tm.wall,
                  ts.wall, tm.cpu, ts.cpu, format_stats(em).c_str(), tv.wall / tm.wall, tv.wall / (tm.wall + ts.wall));
      if (!write_dir.empty())
        pmorph::write_point_cloud(write_dir + "/table2_pmorph_mesh_" + (stratified ? "stratified_" : "") +
                                      (angle > 0 ? "sharp_" : "") + tag + ".ply",
                                  to_cloud(mout));
    }
    std::printf("| %.3f | OpenVDB (mesh) | %zu triangles | %zu vertices | %.2f | %.2f | %s | |\n", d,
                mesh.triangles.size(), vout.points.size(), tv.wall, tv.cpu, format_stats(ev).c_str());
    std::fflush(stdout);
    if (!write_dir.empty()) {
      pmorph::write_point_cloud(write_dir + "/table2_pmorph_" + tag + ".ply", to_cloud(pout));
      write_vdb_mesh(write_dir + "/table2_openvdb_" + tag + ".off", vout);
    }
  }
  print_load();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const std::string write_dir = take_write_option(args);
  // --sharp-edges ANGLE (dilate, close-open, profile): pmorph's input also samples fandisk's sharp edges.
  std::string args_angle;
  if (args.size() >= 2 && args[args.size() - 2] == "--sharp-edges") {
    args_angle = args.back();
    args.resize(args.size() - 2);
  }
  const double sharp_edge_angle = args_angle.empty() ? 0 : std::atof(args_angle.c_str());
  if (!args_angle.empty() && !(sharp_edge_angle > 0 && sharp_edge_angle < 180)) {
    std::fprintf(stderr, "--sharp-edges: the angle must be in (0, 180) degrees, got '%s'\n", args_angle.c_str());
    return 2;
  }
  const std::string what = args.empty() ? "dilate" : args[0];
  const int repeats = args.size() > 1 ? std::max(1, std::atoi(args[1].c_str())) : 2;
  openvdb::initialize();
  std::printf("OpenVDB %s, pmorph %s\n", openvdb::getLibraryVersionString(), PMORPH_VERSION_STRING);
  print_load();
  const Fandisk fandisk;
  const Vdb_mesh mesh = to_vdb(fandisk.mesh);
  const double diagonal = fandisk.diagonal(), s = 0.03 * diagonal;
  double h = 0.003 * diagonal;
  if (what == "table2") {
    const double ratio = args.size() > 2 ? std::atof(args[2].c_str()) : 2.0 / 3.0;
    if (!(ratio > 0)) {
      std::fprintf(stderr, "table2: the sampling ratio must be positive, got '%s'\n", args[2].c_str());
      return 2;
    }
    const double sharp_edge_angle = args.size() > 3 ? std::atof(args[3].c_str()) : 30;
    if (!(sharp_edge_angle > 0 && sharp_edge_angle < 180)) {
      std::fprintf(stderr, "table2: the sharp-edge angle must be in (0, 180) degrees, got '%s'\n", args[3].c_str());
      return 2;
    }
    table2(fandisk, mesh, ratio, sharp_edge_angle, args.size() > 1 ? std::max(1, std::atoi(args[1].c_str())) : 2,
           write_dir);
    return 0;
  }
  // The accuracy benchmark's input: pmorph's Poisson-disk sampler at 0.2 % of the diagonal.
  const bool other_case = what == "profile" && args.size() > 3;
  const double input_fraction = other_case ? std::atof(args[2].c_str()) : 0.002;
  if (other_case) h = std::atof(args[3].c_str()) * diagonal;
  // The references are built on `samples`; pmorph's input has the sharp edges too when asked.
  const pmorph::Oriented_point_cloud samples = fandisk.sample(input_fraction);
  const pmorph::Oriented_point_cloud pmorph_samples =
      sharp_edge_angle > 0 ? fandisk.sample(input_fraction, sharp_edge_angle) : samples;
  const Point_set input = to_point_set(pmorph_samples);
  std::printf("fandisk: %zu faces, diagonal %.6g; pmorph input: %zu samples (mesh sampler, spacing %.3g %%%s), output "
              "spacing %.3g %%\n",
              std::size_t(fandisk.mesh.number_of_faces()), diagonal, pmorph_samples.size(), 100 * input_fraction,
              sharp_edge_angle > 0 ? (", sharp edges > " + args_angle + " deg").c_str() : "", 100 * h / diagonal);
  if (what == "dilate") {
    const std::vector<Vector3> exact = fandisk.reference.offset_surface_points(samples, s, 2);
    compare(fandisk, input, mesh, Operation::dilation, s, h, repeats,
            [&](const std::vector<Vector3>& x) { return dilation_error(fandisk, x, s); }, &exact, write_dir);
  } else if (what == "close-open") {
    if (args.size() > 2) dense_oversampling = std::atof(args[2].c_str());
    std::printf("pmorph's dense steps: %s\n", dense_oversampling > 0 ? ("sigma_p / " + args[2] + " (apply_morphology_sequence)").c_str()
                                                                     : "the library's default (pmorph::close / pmorph::open)");
    const Offset_boundary_reference dilated(fandisk, samples, s), eroded(fandisk, samples, -s);
    std::printf("references: %zu exact points on the boundary of the dilation, %zu on that of the erosion\n",
                dilated.size(), eroded.size());
    compare(fandisk, input, mesh, Operation::closing, s, h, repeats,
            [&](const std::vector<Vector3>& x) { return dilated.error(x, s, diagonal); }, nullptr, write_dir);
    compare(fandisk, input, mesh, Operation::opening, s, h, repeats,
            [&](const std::vector<Vector3>& x) { return eroded.error(x, s, diagonal); }, nullptr, write_dir);
  } else if (what == "vdb-sweep") {
    std::vector<double> divisors;
    for (std::size_t i = 1; i < args.size(); ++i) divisors.push_back(std::atof(args[i].c_str()));
    if (divisors.empty()) divisors = {1, 1.5, 2};
    const Offset_boundary_reference dilated(fandisk, samples, s), eroded(fandisk, samples, -s);
    openvdb_voxel_sweep(fandisk, mesh, dilated, eroded, s, h, divisors);
  } else if (what == "profile") {
    // pmorph::dilate alone (no OpenVDB, no accuracy measure): its time breakdown, for profilers.
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      for (int r = 0; r < repeats; ++r) {
        Oriented_points out;
        pmorph::Morphology_report report;
        const Timing t = timed([&] { out = pmorph_morphology(input, Operation::dilation, s, h, &report); });
        std::printf("%d thread%s:", threads, threads > 1 ? "s" : "");
        print_breakdown(report, t, out);
      }
    }
    print_load();
  } else {
    std::fprintf(stderr, "usage: bench_openvdb [dilate|close-open|table2|profile|vdb-sweep] [repeats | voxel divisors (vdb-sweep)] [input spacing (profile) | dense (close-open)] [--sharp-edges ANGLE] [--write DIR]\n");
    return 2;
  }
  return 0;
}
