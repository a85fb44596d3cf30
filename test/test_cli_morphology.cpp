// `pmorph dilate` and `pmorph erode` as a user runs them: the --json report (counts, parameters actually used,
// timings, morphological projections and their rate) checked against the file written, and the element of
// varying scale (--size-ramp) against the exact envelope of the balls it places on a sphere.
#include "cli_test.h"

#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/mean_spacing.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using pmorph::Vector3;
using pmorph_test::Cli_run;

constexpr int input_points = 3000;

// The report's fields against the file: counts, the parameters used (element, size, spacing, surface),
// timings, and the number of morphological projections with their rate.
void expect_report_matches(const nlohmann::json& j, const std::string& command, const std::string& output_path,
                           const pmorph::Oriented_point_cloud& result) {
  EXPECT_EQ(j.at("command"), command);
  EXPECT_EQ(j.at("input").at("points"), input_points);
  EXPECT_EQ(j.at("input").at("normals"), "file");
  EXPECT_EQ(j.at("output").at("path"), output_path);
  EXPECT_EQ(j.at("output").at("points"), result.size());
  EXPECT_EQ(j.at("output").at("normals"), true);
  const nlohmann::json& m = j.at("morphology");
  EXPECT_EQ(m.at("operation"), command);
  EXPECT_EQ(m.at("status"), "success");
  EXPECT_EQ(m.at("points"), result.size());
  EXPECT_EQ(m.at("surface"), "apss");
  EXPECT_GT(m.at("pss_support").get<double>(), 0);
  // Every starting point costs at least one P_SE, and only converged ones can become output points.
  const std::size_t projections = m.at("projections"), starts = m.at("starting_points");
  const std::size_t rejected = m.at("not_converged").get<std::size_t>() + m.at("wrong_side").get<std::size_t>();
  EXPECT_GE(projections, starts);
  EXPECT_GE(starts, result.size() + rejected);
  EXPECT_GE(m.at("growing_rounds").get<int>(), 1);
  const double projection_seconds = m.at("projection_seconds"), seconds = m.at("seconds");
  EXPECT_GT(projection_seconds, 0);
  EXPECT_LE(projection_seconds, seconds);
  EXPECT_NEAR(m.at("projections_per_second").get<double>(), double(projections) / projection_seconds,
              1e-9 * double(projections) / projection_seconds);
  EXPECT_GE(j.at("input").at("seconds").get<double>(), 0);
  EXPECT_GE(j.at("output").at("seconds").get<double>(), 0);
}

class Cli_morphology : public pmorph_test::Cli_test {
 protected:
  // The unit sphere (a Fibonacci sampling, exact outward normals): APSS reproduces it exactly, so the
  // results are the closed forms below up to the projection's own error.
  void SetUp() override {
    Cli_test::SetUp();
    pmorph::Oriented_point_cloud cloud;
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (int i = 0; i < input_points; ++i) {
      const double z = 1 - 2 * (i + 0.5) / input_points, rho = std::sqrt(1 - z * z), t = golden * i;
      const Vector3 u(rho * std::cos(t), rho * std::sin(t), z);
      cloud.push_back(u, u);
    }
    pmorph::write_point_cloud(file("in.ply"), cloud);
    input_ = pmorph::read_point_cloud(file("in.ply"));
  }

  std::string in() const { return "'" + file("in.ply") + "'"; }
  std::string out(const std::string& name) const { return "'" + file(name) + "'"; }

