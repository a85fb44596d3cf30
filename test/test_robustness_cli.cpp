// Robustness of the pmorph command (issue 6): every operator gives byte-identical files with --threads 1
// and --threads 2; the memory budget refuses a request that would need ~100 GB, with the estimate in the
// message; an erosion that consumes the shape writes an empty result with a warning and a JSON status;
// SIGINT stops a long run with status 130 and no output file; degenerate clouds give a result or a clear
// error, never a crash.
#include "cli_test.h"

#include <pmorph/io/write_point_cloud.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using pmorph_test::Cli_run;
using pmorph_test::slurp;

class Robustness_cli : public pmorph_test::Cli_test {
 protected:
  /// A Fibonacci sphere of radius r around c with outward normals, written to `name`.
  std::string sphere(const std::string& name, int n, double r = 1, const pmorph::Vector3& c = pmorph::Vector3::Zero()) const {
    pmorph::Oriented_point_cloud cloud;
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, rho = std::sqrt(1 - z * z), t = golden * i;
      const pmorph::Vector3 u(rho * std::cos(t), rho * std::sin(t), z);
      cloud.push_back(c + r * u, u);
    }
    pmorph::write_point_cloud(file(name), cloud);
    return "'" + file(name) + "'";
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return "'" + file(name) + "'";
  }
  std::string out(const std::string& name) const { return "'" + file(name) + "'"; }
  /// Runs `pmorph args`, sending SIGINT every 0.3 s until the process is gone (a signal sent before the
  /// handler is installed is ignored: background jobs of a script start with SIGINT ignored): status 130,
  /// and neither `output` nor a temporary file of it in the directory.
  void expect_interrupted(const std::string& args, const std::string& output) const {
    std::ofstream(file("run.sh")) << "'" << PMORPH_CLI_PATH << "' " << args << " 2>/dev/null &\n"
                                  << "pid=$!\nwhile sleep 0.3 && kill -INT $pid 2>/dev/null; do :; done\n"
                                  << "wait $pid\necho $? > '" << file("status") << "'\n";
    ASSERT_EQ(std::system(("bash '" + file("run.sh") + "'").c_str()), 0);
    EXPECT_EQ(std::stoi(slurp(file("status"))), 130) << args;
    EXPECT_FALSE(fs::exists(file(output))) << args;
    for (const auto& entry : fs::directory_iterator(dir_))
      EXPECT_EQ(entry.path().filename().string().find(output), std::string::npos) << entry.path();  // no temporary
  }
  bool same_bytes(const std::string& a, const std::string& b) const {
    const std::string x = slurp(file(a)), y = slurp(file(b));
    return !x.empty() && x == y;
  }
};

// Every operator, same seed, 1 and 2 threads: the same bytes in the output file.
TEST_F(Robustness_cli, EveryOperatorIsIdenticalWithOneAndTwoThreads) {
  const std::string in = sphere("s.ply", 500);
  const std::string box = write("box.off", pmorph_test::unit_cube_off);
  const std::pair<std::string, std::string> commands[] = {
      {"project", "project " + in + " -o %.ply --surface apss"},
      {"dilate", "dilate " + in + " -o %.ply --se sphere --size 0.2 --spacing 0.1"},
      {"erode", "erode " + in + " -o %.ply --se cube --size 0.2 --spacing 0.1"},
      {"close", "close " + in + " -o %.ply --se sphere --size 0.2 --spacing 0.12"},
      {"open", "open " + in + " -o %.ply --se octahedron --size 0.2 --spacing 0.12"},
      {"chain", "chain " + in + " -o %.ply --steps dilate:sphere:0.15,erode:lp:3:0.1 --spacing 0.12"},
      {"sample", "sample " + box + " -o %.ply --spacing 0.05"},
      {"render", "render " + in + " -o %.png --resolution 96"},
  };
  for (const auto& [name, args] : commands) {
    for (const std::string threads : {"1", "2"}) {
      std::string a = args;
      a.replace(a.find('%'), 1, file(name + threads));
      const Cli_run r = run("--quiet --seed 11 --threads " + threads + " " + a);
      ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    }
    const std::string ext = name == "render" ? ".png" : ".ply";
    EXPECT_TRUE(same_bytes(name + "1" + ext, name + "2" + ext)) << name;
  }
  // collide: the JSON report without its timings.
  const std::string other = sphere("t.ply", 400, 0.8, pmorph::Vector3(1.5, 0.2, 0));
  nlohmann::json reports[2];
  for (int k = 0; k < 2; ++k) {
    const Cli_run r = run("--json --threads " + std::to_string(k + 1) + " collide " + in + " " + other + " --resolution 128");
    ASSERT_EQ(r.status, 0) << r.err;
    reports[k] = nlohmann::json::parse(r.out);
    for (const char* timing : {"build_ms", "query_ms", "seconds"}) reports[k].erase(timing);
    reports[k].erase("input_a");
    reports[k].erase("input_b");
  }
  EXPECT_EQ(reports[0], reports[1]);
}

