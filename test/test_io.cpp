// Point I/O: round trips of every format, Point_set_3 properties, mesh sampling against CGAL's exact
// distances, and the errors bad files must give.
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/read_point_set.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "test_data.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>

namespace {

namespace fs = std::filesystem;
using pmorph::Input_error;
using pmorph::Oriented_point_cloud;
using pmorph::Vector3;

class Temp_dir {
 public:
  Temp_dir() {
    path_ = fs::temp_directory_path() / ("pmorph_test_io_" + std::to_string(::getpid()) + "_" +
                                         std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~Temp_dir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(file(name), std::ios::binary) << bytes;
    return file(name);
  }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), fs::directory_iterator())); }

 private:
  fs::path path_;
  static inline int counter_ = 0;
};

/// Points on a sphere of radius 3 around (1e6, -2, 0.5) with outward normals: coordinates with many
/// significant digits, which a lossy writer would not reproduce.
Oriented_point_cloud sphere_cloud(std::size_t n, bool normals = true) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  Oriented_point_cloud cloud;
  const Vector3 center(1e6, -2, 0.5);
  for (std::size_t i = 0; i < n; ++i) {
    Vector3 d(gauss(rng), gauss(rng), gauss(rng));
    d.normalize();
    cloud.points.push_back(center + 3 * d);
    if (normals) cloud.normals.push_back(d);
  }
  return cloud;
}

void expect_identical(const Oriented_point_cloud& a, const Oriented_point_cloud& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.has_normals(), b.has_normals());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i], b.points[i]) << "point " << i;
    if (a.has_normals()) {
      ASSERT_EQ(a.normals[i], b.normals[i]) << "normal " << i;
    }
  }
}

/// The Input_error message of read_point_cloud(path), or "" when it did not throw one.
std::string read_error(const std::string& path, const pmorph::Read_options& options = {}) {
  try {
    pmorph::read_point_cloud(path, options);
  } catch (const Input_error& e) {
    return e.what();
  }
  return "";
}