  /// `pmorph --json ARGS`: status 0 expected, the report parsed.
  nlohmann::json run_json(const std::string& args) const {
    const Cli_run r = run("--json --quiet " + args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }

  /// `pmorph --json ARGS` for a morphology command writing `path`: the report checked against the file read
  /// back (expect_report_matches), which is returned; empty (with a failure recorded) when the run failed.
  pmorph::Oriented_point_cloud run_morphology(const std::string& command, const std::string& args,
                                              const std::string& path, nlohmann::json& report) const {
    report = run_json(args);
    if (!report.contains("morphology")) {
      ADD_FAILURE() << command << ": no morphology report";
      return {};
    }
    pmorph::Oriented_point_cloud result = read_with_normals(path);
    if (result.size() <= 100) {
      ADD_FAILURE() << command << ": " << result.size() << " points";
      return {};
    }
    expect_report_matches(report, command, path, result);
    return result;
  }

  static pmorph::Oriented_point_cloud read_with_normals(const std::string& path) {
    pmorph::Read_options strict;
    strict.require_normals = true;
    return pmorph::read_point_cloud(path, strict);
  }

  /// Points of the sphere of radius r (a dense Fibonacci sampling): the exact result to be covered.
  static std::vector<Vector3> sphere_points(double r, int n) {
    std::vector<Vector3> points;
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1 - 2 * (i + 0.5) / n, rho = std::sqrt(1 - z * z), t = golden * i;
      points.emplace_back(r * rho * std::cos(t), r * rho * std::sin(t), r * z);
    }
    return points;
  }

  static double nearest_distance(const std::vector<Vector3>& points, const Vector3& x) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vector3& p : points) best = std::min(best, (p - x).squaredNorm());
    return std::sqrt(best);
  }

  /// Every point of `exact` has an output point within 2 spacings (the coverage criterion).
  static void expect_covered(const std::vector<Vector3>& exact, const std::vector<Vector3>& output, double spacing,
                             const std::string& what) {
    double worst = 0;
    for (const Vector3& r : exact) worst = std::max(worst, nearest_distance(output, r));
    EXPECT_LT(worst, 2 * spacing) << what;
    std::cout << "[ coverage ] " << what << ": max " << worst / spacing << " spacing\n";
  }

  pmorph::Oriented_point_cloud input_;
};

TEST_F(Cli_morphology, DilateAndErodeJsonDescribesTheFileWritten) {
  const double s = 0.2, h = 0.08;
  for (const std::string command : {"dilate", "erode"}) {
    const std::string path = file(command + ".ply");
    nlohmann::json j;
    const pmorph::Oriented_point_cloud result = run_morphology(
        command, "--threads 2 " + command + " " + in() + " -o '" + path + "' --se sphere --size 0.2 --spacing 0.08",
        path, j);
    if (result.empty()) continue;
    const nlohmann::json& m = j.at("morphology");
    EXPECT_EQ(m.at("element"), "sphere");
    EXPECT_EQ(m.at("size").get<double>(), s);
    EXPECT_EQ(std::stod(m.at("size_given").get<std::string>()), s);
    EXPECT_EQ(m.at("spacing").get<double>(), h);
    // The geometry: the sphere of radius 1 +- s, outward radial normals.
    const double radius = command == "dilate" ? 1 + s : 1 - s;
    double max_error = 0, min_cosine = 1;
    for (std::size_t i = 0; i < result.size(); ++i) {
      max_error = std::max(max_error, std::abs(result.points[i].norm() - radius));
      min_cosine = std::min(min_cosine, result.normals[i].dot(result.points[i].normalized()));
    }
    EXPECT_LT(max_error, 1e-3) << command;
    EXPECT_GT(min_cosine, 0.999) << command;
    // The spacing used: no two points closer than it (Poisson disk), and the exact sphere covered.
    double closest = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < result.size(); ++a)
      for (std::size_t b = a + 1; b < result.size(); ++b)
        closest = std::min(closest, (result.points[a] - result.points[b]).squaredNorm());
    EXPECT_GE(std::sqrt(closest), h * (1 - 1e-12)) << command;
    expect_covered(sphere_points(radius, 4000), result.points, h, command);
  }
}

