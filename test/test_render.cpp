// Camera, PNG and splat rendering checked against analytic projections.
#include <pmorph/error.h>
#include <pmorph/render/camera.h>
#include <pmorph/render/image.h>
#include <pmorph/render/render_points.h>
#include <pmorph/render/splat_radii.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

using pmorph::Vector3;

// Fibonacci sampling of a sphere: nearly uniform, deterministic.
pmorph::Oriented_point_cloud sphere(const Vector3& centre, double radius, std::size_t n) {
  pmorph::Oriented_point_cloud cloud;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (double(i) + 0.5) / double(n);
    const double r = std::sqrt(1.0 - y * y);
    const Vector3 normal(std::cos(golden * double(i)) * r, y, std::sin(golden * double(i)) * r);
    cloud.push_back(centre + radius * normal, normal);
  }
  return cloud;
}

TEST(Camera, ProjectsThePrincipalPointToTheImageCentreAndScalesWithDepth) {
  pmorph::Camera camera;  // eye (0,0,4) looking at the origin, fov 90, 1024^2
  pmorph::Camera_view view(camera);
  double px, py;
  view.to_pixel(view.to_view(Vector3(0, 0, 0)), px, py);
  EXPECT_DOUBLE_EQ(px, 512);
  EXPECT_DOUBLE_EQ(py, 512);
  EXPECT_DOUBLE_EQ(view.to_view(Vector3(0, 0, 0)).z(), 4);
  // fov 90: at depth 4 the half height is 4 units = 512 pixels; +y is up, so it goes to the top row.
  view.to_pixel(view.to_view(Vector3(2, 2, 0)), px, py);
  EXPECT_NEAR(px, 768, 1e-9);
  EXPECT_NEAR(py, 256, 1e-9);
  EXPECT_NEAR(view.pixels_per_unit(4), 128, 1e-9);
  EXPECT_NEAR(view.ray_length_factor(511, 511), 1.0, 1e-5);

  camera.projection = pmorph::Camera::Projection::orthographic;
  camera.ortho_half_height = 2;
  pmorph::Camera_view ortho(camera);
  ortho.to_pixel(ortho.to_view(Vector3(1, -1, -3)), px, py);
  EXPECT_NEAR(px, 768, 1e-9);
  EXPECT_NEAR(py, 768, 1e-9);
  EXPECT_NEAR(ortho.pixels_per_unit(100), 256, 1e-9);
}

TEST(Camera, RejectsDegenerateSettings) {
  pmorph::Camera camera;
  camera.width = 0;
  EXPECT_THROW(camera.validate(), pmorph::Parameter_error);
  camera = pmorph::Camera();
  camera.centre = camera.eye;
  EXPECT_THROW(camera.validate(), pmorph::Parameter_error);
  camera = pmorph::Camera();
  camera.up = Vector3(0, 0, 1);  // parallel to the view axis
  EXPECT_THROW(camera.validate(), pmorph::Parameter_error);
  camera = pmorph::Camera();
  camera.near_plane = 6;
  EXPECT_THROW(camera.validate(), pmorph::Parameter_error);
  camera = pmorph::Camera();
  camera.fov_y_degrees = 180;
  EXPECT_THROW(camera.validate(), pmorph::Parameter_error);
}

TEST(Camera, FramingKeepsEveryBoxCornerInsideTheImageAndDepthRange) {
  const Vector3 lo(-3, 1, 2), hi(5, 2, 2.5);
  for (const Vector3& direction : {Vector3(0, 0, -1), Vector3(1, -1, 0.3)}) {
    pmorph::Camera camera = pmorph::frame_bounding_box(lo, hi, 640, 480, direction);
    pmorph::Camera_view view(camera);
    for (int c = 0; c < 8; ++c) {
      const Vector3 corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
      const Vector3 v = view.to_view(corner);
      EXPECT_TRUE(view.in_depth_range(v.z()));
      double px, py;
      view.to_pixel(v, px, py);
      EXPECT_GE(px, 0);
      EXPECT_LE(px, 640);
      EXPECT_GE(py, 0);
      EXPECT_LE(py, 480);
    }
  }
}