std::string mesh_error(const std::string& path) {
  try {
    pmorph::read_triangle_soup(path);
  } catch (const Input_error& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------------------------------------- round trips

TEST(RoundTrip, EveryFormatGivesBackTheSameDoubles) {
  Temp_dir dir;
  const Oriented_point_cloud cloud = sphere_cloud(500);
  for (const char* name : {"binary.ply", "ascii.ply", "points.xyz", "points.pwn", "UPPER.PLY"}) {
    SCOPED_TRACE(name);
    pmorph::Write_options options;
    options.ascii = std::string(name) == "ascii.ply";
    pmorph::write_point_cloud(dir.file(name), cloud, options);
    pmorph::Read_options read;
    read.require_normals = true;
    pmorph::Read_report report;
    expect_identical(cloud, pmorph::read_point_cloud(dir.file(name), read, &report));
    EXPECT_TRUE(report.normals_in_file);
    EXPECT_FALSE(report.normals_estimated);
  }
  EXPECT_EQ(pmorph::read_point_cloud(dir.file("binary.ply"), {}, nullptr).size(), 500u);
}

TEST(RoundTrip, BinaryPlyIsLittleEndianDoubles) {
  Temp_dir dir;
  const Oriented_point_cloud cloud = sphere_cloud(10);
  pmorph::write_point_cloud(dir.file("c.ply"), cloud);
  std::ifstream in(dir.file("c.ply"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(bytes.find("format binary_little_endian 1.0\n"), std::string::npos);
  const std::size_t data = bytes.find("end_header\n") + 11;
  ASSERT_EQ(bytes.size() - data, 10u * 6 * 8);
  double x;
  std::memcpy(&x, bytes.data() + data, 8);
  EXPECT_EQ(x, cloud.points[0].x());
}

TEST(RoundTrip, WithoutNormals) {
  Temp_dir dir;
  const Oriented_point_cloud cloud = sphere_cloud(50, false);
  pmorph::Read_options read;
  read.estimate_normals = false;
  for (const char* name : {"a.ply", "a.xyz"}) {
    pmorph::write_point_cloud(dir.file(name), cloud);
    expect_identical(cloud, pmorph::read_point_cloud(dir.file(name), read));
  }
  EXPECT_THROW(pmorph::write_point_cloud(dir.file("a.pwn"), cloud), pmorph::Parameter_error);
}

TEST(RoundTrip, WritingIsAtomicAndLeavesNoTemporaryFile) {
  Temp_dir dir;
  pmorph::write_point_cloud(dir.file("a.ply"), sphere_cloud(20));
  pmorph::write_point_cloud(dir.file("a.ply"), sphere_cloud(30));  // replaces
  EXPECT_EQ(dir.entries(), 1u);
  EXPECT_EQ(pmorph::read_point_cloud(dir.file("a.ply")).size(), 30u);
  EXPECT_THROW(pmorph::write_point_cloud(dir.file("missing/dir/a.ply"), sphere_cloud(5)), Input_error);
  EXPECT_THROW(pmorph::write_point_cloud(dir.file("a.las"), sphere_cloud(5)), pmorph::Parameter_error);
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(Read, ForeignPlyVariants) {
  Temp_dir dir;
  // Float properties in another order, an extra property, a face element after the vertices, CRLF header.
  const std::string ascii =
      "ply\r\nformat ascii 1.0\r\ncomment hand made\r\nelement vertex 3\r\nproperty float nz\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\nproperty uchar red\r\nproperty float nx\r\n"
      "property float ny\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
      "2 0 0 0 255 0 0\r\n1 1 0 0 0 0 0\r\n1 0 1 0 7 0 0\r\n3 0 1 2\r\n";
  Oriented_point_cloud c = pmorph::read_point_cloud(dir.write("f.ply", ascii));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[1], Vector3(1, 0, 0));
  EXPECT_EQ(c.normals[0], Vector3(0, 0, 1));  // normalised
  pmorph::Triangle_soup soup = pmorph::read_triangle_soup(dir.file("f.ply"));
  ASSERT_EQ(soup.triangles.size(), 1u);

  // Big-endian binary with int16 coordinates.
  std::string be = "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty short x\nproperty short y\n"
                   "property short z\nend_header\n";
  for (int v : {1, -2, 3, 400, 5, -6}) {
    be += char((v >> 8) & 0xff);
    be += char(v & 0xff);
  }
  pmorph::Read_options no_estimate;
  no_estimate.estimate_normals = false;
  c = pmorph::read_point_cloud(dir.write("be.ply", be), no_estimate);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Vector3(1, -2, 3));
  EXPECT_EQ(c.points[1], Vector3(400, 5, -6));
  EXPECT_FALSE(c.has_normals());
}

TEST(Read, XyzCommentsBlankLinesAndSigns) {
  Temp_dir dir;
  auto c = pmorph::read_point_cloud(
      dir.write("a.xyz", "# header comment\n\n1 2 3 0 0 2\n  +4e0\t-5 .5 0 -1 0\r\n# trailing\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Vector3(4, -5, 0.5));
  EXPECT_EQ(c.normals[0], Vector3(0, 0, 1));
}

// ------------------------------------------------------------------------------------------------ normals

TEST(Normals, MissingNormalsAreEstimatedAndOrientedOutward) {
  Temp_dir dir;
  Oriented_point_cloud truth = sphere_cloud(2000);
  Oriented_point_cloud bare = truth;
  bare.normals.clear();
  pmorph::write_point_cloud(dir.file("s.xyz"), bare);
  pmorph::Read_report report;
  Oriented_point_cloud c = pmorph::read_point_cloud(dir.file("s.xyz"), {}, &report);
  EXPECT_TRUE(report.normals_estimated);
  EXPECT_FALSE(report.normals_in_file);
  ASSERT_TRUE(c.has_normals());
  // The MST propagates one orientation over the whole (connected) sphere: all agree with the true normal
  // (outward), or all would be flipped; CGAL orients the topmost point's normal up, i.e. outward.
  std::size_t agree = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_NEAR(c.normals[i].norm(), 1.0, 1e-12);
    if (c.normals[i].dot(truth.normals[i]) > 0.95) ++agree;
  }
  EXPECT_EQ(agree, c.size());
  EXPECT_EQ(report.normals_unoriented, 0u);

  pmorph::Read_options strict;
  strict.require_normals = true;
  const std::string message = read_error(dir.file("s.xyz"), strict);
  EXPECT_NE(message.find("s.xyz"), std::string::npos);
  EXPECT_NE(message.find("normals are required"), std::string::npos);
}

// ------------------------------------------------------------------------------------------- Point_set_3

TEST(PointSet, ExtraPlyPropertiesAreKept) {
  Temp_dir dir;
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
      "property float intensity\nproperty uchar red\nproperty int label\nend_header\n"
      "0 0 0 0.5 10 -1\n1 0 0 1.5 20 2\n0 1 0 2.5 30 3\n0 0 1 3.5 40 4\n";
  pmorph::Point_set ps;
  pmorph::Read_report report;
  pmorph::read_point_set(dir.write("p.ply", ply), ps, {}, &report);
  ASSERT_EQ(ps.size(), 4u);
  auto [intensity, has_intensity] = ps.property_map<float>("intensity");
  auto [red, has_red] = ps.property_map<unsigned char>("red");
  auto [label, has_label] = ps.property_map<int>("label");
  ASSERT_TRUE(has_intensity);
  ASSERT_TRUE(has_red);
  ASSERT_TRUE(has_label);
  int i = 0;
  for (auto it = ps.begin(); it != ps.end(); ++it, ++i) {
    EXPECT_EQ(intensity[*it], 0.5f + float(i));
    EXPECT_EQ(int(red[*it]), 10 * (i + 1));
    EXPECT_EQ(label[*it], i == 0 ? -1 : i + 1);
  }
  EXPECT_EQ(ps.point(*(ps.begin() + 1)), CGAL::Epick::Point_3(1, 0, 0));
  // Normals were missing: estimated, and present in the point set.
  EXPECT_TRUE(report.normals_estimated);
  EXPECT_TRUE(ps.has_normal_map());

  // The same checks as read_point_cloud happen first.
  const std::string bad = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                          "property float z\nproperty float intensity\nend_header\n0 0 0 1\n0 0 nan 1\n";
  try {
    pmorph::read_point_set(dir.write("bad.ply", bad), ps);
    ADD_FAILURE() << "no error";
  } catch (const Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 10"), std::string::npos) << e.what();
  }
}

TEST(PointSet, XyzAndMeshesFillPointsAndNormals) {
  Temp_dir dir;
  pmorph::write_point_cloud(dir.file("a.xyz"), sphere_cloud(100));
  pmorph::Point_set ps;
  pmorph::read_point_set(dir.file("a.xyz"), ps);
  ASSERT_EQ(ps.size(), 100u);
  ASSERT_TRUE(ps.has_normal_map());
}

// ----------------------------------------------------------------------------------------- mesh sampling

struct Sampling_case {
  pmorph::Triangle_mesh mesh;
  pmorph::Oriented_point_cloud samples;
  pmorph::Mesh_sampling_report report;
  double spacing = 0;
};

// fandisk sampled with these options; empty when CGAL's data set is absent (the tests then skip).
Sampling_case sample_fandisk(const pmorph::Mesh_sampling_options& options) {
  Sampling_case s;
  const std::string path = pmorph_test::cgal_data("meshes/fandisk.off");
  if (path.empty()) return s;
  s.mesh = pmorph::read_triangle_mesh(path);
  s.samples = pmorph::sample_triangle_mesh(s.mesh, options, &s.report);
  s.spacing = s.report.spacing;
  return s;
}

const Sampling_case& fandisk_sampling() {
  static const Sampling_case c = [] {
    pmorph::Mesh_sampling_options options;
    options.spacing_fraction = 0.01;
    options.seed = 3;
    return sample_fandisk(options);
  }();
  return c;
}

TEST(MeshSampling, ReadsTheWholeMesh) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const auto& c = fandisk_sampling();
  EXPECT_EQ(num_faces(c.mesh), 12946u);
  EXPECT_EQ(num_vertices(c.mesh), 6475u);
  EXPECT_TRUE(CGAL::is_closed(c.mesh));
  EXPECT_NEAR(c.report.surface_area, CGAL::Polygon_mesh_processing::area(c.mesh), 1e-12 * c.report.surface_area);
}

// Every sample lies on the triangle the report names for it (exact distance, CGAL AABB tree and the triangle
// itself) and carries that face's normal.
void expect_samples_on_their_faces_with_their_normals(const Sampling_case& c) {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<pmorph::Triangle_mesh>;
  CGAL::AABB_tree<CGAL::AABB_traits<CGAL::Epick, Primitive>> tree(faces(c.mesh).first, faces(c.mesh).second, c.mesh);
  std::vector<pmorph::Triangle_mesh::Face_index> face_list(faces(c.mesh).begin(), faces(c.mesh).end());
  ASSERT_EQ(c.report.triangle_of_sample.size(), c.samples.size());
  double worst = 0;
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    const Vector3& p = c.samples.points[i];
    const CGAL::Epick::Point_3 q(p.x(), p.y(), p.z());
    worst = std::max(worst, std::sqrt(tree.squared_distance(q)));
    const auto f = face_list[c.report.triangle_of_sample[i]];
    const auto n = CGAL::Polygon_mesh_processing::compute_face_normal(f, c.mesh);
    ASSERT_GT(c.samples.normals[i].dot(Vector3(n.x(), n.y(), n.z())), 1 - 1e-12) << "sample " << i;
    const auto h = halfedge(f, c.mesh);
    CGAL::Epick::Triangle_3 t(c.mesh.point(source(h, c.mesh)), c.mesh.point(target(h, c.mesh)),
                              c.mesh.point(target(next(h, c.mesh), c.mesh)));
    ASSERT_LT(std::sqrt(CGAL::squared_distance(q, t)), 1e-12) << "sample " << i;
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(MeshSampling, EverySampleLiesOnTheMeshWithItsFaceNormal) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  expect_samples_on_their_faces_with_their_normals(fandisk_sampling());
}

TEST(MeshSampling, PoissonDiskSpacingCountAndCoverage) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const auto& c = fandisk_sampling();
  const double h = c.spacing;
  // Count: a hexagonal packing of spacing h on the area.
  const double expected = 2 * c.report.surface_area / (std::sqrt(3.0) * h * h);
  EXPECT_LE(std::abs(double(c.samples.size()) - expected), 1.0);

  // Nearest-neighbour distances, brute force over a local window (independent of pmorph's grid).
  std::vector<std::size_t> order(c.samples.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return c.samples.points[a].x() < c.samples.points[b].x(); });
  std::vector<Vector3> xs;
  for (auto i : order) xs.push_back(c.samples.points[i]);
  auto nearest_in = [](const std::vector<Vector3>& pts, const Vector3& q, std::size_t skip, double limit) {
    auto lo = std::lower_bound(pts.begin(), pts.end(), q.x() - limit, [](const Vector3& p, double x) { return p.x() < x; });
    double best = limit;
    for (auto it = lo; it != pts.end() && it->x() <= q.x() + limit; ++it)
      if (std::size_t(it - pts.begin()) != skip) best = std::min(best, (*it - q).norm());
    return best;
  };
  double min_nn = HUGE_VAL, sum_nn = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    double d = nearest_in(xs, xs[i], i, 3 * h);
    min_nn = std::min(min_nn, d);
    sum_nn += d;
  }
  const double mean_nn = sum_nn / double(xs.size());
  // Documented: a Poisson-disk set with nearest-neighbour distances around 0.8 h. Random candidates give no
  // hard minimum, but elimination removes every close pair it can: none closer than h/2 here.
  EXPECT_GT(min_nn, 0.5 * h);
  EXPECT_GT(mean_nn, 0.75 * h);
  EXPECT_LT(mean_nn, 0.85 * h);
  // Coverage: independent uniform points on the surface all have a sample nearby. The points come from this
  // test's own area-weighted generator (std::mt19937_64, a fixed seed): CGAL 5.5's
  // Random_points_in_triangle_mesh_3 draws part of each point from CGAL's default random source, whose seed
  // changes from run to run, so the check it gave was not reproducible.
  std::vector<std::array<Vector3, 3>> triangles;
  std::vector<double> cumulative_area;
  double total_area = 0;
  for (auto f : faces(c.mesh)) {
    std::array<Vector3, 3> t;
    int k = 0;
    for (auto v : vertices_around_face(halfedge(f, c.mesh), c.mesh)) {
      const auto& p = c.mesh.point(v);
      t[std::size_t(k++)] = Vector3(p.x(), p.y(), p.z());
    }
    total_area += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
    triangles.push_back(t);
    cumulative_area.push_back(total_area);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double max_gap = 0;
  for (int k = 0; k < 50000; ++k) {
    const std::size_t t = std::min<std::size_t>(
        std::size_t(std::lower_bound(cumulative_area.begin(), cumulative_area.end(), unit(rng) * total_area) -
                    cumulative_area.begin()),
        triangles.size() - 1);
    const double a = std::sqrt(unit(rng)), b = unit(rng);
    const Vector3 q = (1 - a) * triangles[t][0] + a * (1 - b) * triangles[t][1] + a * b * triangles[t][2];
    max_gap = std::max(max_gap, nearest_in(xs, q, std::size_t(-1), 3 * h));
  }
  // The covering radius of a random Poisson-disk set is not bounded by its spacing: 2M points of this
  // generator find a gap of 1.0016 h, CGAL's generator (other points) one of 1.017 h. Documented: 1.05 h.
  EXPECT_LT(max_gap, 1.05 * h);
  RecordProperty("min_nn_over_h", std::to_string(min_nn / h));
  RecordProperty("mean_nn_over_h", std::to_string(mean_nn / h));
  RecordProperty("max_gap_over_h", std::to_string(max_gap / h));
}

// A procedural closed mesh, the unit cube split in 12 triangles: these tests need no data file.
pmorph::Triangle_soup unit_cube_soup() {
  pmorph::Triangle_soup cube;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return cube;
}

TEST(MeshSampling, DeterministicForASeedWhateverTheThreads) {
  const pmorph::Triangle_soup cube = unit_cube_soup();
  pmorph::Mesh_sampling_options options;
  options.spacing = 0.05;
  options.seed = 42;
  Oriented_point_cloud one, two, other_seed;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = pmorph::sample_triangle_soup(cube, options);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = pmorph::sample_triangle_soup(cube, options);
  }
  expect_identical(one, two);
  options.seed = 43;
  other_seed = pmorph::sample_triangle_soup(cube, options);
  EXPECT_NE(one.points[0], other_seed.points[0]);
  // Outward normals from the vertex order: on the face x = 1 the normal is +x.
  for (std::size_t i = 0; i < one.size(); ++i)
    if (one.points[i].x() == 1.0 && one.points[i].y() > 0 && one.points[i].y() < 1 && one.points[i].z() > 0 &&
        one.points[i].z() < 1) {
      EXPECT_EQ(one.normals[i], Vector3(1, 0, 0));
    }
}

