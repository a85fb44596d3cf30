// `pmorph project`: smoothing a noisy sphere through the command line, its JSON report and its errors.
#include "cli_test.h"

#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/write_point_cloud.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>


#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace {

namespace fs = std::filesystem;

class Cli_project : public pmorph_test::Cli_test {
 protected:
  void SetUp() override {
    Cli_test::SetUp();
    // Unit sphere, 6000 samples, noise 0.005, exact normals.
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    pmorph::Oriented_point_cloud cloud;
    for (int i = 0; i < 6000; ++i) {
      const pmorph::Vector3 n = pmorph::Vector3(g(rng), g(rng), g(rng)).normalized();
      cloud.push_back(n + 0.005 * pmorph::Vector3(g(rng), g(rng), g(rng)), n);
    }
    noise_rms_ = rms(cloud);
    pmorph::write_point_cloud(file("in.ply"), cloud);
  }
  static double rms(const pmorph::Oriented_point_cloud& c) {
    double se = 0;
    for (const auto& p : c.points) se += std::pow(p.norm() - 1, 2);
    return std::sqrt(se / double(c.size()));
  }
  double noise_rms_ = 0;
};

}  // namespace

TEST_F(Cli_project, EveryModelSmoothsTheSphere) {
  for (const char* surface : {"spss", "apss", "rimls", "imls"}) {
    std::string out;
    ASSERT_EQ(run_status("--json project '" + file("in.ply") + "' -o '" + file("out.xyz") + "' --surface " + surface, &out), 0)
        << surface;
    const auto report = nlohmann::json::parse(out);
    EXPECT_EQ(report["parameters"]["surface"], surface);
    EXPECT_EQ(report["projections"]["converged"].get<int>(), 6000);
    const auto result = pmorph::read_point_cloud(file("out.xyz"));
    ASSERT_EQ(result.size(), 6000u);
    EXPECT_LT(rms(result), 0.5 * noise_rms_) << surface;
  }
  // A scale given as a percentage of the diagonal (2 sqrt 3 here), and per-point radii.
  std::string out;
  ASSERT_EQ(run_status("--json project '" + file("in.ply") + "' -o '" + file("out.ply") + "' --scale 3%", &out), 0);
  EXPECT_NEAR(nlohmann::json::parse(out)["parameters"]["support"].get<double>(), 0.03 * 2 * std::sqrt(3.0), 1e-3);
  ASSERT_EQ(run_status("project '" + file("in.ply") + "' -o '" + file("out.ply") + "' --radius-factor 1.5"), 0);
  EXPECT_LT(rms(pmorph::read_point_cloud(file("out.ply"))), 0.5 * noise_rms_);
}

TEST_F(Cli_project, Errors) {
  EXPECT_EQ(run_status("project '" + file("in.ply") + "' -o '" + file("o.ply") + "' --surface mls"), 2);
  EXPECT_EQ(run_status("project '" + file("in.ply") + "' -o '" + file("o.ply") + "' --scale 1% --radius-factor 2"), 2);
  EXPECT_EQ(run_status("project '" + file("missing.ply") + "' -o '" + file("o.ply") + "'"), 1);
  EXPECT_EQ(run_status("project '" + file("in.ply") + "' -o '" + file("o.ply") + "' --scale -1"), 2);
}