// A spacing ~650 times finer than the input's (mean spacing ~0.08): ~8e8 output points, ~100 GB. Refused
// before any work, with the estimate in the message. close/open/chain sample each step at spacing / 3.
TEST_F(Robustness_cli, MemoryBudgetRefusesAHundredGigabyteRequest) {
  const std::string in = sphere("s.ply", 2000);
  for (const std::string command : {"dilate 1.2e-4", "erode 1.2e-4", "close 3.6e-4", "open 3.6e-4"}) {
    const std::string name = command.substr(0, command.find(' ')), spacing = command.substr(command.find(' ') + 1);
    const Cli_run r = run(name + " " + in + " -o " + out("o.ply") + " --se sphere --size 0.1 --spacing " + spacing);
    EXPECT_EQ(r.status, 1) << name;
    EXPECT_NE(r.err.find("max_points"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("GB"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--max-points"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(file("o.ply")));
    std::cout << "[ message  ] " << name << ": " << r.err;
  }
  const Cli_run chain = run("chain " + in + " -o " + out("o.ply") + " --steps close:sphere:0.1 --spacing 3.6e-4");
  EXPECT_EQ(chain.status, 1);
  EXPECT_NE(chain.err.find("max_points"), std::string::npos) << chain.err;
  // Under the default budget at a sane spacing, and a budget too small for it.
  EXPECT_EQ(run_status("--quiet dilate " + in + " -o " + out("o.ply") + " --se sphere --size 0.1 --spacing 0.1"), 0);
  const Cli_run small = run("dilate " + in + " -o " + out("p.ply") + " --se sphere --size 0.1 --spacing 0.1 --max-points 50");
  EXPECT_EQ(small.status, 1);
  EXPECT_NE(small.err.find("budget of 50 points"), std::string::npos) << small.err;
  EXPECT_EQ(run_status("dilate " + in + " -o " + out("p.ply") + " --se sphere --size 0.1 --max-points 0"), 2);
}

// pmorph sample at a spacing 10^5 times below the size of a unit cube: 2 A / (sqrt(3) h^2) = 6.93e10 samples
// (hexagonal packing of the area A = 6), refused before any work with the estimate, status 1, no file;
// --max-points lowers or raises the budget.
TEST_F(Robustness_cli, SampleRefusesASpacingAboveTheMemoryBudget) {
  const std::string box = write("box.off", pmorph_test::unit_cube_off);
  const Cli_run r = run("sample " + box + " -o " + out("o.ply") + " --spacing 1e-5");
  EXPECT_EQ(r.status, 1) << r.err;
  for (const char* part : {"max_points", "about 6.93e+10 samples", "GB", "--max-points"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in " << r.err;
  EXPECT_FALSE(fs::exists(file("o.ply")));
  std::cout << "[ message  ] sample: " << r.err;
  // Spacing 0.1: 693 samples, under the default budget; above a budget of 100 points.
  EXPECT_EQ(run_status("--quiet sample " + box + " -o " + out("o.ply") + " --spacing 0.1"), 0);
  const Cli_run small = run("sample " + box + " -o " + out("p.ply") + " --spacing 0.1 --max-points 100");
  EXPECT_EQ(small.status, 1);
  EXPECT_NE(small.err.find("budget of 100 points"), std::string::npos) << small.err;
  EXPECT_FALSE(fs::exists(file("p.ply")));
  EXPECT_EQ(run_status("--quiet sample " + box + " -o " + out("p.ply") + " --spacing 0.1 --max-points 1000"), 0);
  EXPECT_EQ(run_status("sample " + box + " -o " + out("p.ply") + " --max-points 0"), 2);
}

// An erosion (or opening) by an element larger than the shape: status 0, an empty file, a warning, and the
// JSON report says empty_result.
TEST_F(Robustness_cli, ErosionThatConsumesTheShapeWritesAnEmptyResult) {
  const std::string in = sphere("s.ply", 800);
  for (const std::string command : {"erode", "open"}) {
    const Cli_run r = run("--json " + command + " " + in + " -o " + out(command + ".ply") + " --se sphere --size 1.5 --spacing 0.1");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("warning:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("empty"), std::string::npos) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const nlohmann::json& section = command == "erode" ? j.at("morphology") : j.at("sequence");
    EXPECT_EQ(section.at("status"), "empty_result") << j.dump();
    EXPECT_EQ(section.at("points"), 0);
    EXPECT_EQ(j.at("output").at("points"), 0);
    EXPECT_TRUE(fs::exists(file(command + ".ply")));
  }
}

// SIGINT during a long dilation: status 130, nothing written, no temporary file left.
TEST_F(Robustness_cli, SigintStopsWithNoOutput) {
  const std::string in = sphere("s.ply", 3000);
  expect_interrupted("dilate " + in + " -o " + out("o.ply") + " --se sphere --size 0.1 --spacing 0.002 --max-points 10000000",
                     "o.ply");
}

// SIGINT during a long collision query or rendering (huge splats at a high resolution: minutes of
// fragments when not interrupted): status 130, no PNG, no temporary file.
TEST_F(Robustness_cli, SigintStopsCollisionAndRenderingWithNoPng) {
  const std::string in = sphere("s.ply", 3000);
  expect_interrupted("collide " + in + " " + in + " --resolution 16384 --radius 5% --png " + out("c.png"), "c.png");
  expect_interrupted("render " + in + " -o " + out("r.png") + " --resolution 4096 --radius 5%", "r.png");
}

// Degenerate clouds through dilate: a result or exit status 1 with a message, never a crash or a hang.
TEST_F(Robustness_cli, DegenerateCloudsGiveAResultOrAClearError) {
  const std::pair<std::string, std::string> clouds[] = {
      {"one_point", "0 0 0 0 0 1\n"},
      {"identical", [] {
         std::string s;
         for (int i = 0; i < 50; ++i) s += "1 2 3 0 0 1\n";
         return s;
       }()},
      {"collinear", [] {
         std::string s;
         for (int i = 0; i < 60; ++i) s += std::to_string(i * 0.01) + " 0 0 0 0 1\n";
         return s;
       }()},
      {"coplanar", [] {
         std::string s;
         for (int i = 0; i < 20; ++i)
           for (int j = 0; j < 20; ++j) s += std::to_string(i * 0.05) + " " + std::to_string(j * 0.05) + " 0 0 0 1\n";
         return s;
       }()},
      {"sparse", "0 0 0 0 0 1\n5 0 0 1 0 0\n0 5 0 0 1 0\n0 0 5 0 0 1\n"},
  };
  for (const auto& [name, text] : clouds) {
    const std::string in = write(name + ".xyz", text);
    for (const std::string command : {"dilate", "erode", "close"}) {
      const Cli_run r = run(command + " " + in + " -o " + out(name + ".ply") + " --se sphere --size 0.1");
      EXPECT_TRUE(r.status == 0 || r.status == 1) << name << " " << command << ": status " << r.status << " " << r.err;
      if (r.status == 1) {
        EXPECT_NE(r.err.find("error"), std::string::npos) << name << " " << command << ": " << r.err;
      }
      std::cout << "[ outcome  ] " << command << " " << name << ": status " << r.status << " "
                << r.err.substr(0, r.err.find('\n')) << "\n";
      // Samples 5 apart and a ball of 0.1: no surface for the closing's second step to work on.
      if (name == "sparse" && command == "close") {
        EXPECT_EQ(r.status, 1);
        EXPECT_NE(r.err.find("element scale: 0.1 is too small for the input"), std::string::npos) << r.err;
      }
    }
  }
}

}  // namespace