TEST(MeshSampling, MeshFilesAreSampledByReadPointCloud) {
  Temp_dir dir;
  const std::string off = "OFF\n# a tetrahedron\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string obj = "# tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1 3 2\nf 1//1 2//1 4//1\nf -4 -1 -2\nf 2 3 4\n";
  std::string stl = "solid t\n";
  const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (auto& t : f) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) stl += "   vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " + std::to_string(v[k][2]) + "\n";
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid t\n";
  std::string binary_stl(80, ' ');
  std::uint32_t count = 4;
  binary_stl.append(reinterpret_cast<const char*>(&count), 4);
  for (auto& t : f) {
    float record[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) record[3 + 3 * k + c] = float(v[t[k]][c]);
    binary_stl.append(reinterpret_cast<const char*>(record), 48);
    binary_stl.append(2, '\0');
  }
  binary_stl.replace(0, 5, "solid");  // binary files starting with "solid" exist: the size decides
  pmorph::Read_options options;
  options.sample_spacing = 0.05;
  std::vector<Oriented_point_cloud> clouds;
  for (auto [name, bytes] : {std::pair{"t.off", off}, {"t.obj", obj}, {"t.stl", stl}, {"b.stl", binary_stl}}) {
    SCOPED_TRACE(name);
    pmorph::Read_report report;
    clouds.push_back(pmorph::read_point_cloud(dir.write(name, bytes), options, &report));
    EXPECT_TRUE(report.sampled_from_mesh);
    EXPECT_EQ(report.mesh_triangles, 4u);
    EXPECT_NEAR(report.surface_area, 1.5 + std::sqrt(3.0) / 2, 1e-12);
    // Every sample on the tetrahedron's boundary, normals pointing away from its centroid.
    for (std::size_t i = 0; i < clouds.back().size(); ++i) {
      const Vector3& p = clouds.back().points[i];
      const double on_slanted = std::abs(p.sum() - 1);
      const double on_axis_plane = std::min({std::abs(p.x()), std::abs(p.y()), std::abs(p.z())});
      ASSERT_LT(std::min(on_slanted, on_axis_plane), 1e-7);
      ASSERT_GT((p - Vector3(0.25, 0.25, 0.25)).dot(clouds.back().normals[i]), 0);
    }
  }
  // Same triangles, same order, same seed: the same samples from every format.
  expect_identical(clouds[0], clouds[1]);
  expect_identical(clouds[0], clouds[2]);
}

