// The pmorph command as a user runs it: help, version, exit statuses, global options on either side of the
// command name, the JSON report, and the info and sample commands on real files.
#include "cli_test.h"
#include "test_data.h"

#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/write_point_cloud.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>


#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace {

namespace fs = std::filesystem;

using pmorph_test::Cli_run;

class Cli : public pmorph_test::Cli_test {
 protected:
  /// A small cloud on a sphere of radius 2 (with or without normals).
  std::string sphere(const std::string& name, bool normals) const {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g;
    pmorph::Oriented_point_cloud c;
    for (int i = 0; i < 400; ++i) {
      pmorph::Vector3 d(g(rng), g(rng), g(rng));
      d.normalize();
      c.points.push_back(2 * d);
      if (normals) c.normals.push_back(d);
    }
    pmorph::write_point_cloud(file(name), c);
    return file(name);
  }
};

TEST_F(Cli, HelpAndVersion) {
  Cli_run r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  EXPECT_NE(r.out.find("sample"), std::string::npos);
  EXPECT_NE(r.out.find("--threads"), std::string::npos);
  r = run("info --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--sample-spacing"), std::string::npos);
  EXPECT_NE(r.out.find("--require-normals"), std::string::npos);
  r = run("sample --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--spacing"), std::string::npos);
  r = run("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("pmorph ", 0), 0u) << r.out;
}