// Sizes given as % of the diagonal and the default spacing: the report gives the lengths actually used.
TEST_F(Cli_morphology, DefaultsAndPercentagesAreReportedResolved) {
  Vector3 lo = input_.points[0], hi = lo;
  for (const Vector3& p : input_.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double diagonal = (hi - lo).norm(), s = 0.1 * diagonal;
  const std::string path = file("d.ply");
  nlohmann::json j;
  const pmorph::Oriented_point_cloud result = run_morphology("dilate", "dilate " + in() + " -o '" + path + "' --size 10%", path, j);
  ASSERT_FALSE(result.empty());
  const nlohmann::json& m = j.at("morphology");
  EXPECT_NEAR(m.at("size").get<double>(), s, 1e-15 * s);
  EXPECT_EQ(m.at("size_given"), "10%");
  // Default spacing (doc/cli.md): half the input's mean spacing (6 neighbours), at most s / 2.
  EXPECT_EQ(m.at("spacing").get<double>(), std::min(pmorph::estimate_mean_spacing(input_) / 2, s / 2));
  double max_error = 0;
  for (const Vector3& p : result.points) max_error = std::max(max_error, std::abs(p.norm() - (1 + s)));
  EXPECT_LT(max_error, 1e-3);
}

// --size-ramp x:S1 with --size S0: balls whose radius grows linearly with the x of their centre, from S0 at the
// input's lowest x to S1 at its highest. The exact result is bounded by the envelope of those balls placed on
// the unit sphere; the sphere and the ramp are symmetric about the x axis, so the distance-like function
// F(x) = min_c |x - c| - s(c_x) over centres c of the sphere is a minimum over the half circle in x's meridian
// plane, and F = 0 on the boundary of the dilation (outside the sphere) and of the erosion (inside).
class Ramp_reference {
 public:
  Ramp_reference(double lo, double hi, double s0, double s1) : lo_(lo), hi_(hi), s0_(s0), s1_(s1) {}
  double scale(double cx) const { return s0_ + std::clamp((cx - lo_) / (hi_ - lo_), 0.0, 1.0) * (s1_ - s0_); }
  double slope(double cx) const { return cx > lo_ && cx < hi_ ? (s1_ - s0_) / (hi_ - lo_) : 0.0; }

  double value(const Vector3& x) const {
    const double a = x.x(), rho = std::hypot(x.y(), x.z());
    const auto f = [&](double t) { return std::hypot(a - std::cos(t), rho - std::sin(t)) - scale(std::cos(t)); };
    const int n = 400;
    int best = 0;
    double best_value = f(0);
    for (int k = 1; k <= n; ++k) {
      const double v = f(M_PI * k / n);
      if (v < best_value) best = k, best_value = v;
    }
    // Golden section on the two intervals around the best of the scan.
    double l = M_PI * std::max(0, best - 1) / n, r = M_PI * std::min(n, best + 1) / n;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 60; ++it) {
      const double m1 = r - g * (r - l), m2 = l + g * (r - l);
      if (f(m1) < f(m2)) {
        r = m2;
      } else {
        l = m1;
      }
    }
    return f((l + r) / 2);
  }

  /// Points of the envelope: for the centre c(t) = (cos t, sin t) of the meridian half circle, the envelope
  /// point c + s n with n . c'(t) = -d s(c(t)) / dt, i.e. n = +-sqrt(1 - k^2 sin^2 t) u + k sin t tangent
  /// (k the ramp's slope, + outside for the dilation, - inside for the erosion), turned about the x axis.
  std::vector<Vector3> envelope(bool outside, int rings, int per_ring) const {
    std::vector<Vector3> points;
    for (int i = 0; i < rings; ++i) {
      const double t = M_PI * (i + 0.5) / rings, k = slope(std::cos(t));
      const double along = k * std::sin(t), across = (outside ? 1 : -1) * std::sqrt(1 - along * along);
      const double r = scale(std::cos(t));
      const double x = std::cos(t) + r * (across * std::cos(t) - along * std::sin(t));
      const double rho = std::sin(t) + r * (across * std::sin(t) + along * std::cos(t));
      for (int j = 0; j < per_ring; ++j) {
        const double phi = 2 * M_PI * j / per_ring;
        points.emplace_back(x, rho * std::cos(phi), rho * std::sin(phi));
      }
    }
    return points;
  }

 private:
  double lo_, hi_, s0_, s1_;
};