TEST(Png, RoundTripsPixelsExactly) {
  pmorph::Image image(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) image.at(x, y) = pmorph::Rgb{std::uint8_t(30 * x), std::uint8_t(50 * y), 7};
  const std::string path = ::testing::TempDir() + "pmorph_png_roundtrip.png";
  pmorph::write_png(path, image);
  const pmorph::Image back = pmorph::read_png(path);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    EXPECT_EQ(back.pixels[i].r, image.pixels[i].r);
    EXPECT_EQ(back.pixels[i].g, image.pixels[i].g);
    EXPECT_EQ(back.pixels[i].b, image.pixels[i].b);
  }
  std::remove(path.c_str());
  EXPECT_THROW(pmorph::write_png("/nonexistent-dir/x.png", image), pmorph::Input_error);
  EXPECT_THROW(pmorph::read_png("/nonexistent-dir/x.png"), pmorph::Input_error);
}

TEST(SplatRadii, MatchTheSpacingOfARegularGrid) {
  // A planar grid of spacing h: the 7th neighbour (excluding self) is at distance sqrt(2) h
  // (4 edge neighbours at h, 4 diagonal ones at sqrt(2) h), away from the border.
  std::vector<Vector3> points;
  const double h = 0.01;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) points.emplace_back(i * h, j * h, 0);
  const std::vector<double> radii = pmorph::knn_splat_radii(points, 7, 0.65);
  EXPECT_NEAR(radii[20 * 40 + 20], 0.65 * std::sqrt(2.0) * h, 1e-12);
  EXPECT_EQ(radii, pmorph::knn_splat_radii(points, 7, 0.65, false));
  EXPECT_THROW(pmorph::knn_splat_radii(std::vector<Vector3>(5, Vector3::Zero())), pmorph::Input_error);
}

// The silhouette of a sphere of radius R at distance D under a pinhole: a disc of angular radius asin(R/D).
TEST(RenderPoints, SphereSilhouetteMatchesTheAnalyticDisc) {
  const double R = 1.0;
  const pmorph::Oriented_point_cloud ball = sphere(Vector3::Zero(), R, 20000);
  pmorph::Camera camera;
  camera.width = camera.height = 200;
  pmorph::Render_cloud item;
  item.cloud = &ball;
  const pmorph::Image image = pmorph::render_points({item}, camera);
  // fov 90: tan(angle) * 100 pixels from the centre.
  const double silhouette = std::tan(std::asin(R / 4.0)) * 100.0;
  int wrong = 0, boundary = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      const double d = std::hypot(x + 0.5 - 100, y + 0.5 - 100);
      const bool covered = image.at(x, y).r != 255 || image.at(x, y).g != 255 || image.at(x, y).b != 255;
      if (std::abs(d - silhouette) < 1.5) {
        ++boundary;
        continue;  // the splats' radius blurs the outline by about a pixel
      }
      if (covered != (d < silhouette)) ++wrong;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(boundary, 0);
  // Lambert headlight: the middle (normal towards the eye) is brighter than near the limb.
  EXPECT_GT(image.at(100, 100).b, image.at(100 + int(0.9 * silhouette), 100).b);
}

TEST(RenderPoints, NearerCloudHidesTheFartherOneAndMasksHighlight) {
  const pmorph::Oriented_point_cloud front = sphere(Vector3(0, 0, 1), 0.5, 5000);
  const pmorph::Oriented_point_cloud back = sphere(Vector3(0, 0, -1), 1.5, 20000);
  pmorph::Camera camera;
  camera.width = camera.height = 128;
  pmorph::Render_cloud a, b;
  a.cloud = &front;
  a.colour = pmorph::Rgb{0, 200, 0};
  b.cloud = &back;
  b.colour = pmorph::Rgb{0, 0, 200};
  pmorph::Render_options options;
  options.highlight_pixels.assign(128 * 128, 0);
  options.highlight_pixels[64 * 128 + 80] = 1;  // a pixel covered by the back sphere only
  const pmorph::Image image = pmorph::render_points({b, a}, camera, options);
  const pmorph::Rgb centre = image.at(64, 64);
  EXPECT_GT(centre.g, 0);
  EXPECT_EQ(centre.b, 0);
  const pmorph::Rgb ring = image.at(64, 48);  // 16 px off centre: outside the front sphere's disc, inside the back one's
  EXPECT_EQ(ring.g, 0);
  EXPECT_GT(ring.b, 0);
  const pmorph::Rgb highlighted = image.at(80, 64);
  EXPECT_GT(highlighted.r, highlighted.b);
  // Bit-identical with one thread.
  options.parallel = false;
  const pmorph::Image sequential = pmorph::render_points({b, a}, camera, options);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) ASSERT_EQ(image.pixels[i].b, sequential.pixels[i].b);
  options.highlight_pixels.resize(3);
  EXPECT_THROW(pmorph::render_points({b, a}, camera, options), pmorph::Parameter_error);
}

}  // namespace