TEST_F(Cli, BadUsageExitsWith2) {
  EXPECT_EQ(run("").status, 2);
  Cli_run r = run("frobnicate x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos) << r.err;
  EXPECT_EQ(run("info").status, 2);                           // missing input
  EXPECT_EQ(run("info a.ply --no-such-option").status, 2);
  EXPECT_EQ(run("--threads -3 info a.ply").status, 2);
  EXPECT_EQ(run("--threads two info a.ply").status, 2);
  const std::string cloud = sphere("s.ply", true);
  r = run("info '" + cloud + "' --sample-spacing 0%");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--sample-spacing"), std::string::npos) << r.err;
  EXPECT_EQ(run("sample '" + cloud + "' -o '" + file("o.las") + "'").status, 2);  // unknown output format
}

TEST_F(Cli, BadInputExitsWith1AndNamesTheFile) {
  Cli_run r = run("info '" + file("missing.ply") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing.ply"), std::string::npos) << r.err;
  std::ofstream(file("bad.xyz")) << "1 2 3\n4 5 x\n";
  r = run("info '" + file("bad.xyz") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.xyz: line 2"), std::string::npos) << r.err;
  const std::string bare = sphere("bare.xyz", false);
  r = run("info --require-normals '" + bare + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("normals are required"), std::string::npos) << r.err;
}

TEST_F(Cli, InfoReportsTheCloudInJsonWithGlobalOptionsAfterTheCommand) {
  const std::string cloud = sphere("s.ply", true);
  Cli_run r = run("info '" + cloud + "' --json --threads 1 --seed 9 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["command"], "info");
  EXPECT_EQ(j["input"]["points"], 400);
  EXPECT_EQ(j["normals_present"], true);
  // A sphere of radius 2 sampled by 400 points: bbox within [-2, 2]^3, touching it closely.
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(double(j["bbox"]["max"][a]), 2.0);
    EXPECT_GT(double(j["bbox"]["max"][a]), 1.9);
    EXPECT_GE(double(j["bbox"]["min"][a]), -2.0);
  }
  const double diagonal = j["diagonal"];
  EXPECT_GT(diagonal, 1.9 * 2 * std::sqrt(3.0));
  EXPECT_LE(diagonal, 4 * std::sqrt(3.0));
  // Mean nearest-neighbour distance of 400 random points on area 16 pi: about 0.5 / sqrt(density).
  const double expected = 0.5 / std::sqrt(400 / (16 * M_PI));
  EXPECT_GT(double(j["mean_spacing"]), 0.7 * expected);
  EXPECT_LT(double(j["mean_spacing"]), 1.3 * expected);
  // Global options before the command give the same report.
  Cli_run before = run("--json --threads 1 --quiet info '" + cloud + "'");
  ASSERT_EQ(before.status, 0);
  nlohmann::json k = nlohmann::json::parse(before.out);
  EXPECT_EQ(k["mean_spacing"], j["mean_spacing"]);
  // Human-readable form.
  r = run("info '" + cloud + "'");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("points:        400"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("normals:       present"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoSaysWhenNormalsAreAbsent) {
  Cli_run r = run("--json info '" + sphere("bare.xyz", false) + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["normals_present"], false);
}

TEST_F(Cli, SampleWritesAPoissonDiskCloudDeterministically) {
  const std::string off = file("tetra.off");
  std::ofstream(off) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  Cli_run r = run("sample '" + off + "' -o '" + file("a.ply") + "' --spacing 0.05 --seed 4 --threads 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["command"], "sample");
  EXPECT_EQ(double(j["parameters"]["spacing"]), 0.05);
  const double area = 1.5 + std::sqrt(3.0) / 2;
  const double expected = 2 * area / (std::sqrt(3.0) * 0.05 * 0.05);
  const std::size_t n = j["output"]["points"];
  EXPECT_LE(std::abs(double(n) - expected), 1.0);
  pmorph::Read_options strict;
  strict.require_normals = true;
  pmorph::Oriented_point_cloud a = pmorph::read_point_cloud(file("a.ply"), strict);
  EXPECT_EQ(a.size(), n);
  // Same seed with 2 threads, written as ASCII PLY: the same doubles.
  r = run("--threads 2 sample '" + off + "' -o '" + file("b.ply") + "' --spacing 0.05 --seed 4 --ascii --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet
  pmorph::Oriented_point_cloud b = pmorph::read_point_cloud(file("b.ply"), strict);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
  // A percentage of the diagonal (sqrt 2 for the unit tetrahedron's bbox diagonal sqrt 3).
  r = run("--json sample '" + off + "' -o '" + file("c.xyz") + "' --spacing 5%");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(double(nlohmann::json::parse(r.out)["parameters"]["spacing"]), 0.05 * std::sqrt(3.0), 1e-15);
}

TEST_F(Cli, SampleStratifiedGivesExactlyTheCountDeterministically) {
  const std::string off = file("tetra.off");
  std::ofstream(off) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string args = "' --spacing 0.02 --seed 4 --sampling stratified";
  Cli_run r = run("--threads 1 --json sample '" + off + "' -o '" + file("s1.ply") + args);
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameters"]["sampling"], "stratified");
  const double area = 1.5 + std::sqrt(3.0) / 2;
  const std::size_t n = j["output"]["points"];
  EXPECT_EQ(double(n), std::round(2 * area / (std::sqrt(3.0) * 0.02 * 0.02)));  // exactly, not within 1
  r = run("--threads 2 sample '" + off + "' -o '" + file("s2.ply") + args + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  pmorph::Read_options strict;
  strict.require_normals = true;
  const pmorph::Oriented_point_cloud a = pmorph::read_point_cloud(file("s1.ply"), strict),
                                     b = pmorph::read_point_cloud(file("s2.ply"), strict);
  ASSERT_EQ(a.size(), n);
  ASSERT_EQ(b.size(), n);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(a.points[i], b.points[i]);
  // The default is the Poisson-disk sampler, and an unknown method is a usage error.
  r = run("--json sample '" + off + "' -o '" + file("p.ply") + "' --spacing 0.02 --seed 4");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["parameters"]["sampling"], "poisson");
  EXPECT_EQ(run("sample '" + off + "' -o '" + file("x.ply") + "' --sampling random").status, 2);
}

TEST_F(Cli, MeshInputsCanBeSampledStratified) {
  PMORPH_REQUIRE_CGAL_DATA(mesh, "meshes/fandisk.off");
  Cli_run r = run("info '" + mesh + "' --json --sample-spacing 1% --sample-method stratified");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"]["mesh"]["sample_method"], "stratified");
  const double area = j["input"]["mesh"]["surface_area"], h = j["input"]["mesh"]["sample_spacing"];
  EXPECT_EQ(double(j["input"]["points"]), std::round(2 * area / (std::sqrt(3.0) * h * h)));
  r = run("info '" + mesh + "' --json --sample-spacing 1%");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["input"]["mesh"]["sample_method"], "poisson");
  EXPECT_EQ(run("info '" + mesh + "' --sample-method grid").status, 2);
}

// The unit cube's 12 edges are sharp: at spacing 0.3 each gets 3 samples inside and each corner one, 44 in all
// (test_io checks where they lie), by `sample --sharp-edges` and by a mesh input's `--sample-sharp-edges`.
TEST_F(Cli, SharpEdgesOfMeshesCanBeSampled) {
  const std::string off = file("cube.off");
  std::ofstream(off) << pmorph_test::unit_cube_off;
  Cli_run r = run("--json sample '" + off + "' -o '" + file("plain.ply") + "' --spacing 0.3 --sampling stratified");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t plain = nlohmann::json::parse(r.out)["output"]["points"];
  r = run("--json sample '" + off + "' -o '" + file("sharp.ply") + "' --spacing 0.3 --sampling stratified --sharp-edges 30");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameters"]["sharp_edges"], 30.0);
  EXPECT_EQ(j["sharp_edge_samples"], 44u);
  EXPECT_EQ(j["output"]["points"], plain + 44);
  r = run("info '" + off + "' --json --sample-spacing 0.3 --sample-method stratified --sample-sharp-edges 30");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"]["mesh"]["sharp_edge_samples"], 44u);
  EXPECT_EQ(j["input"]["points"], plain + 44);
  r = run("info '" + off + "' --json --sample-spacing 0.3 --sample-method stratified");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["input"]["mesh"]["sharp_edge_samples"], 0u);
  EXPECT_EQ(run("sample '" + off + "' -o '" + file("x.ply") + "' --sharp-edges -1").status, 2);
  EXPECT_EQ(run("info '" + off + "' --sample-sharp-edges 200").status, 2);
}

TEST_F(Cli, MeshInputsAreSampledWhenReadAsClouds) {
  PMORPH_REQUIRE_CGAL_DATA(mesh, "meshes/fandisk.off");
  Cli_run r = run("info '" + mesh + "' --json --sample-spacing 1%");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"]["normals"], "mesh faces");
  EXPECT_EQ(j["input"]["mesh"]["triangles"], 12946);
  EXPECT_NEAR(double(j["input"]["mesh"]["sample_spacing"]), 0.01 * double(j["diagonal"]), 1e-3 * double(j["diagonal"]));
}

}  // namespace