TEST(MeshSampling, BadParameters) {
  pmorph::Triangle_soup soup;
  soup.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  soup.triangles = {{0, 1, 2}};
  pmorph::Mesh_sampling_options options;
  options.spacing = -1;
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), pmorph::Parameter_error);
  options.spacing = 1e-9;  // 1e18 samples
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), pmorph::Parameter_error);
  options.spacing = 0.1;
  options.oversampling = 0.5;
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), pmorph::Parameter_error);
  options.oversampling = 5;
  soup.triangles = {{0, 1, 1}};
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), Input_error);
  soup.triangles = {{0, 1, 7}};
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), Input_error);
}

// ----------------------------------------------------------------------------- stratified mesh sampling

/// Area-uniform random points on the mesh from this test's own generator (std::mt19937_64, a fixed seed),
/// independent of pmorph's samplers.
std::vector<Vector3> uniform_points_on(const pmorph::Triangle_mesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<std::array<Vector3, 3>> triangles;
  std::vector<double> cumulative_area;
  double total_area = 0;
  for (auto f : faces(mesh)) {
    std::array<Vector3, 3> t;
    int k = 0;
    for (auto v : vertices_around_face(halfedge(f, mesh), mesh)) {
      const auto& p = mesh.point(v);
      t[std::size_t(k++)] = Vector3(p.x(), p.y(), p.z());
    }
    total_area += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
    triangles.push_back(t);
    cumulative_area.push_back(total_area);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vector3> points;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t t = std::min<std::size_t>(
        std::size_t(std::lower_bound(cumulative_area.begin(), cumulative_area.end(), unit(rng) * total_area) -
                    cumulative_area.begin()),
        triangles.size() - 1);
    const double a = std::sqrt(unit(rng)), b = unit(rng);
    points.push_back((1 - a) * triangles[t][0] + a * (1 - b) * triangles[t][1] + a * b * triangles[t][2]);
  }
  return points;
}