TEST_F(Cli_morphology, SizeRampMatchesTheEnvelopeOfGrowingBalls) {
  double lo = input_.points[0].x(), hi = lo;
  for (const Vector3& p : input_.points) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
  const double s0 = 0.1, s1 = 0.3, h = 0.07;
  const Ramp_reference reference(lo, hi, s0, s1);
  for (const std::string command : {"dilate", "erode"}) {
    const bool dilation = command == "dilate";
    const std::string path = file(command + "_ramp.ply");
    nlohmann::json j;
    const pmorph::Oriented_point_cloud result = run_morphology(
        command,
        "--threads 2 " + command + " " + in() + " -o '" + path + "' --se sphere --size 0.1 --size-ramp x:0.3 --spacing 0.07",
        path, j);
    if (result.empty()) continue;
    const nlohmann::json& ramp = j.at("morphology").at("size_ramp");
    EXPECT_EQ(ramp.at("axis"), "x");
    EXPECT_EQ(ramp.at("from_coordinate").get<double>(), lo);
    EXPECT_EQ(ramp.at("to_coordinate").get<double>(), hi);
    EXPECT_EQ(ramp.at("size_from").get<double>(), s0);
    EXPECT_EQ(ramp.at("size_to").get<double>(), s1);
    EXPECT_EQ(j.at("morphology").at("spacing").get<double>(), h);
    double max_error = 0, sum = 0;
    std::size_t wrong_side = 0;
    for (const Vector3& x : result.points) {
      const double e = std::abs(reference.value(x));
      max_error = std::max(max_error, e);
      sum += e * e;
      wrong_side += (x.norm() > 1) != dilation;
    }
    std::cout << "[ ramp     ] " << command << ": " << result.size() << " points, |F| rms "
              << std::sqrt(sum / double(result.size())) << ", max " << max_error << "\n";
    EXPECT_LT(max_error, 1e-3) << command;
    EXPECT_EQ(wrong_side, 0u) << command;
    // On the x axis the scale is s1 at the high end and s0 at the low end: the result's extent along x is
    // [-(1 + s0), 1 + s1] for the dilation, [-(1 - s0), 1 - s1] for the erosion (to the sag of a sphere
    // between output points a spacing apart).
    double min_x = 0, max_x = 0;
    for (const Vector3& x : result.points) min_x = std::min(min_x, x.x()), max_x = std::max(max_x, x.x());
    EXPECT_NEAR(max_x, dilation ? 1 + s1 : 1 - s1, 0.01) << command;
    EXPECT_NEAR(min_x, dilation ? -(1 + s0) : -(1 - s0), 0.01) << command;
    expect_covered(reference.envelope(dilation, 80, 120), result.points, h, command + " ramp");
  }
}

TEST_F(Cli_morphology, SizeRampErrors) {
  const std::string base = "dilate " + in() + " -o " + out("o.ply") + " --se sphere --size 0.1 --size-ramp ";
  EXPECT_EQ(run_status(base + "w:0.2"), 2);
  EXPECT_EQ(run_status(base + "x"), 2);
  EXPECT_EQ(run_status(base + "x:-0.2"), 2);
  EXPECT_EQ(run_status(base + "x:0%"), 2);
  const Cli_run points = run("dilate " + in() + " -o " + out("o.ply") + " --se points:" + in() +
                             " --size 0.1 --size-ramp x:0.2");
  EXPECT_EQ(points.status, 2);
  EXPECT_NE(points.err.find("--size-ramp"), std::string::npos) << points.err;
}

}  // namespace
