// The collide and render commands, run as a user would: JSON fields, exit statuses, PNG output.
#include "cli_test.h"

#include <pmorph/io/write_point_cloud.h>
#include <pmorph/render/image.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>


#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

class Collision_cli : public pmorph_test::Cli_test {
 protected:
  void SetUp() override {
    Cli_test::SetUp();
    // A unit sphere at the origin (Fibonacci sampling, outward normals).
    pmorph::Oriented_point_cloud c;
    const int n = 6000;
    for (int i = 0; i < n; ++i) {
      const double y = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - y * y), phi = i * 2.399963229728653;
      const pmorph::Vector3 d(r * std::cos(phi), y, r * std::sin(phi));
      c.push_back(0.5 * d, d);
    }
    pmorph::write_point_cloud(file("ball.ply"), c);
  }
};

// Two balls of radius 0.5 on the view axis: centres 1.0 + g apart, so the surface gap on the axis is g.
TEST_F(Collision_cli, CollideReportsCollisionAndViewDistanceAsJson) {
  std::string out;
  const std::string ball = "'" + file("ball.ply") + "'";
  ASSERT_EQ(run_status("--json collide " + ball + " " + ball +
                    " --transform-b 1,0,0,0,0,1,0,0,0,0,1,-1.2,0,0,0,1 --resolution 255",
                &out),
            0);
  nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_FALSE(j["collision"].get<bool>());
  ASSERT_TRUE(j["distance"].is_number());
  EXPECT_NEAR(j["distance"].get<double>(), 0.2, 0.01);  // the gap, less rho times two half thicknesses
  for (const char* key : {"build_ms", "query_ms", "layers_a", "layers_b"}) EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(run_status("--json collide " + ball + " " + ball +
                    " --transform-b 1,0,0,0.5,0,1,0,0,0,0,1,0,0,0,0,1 --resolution 128 --png '" + file("c.png") + "'",
                &out),
            0);
  j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["collision"].get<bool>());
  EXPECT_EQ(j["distance"].get<double>(), 0.0);
  const pmorph::Image image = pmorph::read_png(file("c.png"));
  EXPECT_EQ(image.width, 128);
  // Beside each other, no pixel sees both: distance null.
  ASSERT_EQ(run_status("--json collide " + ball + " " + ball + " --transform-b 1,0,0,3,0,1,0,0,0,0,1,0,0,0,0,1", &out), 0);
  EXPECT_TRUE(nlohmann::json::parse(out)["distance"].is_null());
}

TEST_F(Collision_cli, BadOptionsExitWithStatus2) {
  const std::string ball = "'" + file("ball.ply") + "'";
  EXPECT_EQ(run_status("collide " + ball + " " + ball + " --transform-a 1,2,3"), 2);
  EXPECT_EQ(run_status("collide " + ball + " " + ball + " --resolution 0"), 2);
  EXPECT_EQ(run_status("collide " + ball + " " + ball + " --camera 0,0,4,0,0,4,0,1,0"), 2);  // eye == centre
  EXPECT_EQ(run_status("render " + ball + " -o '" + file("x.jpg") + "'"), 2);
  EXPECT_EQ(run_status("collide " + ball + " '" + file("missing.ply") + "'"), 1);
}

TEST_F(Collision_cli, RenderWritesAFramedPng) {
  ASSERT_EQ(run_status("render '" + file("ball.ply") + "' -o '" + file("r.png") + "' --resolution 64"), 0);
  const pmorph::Image image = pmorph::read_png(file("r.png"));
  ASSERT_EQ(image.width, 64);
  const pmorph::Rgb centre = image.at(32, 32), corner = image.at(0, 0);
  EXPECT_NE(centre.b, 255);  // the ball fills the middle
  EXPECT_EQ(corner.r, 255);  // the background shows at the corner
}

}  // namespace