/// Distance from q to the nearest of `points`, brute force over the cells of a uniform grid of cell `cell`
/// (rings searched until the nearest found is certain; independent of pmorph's neighbour search).
class Brute_nearest {
 public:
  Brute_nearest(const std::vector<Vector3>& points, double cell) : points_(points), cell_(cell) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[key(points[i])].push_back(i);
  }
  double distance(const Vector3& q) const {
    const auto c = key(q);
    double best = HUGE_VAL;
    for (long ring = 0;; ++ring) {
      // Every point outside the rings searched so far is farther than ring * cell.
      if (best <= double(ring - 1) * cell_ && ring > 0) return best;
      if (ring > 64) return best;
      for (long dx = -ring; dx <= ring; ++dx)
        for (long dy = -ring; dy <= ring; ++dy)
          for (long dz = -ring; dz <= ring; ++dz) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
            const auto it = cells_.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == cells_.end()) continue;
            for (std::size_t i : it->second) best = std::min(best, (points_[i] - q).norm());
          }
    }
  }

 private:
  std::array<long, 3> key(const Vector3& p) const {
    return {long(std::floor(p.x() / cell_)), long(std::floor(p.y() / cell_)), long(std::floor(p.z() / cell_))};
  }
  const std::vector<Vector3>& points_;
  double cell_;
  std::map<std::array<long, 3>, std::vector<std::size_t>> cells_;
};

pmorph::Mesh_sampling_options stratified_options(double spacing_fraction, std::uint64_t seed) {
  pmorph::Mesh_sampling_options options;
  options.method = pmorph::Mesh_sampling_method::stratified;
  options.spacing_fraction = spacing_fraction;
  options.seed = seed;
  return options;
}

const Sampling_case& fandisk_stratified() {
  static const Sampling_case c = sample_fandisk(stratified_options(0.005, 3));
  return c;
}

TEST(MeshSampling, StratifiedGivesExactlyNSamplesOnTheirFacesWithTheirNormals) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const auto& c = fandisk_stratified();
  const double h = c.spacing;
  // Exactly the hexagonal packing's count, rounded.
  const double expected = 2 * c.report.surface_area / (std::sqrt(3.0) * h * h);
  EXPECT_EQ(double(c.samples.size()), std::round(expected));
  EXPECT_EQ(c.report.candidates, c.samples.size());
  ASSERT_EQ(c.report.triangle_of_sample.size(), c.samples.size());
  expect_samples_on_their_faces_with_their_normals(c);
}

