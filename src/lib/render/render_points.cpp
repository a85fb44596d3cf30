#include "splat_rasterizer.h"

#include <pmorph/error.h>
#include <pmorph/internal/sub_progress.h>
#include <pmorph/render/render_points.h>
#include <pmorph/render/splat_radii.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace pmorph {

Image render_points(const std::vector<Render_cloud>& clouds, const Camera& camera, const Render_options& options) {
  const Camera_view view(camera);
  const std::size_t pixels = std::size_t(camera.width) * camera.height;
  if (!options.highlight_pixels.empty() && options.highlight_pixels.size() != pixels)
    throw Parameter_error("highlight_pixels: expected " + std::to_string(pixels) + " entries, got " +
                          std::to_string(options.highlight_pixels.size()));
  auto cancelled = [] { return Operation_cancelled("render_points: cancelled"); };
  const Progress_callback& callback = options.callback;
  if (callback && !callback(0.0)) throw cancelled();
  // Progress: the radius estimations (when made) take the first half, shared by the clouds in proportion
  // of their points; the projection, binning and shading 0-30-40-100 % of the rest.
  std::size_t estimated_points = 0;
  for (const Render_cloud& rc : clouds)
    if (rc.cloud && rc.radii.empty() && !(rc.radius > 0)) estimated_points += rc.cloud->size();
  const double raster_begin = estimated_points > 0 ? 0.5 : 0.0;
  auto raster = [&](double f) { return raster_begin + f * (1 - raster_begin); };
  std::size_t estimated_so_far = 0;
  // Radii first (estimated where not given), then one rasterization of everything.
  std::vector<std::vector<double>> estimated(clouds.size());
  std::vector<internal::Splat_source> sources;
  std::vector<std::size_t> base{0};
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    const Render_cloud& rc = clouds[c];
    if (!rc.cloud) throw Input_error("render_points: cloud " + std::to_string(c) + " is null");
    const std::size_t n = rc.cloud->size();
    if ((!rc.point_colours.empty() && rc.point_colours.size() != n) ||
        (!rc.highlighted.empty() && rc.highlighted.size() != n) ||
        (!rc.cloud->normals.empty() && rc.cloud->normals.size() != n))
      throw Input_error("render_points: cloud " + std::to_string(c) +
                        " has per-point colours, highlights or normals not matching its " + std::to_string(n) +
                        " points");
    internal::Splat_source src;
    src.points = &rc.cloud->points;
    if (!rc.radii.empty()) {
      src.radii = &rc.radii;
    } else if (rc.radius > 0) {
      src.radius = rc.radius;
    } else if (n > 7) {
      const double begin = raster_begin * double(estimated_so_far) / double(estimated_points);
      estimated_so_far += n;
      const double end = raster_begin * double(estimated_so_far) / double(estimated_points);
      estimated[c] = knn_splat_radii(rc.cloud->points, 7, 0.65, options.parallel,
                                     internal::sub_progress(callback, begin, end));
      src.radii = &estimated[c];
    } else {
      throw Input_error("render_points: cloud " + std::to_string(c) + " has too few points (" + std::to_string(n) +
                        ") to estimate splat radii; give a radius");
    }
    sources.push_back(src);
    base.push_back(base.back() + n);
  }
  internal::Splat_tiles tiles;
  if (!tiles.project(view, sources, options.parallel, internal::sub_progress(callback, raster(0), raster(0.3))))
    throw cancelled();
  if (!tiles.bin(nullptr, options.parallel, internal::sub_progress(callback, raster(0.3), raster(0.4))))
    throw cancelled();

  // A headlight slightly above and to the left of the eye, so flat faces facing the camera are not all equal.
  const Vector3 light = (-view.forward() + 0.35 * view.up() - 0.25 * view.right()).normalized();
  Image image(camera.width, camera.height, options.background);
  auto shade_pixel = [&](const internal::Tile_fragments& fragments, int i, int j) {
    const std::size_t p = std::size_t(j) * camera.width + i;
    const internal::Splat_fragment* first = fragments.begin(i, j);
    const internal::Splat_fragment* last = fragments.end(i, j);
    if (first == last) return;
    const float front_far = first->far_depth;
    double sum_w = 0, red = 0, green = 0, blue = 0;
    for (const internal::Splat_fragment* f = first; f != last && f->near_depth <= front_far; ++f) {
      const std::size_t c = std::size_t(std::upper_bound(base.begin(), base.end(), f->point) - base.begin()) - 1;
      const std::size_t k = f->point - base[c];
      const Render_cloud& rc = clouds[c];
      Rgb colour = rc.point_colours.empty() ? rc.colour : rc.point_colours[k];
      if (!rc.highlighted.empty() && rc.highlighted[k]) colour = options.highlight;
      double shade;
      if (rc.cloud->has_normals()) {
        const Vector3& n = rc.cloud->normals[k];
        const double len = n.norm();
        shade = len > 0 ? std::abs(n.dot(light)) / len : 1.0;
      } else {  // depth cue: nearer is brighter
        const double t = (0.5 * (f->near_depth + f->far_depth) - camera.near_plane) /
                         (camera.far_plane - camera.near_plane);
        shade = 1.0 - 0.7 * std::clamp(t, 0.0, 1.0);
      }
      shade = options.ambient + (1 - options.ambient) * shade;
      const double w = f->weight;
      sum_w += w;
      red += w * shade * colour.r;
      green += w * shade * colour.g;
      blue += w * shade * colour.b;
    }
    if (!(sum_w > 0)) return;
    double r = red / sum_w, g = green / sum_w, bl = blue / sum_w;
    if (!options.highlight_pixels.empty() && options.highlight_pixels[p]) {
      const double luminance = (0.3 * r + 0.59 * g + 0.11 * bl) / 255.0;
      r = options.highlight.r * (0.4 + 0.6 * luminance);
      g = options.highlight.g * (0.4 + 0.6 * luminance);
      bl = options.highlight.b * (0.4 + 0.6 * luminance);
    }
    image.pixels[p] = Rgb{std::uint8_t(std::lround(std::clamp(r, 0.0, 255.0))),
                          std::uint8_t(std::lround(std::clamp(g, 0.0, 255.0))),
                          std::uint8_t(std::lround(std::clamp(bl, 0.0, 255.0)))};
  };
  auto shade_tiles = [&](std::size_t b, std::size_t e) {
    internal::Tile_fragments fragments;
    for (std::size_t t = b; t < e; ++t) {
      if (!tiles.tile_touches(t)) continue;
      tiles.fragments(t, fragments);
      for (int j = fragments.y0; j < fragments.y1; ++j)
        for (int i = fragments.x0; i < fragments.x1; ++i) shade_pixel(fragments, i, j);
    }
  };
  const Progress_callback shading = internal::sub_progress(callback, raster(0.4), 1.0);
  if (!(options.parallel
            ? internal::chunked_for<CGAL::Parallel_if_available_tag>(tiles.tile_count(), shade_tiles, shading, 4)
            : internal::chunked_for<CGAL::Sequential_tag>(tiles.tile_count(), shade_tiles, shading, 4)))
    throw cancelled();
  return image;
}

}  // namespace pmorph