// The stratification's own bound: the surface is one line of N strata of equal area (triangles one after the
// other, each a contiguous interval), one uniform sample per stratum. A region that is one interval of that
// line, of area a (a / (A / N) strata), holds every stratum wholly inside it and at most two partial ones, so
// its count differs from a N / A by less than 2, whatever the seed (an independent uniform sampler's count
// would spread by sqrt(a N / A)). Such regions are the triangles, and inside a triangle the cells of its
// regular 4^L-split (the curve runs through each cell before the next).
TEST(MeshSampling, StratifiedCountsFollowTheAreaWithinTwo) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const auto& c = fandisk_stratified();
  const double per_area = double(c.samples.size()) / c.report.surface_area;
  std::vector<double> count(num_faces(c.mesh), 0.0);
  for (std::size_t t : c.report.triangle_of_sample) ++count[t];
  double worst = 0, chi2 = 0;
  std::size_t k = 0;
  for (auto f : faces(c.mesh)) {
    const double expected = CGAL::Polygon_mesh_processing::face_area(f, c.mesh) * per_area;
    worst = std::max(worst, std::abs(count[k] - expected));
    chi2 += (count[k] - expected) * (count[k] - expected) / expected;
    ++k;
  }
  EXPECT_LT(worst, 2.0);
  RecordProperty("fandisk_worst_triangle_count_error", std::to_string(worst));
  RecordProperty("fandisk_triangle_chi2_over_triangles", std::to_string(chi2 / double(k)));

  // One scalene, oblique triangle, with zero-area ones before, between and after (never sampled): the cells of
  // its 4^L-split, by barycentric coordinates (cell (i, j, up or down) of the lattice of 2^L steps).
  pmorph::Triangle_soup soup;
  soup.vertices = {{0.1, -0.2, 0.3}, {3.0, 0.5, 0.2}, {1.0, 2.0, 1.4}, {2.0, 2.0, 2.0}};
  soup.triangles = {{3, 3, 3}, {0, 1, 1}, {0, 1, 2}, {0, 0, 2}, {3, 1, 3}};
  pmorph::Mesh_sampling_options options = stratified_options(0, 9);
  options.spacing = 0.01;
  pmorph::Mesh_sampling_report report;
  const Oriented_point_cloud cloud = pmorph::sample_triangle_soup(soup, options, &report);
  EXPECT_EQ(report.degenerate_triangles, 4u);
  const Vector3 a = soup.vertices[0], b = soup.vertices[1], cc = soup.vertices[2];
  const Vector3 normal = (b - a).cross(cc - a).normalized();
  ASSERT_GT(cloud.size(), 30000u);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(report.triangle_of_sample[i], 2u);
    ASSERT_GT(cloud.normals[i].dot(normal), 1 - 1e-15);
  }
  for (int level = 1; level <= 5; ++level) {
    const long steps = 1L << level;
    std::map<std::array<long, 3>, double> cells;
    for (const Vector3& p : cloud.points) {
      // Barycentric coordinates of p (on the plane: its distance to it is checked below).
      const Vector3 e0 = b - a, e1 = cc - a, d = p - a;
      const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = d.dot(e0), d21 = d.dot(e1);
      const double det = d00 * d11 - d01 * d01;
      const double v = (d11 * d20 - d01 * d21) / det, w = (d00 * d21 - d01 * d20) / det, u = 1 - v - w;
      ASSERT_LT(std::abs(d.dot(normal)), 1e-12);
      ASSERT_GE(std::min({u, v, w}), -1e-12);
      const long i = long(std::floor(u * double(steps))), j = long(std::floor(v * double(steps))),
                 l = long(std::floor(w * double(steps)));
      ++cells[{i, j, i + j + l == steps - 1 ? 1L : 0L}];  // upright cells: i + j + l = steps - 1
    }
    const double expected = double(cloud.size()) / double(steps * steps);
    ASSERT_EQ(cells.size(), std::size_t(steps * steps)) << "level " << level;
    double level_worst = 0;
    for (const auto& cell : cells) level_worst = std::max(level_worst, std::abs(cell.second - expected));
    EXPECT_LT(level_worst, 2.0) << "level " << level << ", " << expected << " samples expected per cell";
  }
}

// Coverage: dense independent points on fandisk all have a sample nearby. Inside one triangle the samples of
// an interval of the curve fill a compact patch (at most two adjacent cells of its 4-split of comparable
// area); where a stratum straddles two triangles consecutive in the Morton order its sample may fall in the
// other one, so the covering radius exceeds the Poisson-disk set's ~1.05 h. Measured with 2M points, seeds 3, 4
// and 5 (Poisson disk in brackets): 1.32-1.35 h (1.05-1.06 h) at h = 0.5 % of the diagonal, 1.26-1.45 h
// (0.99-1.04 h) at 1 %, 1.30-1.39 h (1.05-1.11 h) at 0.133 %; 99 % of the points within 0.88-0.91 h (0.71-0.72 h).
// Bound: 1.5 h.
TEST(MeshSampling, StratifiedCoveringRadius) {
  PMORPH_REQUIRE_CGAL_DATA(path, "meshes/fandisk.off");
  const auto& c = fandisk_stratified();
  const double h = c.spacing;
  const Brute_nearest nearest(c.samples.points, 2 * h);
  double max_gap = 0;
  for (const Vector3& q : uniform_points_on(c.mesh, 400000, 17)) max_gap = std::max(max_gap, nearest.distance(q));
  EXPECT_LT(max_gap, 1.5 * h);
  RecordProperty("max_gap_over_h", std::to_string(max_gap / h));
}

TEST(MeshSampling, StratifiedDeterministicForASeedWhateverTheThreads) {
  const pmorph::Triangle_soup cube = unit_cube_soup();
  pmorph::Mesh_sampling_options options = stratified_options(0, 42);
  options.spacing = 0.01;  // ~69k samples: 17 chunks of the parallel loop
  Oriented_point_cloud one, two, other_seed;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = pmorph::sample_triangle_soup(cube, options);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = pmorph::sample_triangle_soup(cube, options);
  }
  ASSERT_GT(one.size(), 60000u);
  expect_identical(one, two);
  options.seed = 43;
  other_seed = pmorph::sample_triangle_soup(cube, options);
  ASSERT_EQ(other_seed.size(), one.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < one.size(); ++i) same += one.points[i] == other_seed.points[i];
  EXPECT_EQ(same, 0u);
}

TEST(MeshSampling, StratifiedProgressAndCancellation) {
  const pmorph::Triangle_soup cube = unit_cube_soup();
  pmorph::Mesh_sampling_options options = stratified_options(0, 1);
  options.spacing = 0.004;  // ~430k samples
  std::vector<double> reports;
  std::mutex mutex;
  options.callback = [&](double f) {
    const std::lock_guard<std::mutex> lock(mutex);
    reports.push_back(f);
    return true;
  };
  const Oriented_point_cloud all = pmorph::sample_triangle_soup(cube, options);
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.front(), 0.0);
  EXPECT_EQ(reports.back(), 1.0);
  for (double cut : {0.0, 0.1, 0.5, 0.999}) {
    double refused = -1;
    options.callback = [&](double f) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (f < cut) return true;
      if (refused < 0) refused = f;
      return false;
    };
    EXPECT_THROW(pmorph::sample_triangle_soup(cube, options), pmorph::Operation_cancelled) << "cut at " << cut;
    EXPECT_GE(refused, cut);
  }
}

TEST(MeshSampling, ReadPointCloudSamplesMeshesByTheChosenMethod) {
  Temp_dir dir;
  const std::string off = dir.write("t.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  pmorph::Read_options read;
  read.sample_spacing = 0.02;
  read.seed = 5;
  read.sample_method = pmorph::Mesh_sampling_method::stratified;
  const Oriented_point_cloud cloud = pmorph::read_point_cloud(off, read);
  pmorph::Mesh_sampling_options options = stratified_options(0, 5);
  options.spacing = 0.02;
  expect_identical(cloud, pmorph::sample_triangle_soup(pmorph::read_triangle_soup(off), options));
  const double area = 1.5 + std::sqrt(3.0) / 2;
  EXPECT_EQ(double(cloud.size()), std::round(2 * area / (std::sqrt(3.0) * 0.02 * 0.02)));
}

TEST(MeshSampling, StratifiedBadParameters) {
  pmorph::Triangle_soup soup;
  soup.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  soup.triangles = {{0, 1, 2}};
  pmorph::Mesh_sampling_options options = stratified_options(0, 0);
  options.spacing = -1;
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), pmorph::Parameter_error);
  options.spacing = std::nan("");
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), pmorph::Parameter_error);
  options.spacing = 1e-9;  // 1e18 samples: refused before any work, the estimate without candidates
  try {
    pmorph::sample_triangle_soup(soup, options);
    ADD_FAILURE() << "no error";
  } catch (const pmorph::Parameter_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("max_points"), std::string::npos) << message;
    EXPECT_EQ(message.find("candidates"), std::string::npos) << message;
  }
  options.spacing = 10;  // larger than the triangle: one sample
  EXPECT_EQ(pmorph::sample_triangle_soup(soup, options).size(), 1u);
  soup.triangles = {{0, 1, 1}};
  EXPECT_THROW(pmorph::sample_triangle_soup(soup, options), Input_error);
}

// The unit cube's 12 edges are sharp (90 degrees), its 6 face diagonals flat: with sharp_edge_angle each edge
// gets ceil(1 / h) - 1 samples at most h apart, each corner one; the samples lie on their edge (two
// coordinates in {0, 1}, three at a corner) with the mean of the faces' outward normals there, and the surface
// samples before them are those drawn without the option.
TEST(MeshSampling, SharpEdgesAreSampledWithTheirMeanNormal) {
  const pmorph::Triangle_soup cube = unit_cube_soup();
  for (const auto method : {pmorph::Mesh_sampling_method::sample_elimination, pmorph::Mesh_sampling_method::stratified}) {
    SCOPED_TRACE(method == pmorph::Mesh_sampling_method::stratified ? "stratified" : "sample elimination");
    pmorph::Mesh_sampling_options options;
    options.spacing = 0.3;  // 4 pieces per edge: 3 samples inside each
    options.method = method;
    options.seed = 7;
    const Oriented_point_cloud surface = pmorph::sample_triangle_soup(cube, options);
    options.sharp_edge_angle = 30;
    pmorph::Mesh_sampling_report report;
    const Oriented_point_cloud all = pmorph::sample_triangle_soup(cube, options, &report);
    ASSERT_EQ(report.sharp_edge_samples, 12u * 3u + 8u);
    ASSERT_EQ(all.size(), surface.size() + report.sharp_edge_samples);
    ASSERT_EQ(report.triangle_of_sample.size(), all.size());
    for (std::size_t i = 0; i < surface.size(); ++i) {
      ASSERT_EQ(all.points[i], surface.points[i]) << i;
      ASSERT_EQ(all.normals[i], surface.normals[i]) << i;
    }
    std::map<std::array<int, 3>, std::vector<double>> along_edge;  // per edge (free axis: -1), free coordinates
    std::size_t corners = 0;
    for (std::size_t i = surface.size(); i < all.size(); ++i) {
      const Vector3& p = all.points[i];
      Vector3 expected = Vector3::Zero();
      std::array<int, 3> edge{};
      int free_axis = -1, fixed = 0;
      for (int k = 0; k < 3; ++k) {
        if (p[k] == 0 || p[k] == 1) {
          expected[k] = p[k] == 1 ? 1 : -1;
          edge[std::size_t(k)] = int(p[k]);
          ++fixed;
        } else {
          edge[std::size_t(k)] = -1;
          free_axis = k;
        }
      }
      ASSERT_GE(fixed, 2) << "sample " << i << " (" << p.transpose() << ") is not on an edge of the cube";
      EXPECT_LT((all.normals[i] - expected.normalized()).norm(), 1e-12) << i;
      const auto& tri = cube.triangles[report.triangle_of_sample[i]];
      const Vector3 &a = cube.vertices[tri[0]], &b = cube.vertices[tri[1]], &c = cube.vertices[tri[2]];
      EXPECT_LT(std::abs((b - a).cross(c - a).normalized().dot(p - a)), 1e-15) << "off its triangle: " << i;
      if (fixed == 3) ++corners;
      else along_edge[edge].push_back(p[free_axis]);
    }
    EXPECT_EQ(corners, 8u);
    ASSERT_EQ(along_edge.size(), 12u);
    for (auto& [edge, coordinates] : along_edge) {
      coordinates.push_back(0);
      coordinates.push_back(1);
      std::sort(coordinates.begin(), coordinates.end());
      for (std::size_t k = 1; k < coordinates.size(); ++k) EXPECT_LE(coordinates[k] - coordinates[k - 1], 0.3);
    }
    options.sharp_edge_angle = 100;  // above the cube's 90 degrees: none
    EXPECT_EQ(pmorph::sample_triangle_soup(cube, options).size(), surface.size());
    for (const double bad : {-1.0, 180.0, std::nan("")}) {
      options.sharp_edge_angle = bad;
      EXPECT_THROW(pmorph::sample_triangle_soup(cube, options), pmorph::Parameter_error) << bad;
    }
  }
}

// ------------------------------------------------------------------------------------------- bad input

struct Bad_file {
  const char* name;
  std::string bytes;
  std::vector<std::string> message_parts;  // all must appear in the error
};

std::string binary_ply_header(std::uint64_t count) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(count) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}
std::string floats(std::initializer_list<float> values) {
  std::string s;
  for (float v : values) s.append(reinterpret_cast<const char*>(&v), 4);
  return s;
}

TEST(BadInput, EachGivesALocatedInputError) {
  const std::string ascii_header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nend_header\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Bad_file> cases = {
      {"empty.ply", "", {"empty file"}},
      {"empty.xyz", "", {"empty file"}},
      {"comments.xyz", "# nothing\n\n", {"no point"}},
      {"empty.off", "", {"empty file"}},
      {"empty.stl", "", {"empty file"}},
      {"nan.xyz", "1 2 3\n4 5 6\nnan 1 2\n", {"line 3", "non-finite"}},
      {"inf.pwn", "1 2 3 0 0 1\n4 5 inf 0 0 1\n", {"line 2", "non-finite"}},
      {"word.xyz", "1 2 3\n4 five 6\n", {"line 2", "not a number", "'five'"}},
      {"columns.xyz", "1 2 3\n4 5 6 7\n", {"line 2", "expected 3 values"}},
      {"four.xyz", "1 2 3 4\n", {"line 1", "found 4 values"}},
      {"zero.xyz", "1 2 3 0 0 0\n", {"line 1", "zero normal"}},
      {"magic.ply", "plx\nformat ascii 1.0\n", {"not a PLY file"}},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", {"end_header"}},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", {"line 2", "unknown PLY format"}},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", {"lacks scalar x, y or z"}},
      {"short.ply", ascii_header + "0 0 0\n1 1 1\n", {"vertex 2 of 3", "data ends", "truncated"}},
      {"shortline.ply", ascii_header + "0 0 0\n1 1\n2 2 2\n", {"line 9", "vertex 1 of 3", "line ends"}},
      {"long.ply", ascii_header + "0 0 0\n1 1 1\n2 2 2\n3 3 3\n", {"line 11", "counts do not match"}},
      {"nan.ply", ascii_header + "0 0 0\n1 nan 1\n2 2 2\n", {"line 9", "vertex 1 of 3", "non-finite"}},
      {"word.ply", ascii_header + "0 0 0\n1 y 1\n2 2 2\n", {"line 9", "not a number", "'y'"}},
      {"truncated.ply", binary_ply_header(3) + floats({0, 0, 0, 1, 1, 1, 2}), {"vertex 2 of 3", "byte", "truncated"}},
      {"huge.ply", binary_ply_header(4000000000ull) + floats({0, 0, 0}), {"vertex 1 of 4000000000", "truncated"}},
      {"trailing.ply", binary_ply_header(1) + floats({0, 0, 0, 1, 1, 1}), {"12 bytes after the last element"}},
      {"nanbin.ply", binary_ply_header(2) + floats({0, 0, 0, 1, nan, 1}), {"vertex 1 of 2", "non-finite"}},
      {"zero.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                   "property float nx\nproperty float ny\nproperty float nz\nend_header\n0 0 0 0 0 0\n", {"line 11", "zero normal"}},
      {"partial.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float nx\nend_header\n0 0 0 1\n", {"some of nx, ny, nz"}},
      {"none.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
                   "end_header\n", {"0 vertices"}},
      {"magic.off", "ONF\n", {"not an OFF file"}},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", {"line 6", "face 0", "out of range"}},
      {"short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", {"vertex 2 of 3", "truncated"}},
      {"huge.off", "OFF\n999999999999 1 0\n0 0 0\n", {"vertex 1 of 999999999999", "truncated"}},
      {"nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", {"line 4", "non-finite"}},
      {"long.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", {"line 7", "counts do not match"}},
      {"flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", {"no triangle of positive area"}},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", {"line 4", "out of range"}},
      {"word.obj", "v 0 0 0\nv 1 x 0\n", {"line 2", "not a number"}},
      {"noface.obj", "v 0 0 0\n", {"no face"}},
      {"truncated.stl", std::string(80, ' ') + std::string("\x05\0\0\0", 4) + std::string(60, '\0'), {"does not match its triangle count"}},
      {"bad.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0\n", {"line 5", "expected 3 coordinates"}},
      {"unknown.las", "LASF", {"unknown point-cloud extension"}},
  };
  Temp_dir dir;
  for (const Bad_file& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.write(c.name, c.bytes);
    const std::string message = read_error(path);
    ASSERT_FALSE(message.empty()) << "no Input_error";
    EXPECT_EQ(message.rfind(path, 0), 0u) << "the message must start with the file name: " << message;
    for (const std::string& part : c.message_parts) EXPECT_NE(message.find(part), std::string::npos) << message;
  }
  EXPECT_NE(read_error(dir.file("missing.ply")).find("cannot open"), std::string::npos);
  fs::create_directories(dir.file("folder.ply"));
  EXPECT_NE(read_error(dir.file("folder.ply")).find("directory"), std::string::npos);
  EXPECT_NE(mesh_error(dir.write("cloud.ply", binary_ply_header(1) + floats({0, 0, 0}))).find("no face"), std::string::npos);
}

}  // namespace
