#include "splat_rasterizer.h"

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>

#include <algorithm>
#include <cmath>

namespace pmorph::internal {

namespace {

/// Stage 1 of a footprint, what every point needs: view position, depth cull, projected disc and the pixel
/// range whose centres it may cover (clamped to the image). False when culled.
struct Screen_disc {
  Vector3 v;
  int i0, i1, j0, j1;
};
bool screen_disc(const Camera_view& view, const Vector3& world, double radius, Splat_footprint& f, Screen_disc& d) {
  d.v = view.to_view(world);
  const Vector3& v = d.v;
  if (!view.in_depth_range(v.z()) || !std::isfinite(radius) || radius < 0) return false;
  const int w = view.camera().width, h = view.camera().height;
  double cx, cy;
  view.to_pixel(v, cx, cy);
  if (!std::isfinite(cx) || !std::isfinite(cy) || std::abs(cx) > 1e7 || std::abs(cy) > 1e7) return false;
  f.cx = float(cx);
  f.cy = float(cy);
  f.radius_px = float(std::max(0.5, radius * view.pixels_per_unit(v.z())));
  if (f.radius_px > 1e6f) return false;  // a splat covering the whole image a million times over: culled
  if (!std::isfinite(f.cx) || !std::isfinite(f.cy)) return false;
  if (f.cx + f.radius_px < 0 || f.cy + f.radius_px < 0 || f.cx - f.radius_px > w || f.cy - f.radius_px > h)
    return false;
  d.i0 = std::max(0, int(std::ceil(f.cx - f.radius_px - 0.5)));
  d.i1 = std::min(w - 1, int(std::floor(f.cx + f.radius_px - 0.5)));
  d.j0 = std::max(0, int(std::ceil(f.cy - f.radius_px - 0.5)));
  d.j1 = std::min(h - 1, int(std::floor(f.cy + f.radius_px - 0.5)));
  return true;
}

/// True when the centre lies in the image: then the point is drawn whatever its disc covers, and the range
/// of screen_disc holds every pixel it can touch (the disc's radius is at least 0.5, so the range holds the
/// pixel of the centre: the one a disc covering no pixel centre keeps).
bool centre_in_image(const Splat_footprint& f, int w, int h) { return f.cx >= 0 && f.cy >= 0 && f.cx < w && f.cy < h; }

/// The projection's inverse (pixel -> view ray) and its derivative, for oriented splats.
struct Pixel_inverse {
  double x0, y0, sx, sy;
  bool perspective;
  /// View depth where the ray through pixel point (px, py) meets the plane n . x = d (NaN when parallel).
  double plane_depth(const Splat_footprint& f, double px, double py) const {
    const double X = (px - x0) / sx, Y = (py - y0) / sy;
    const double n_dot = perspective ? f.nx * X + f.ny * Y + f.nz : double(f.nz);
    const double rhs = perspective ? double(f.plane_d) : f.plane_d - f.nx * X - f.ny * Y;
    return std::abs(n_dot) > 1e-12 ? rhs / n_dot : std::nan("");
  }
};

/// Pixel x = x0 + sx * X with X = x / z under perspective, x when orthographic (the same for y): read off
/// the camera's own projection.
Pixel_inverse pixel_inverse(const Camera_view& view) {
  Pixel_inverse inv;
  inv.perspective = view.camera().projection == Camera::Projection::perspective;
  double x1, y1;
  view.to_pixel(Vector3(0, 0, 1), inv.x0, inv.y0);
  view.to_pixel(Vector3(1, 1, 1), x1, y1);
  inv.sx = x1 - inv.x0;
  inv.sy = y1 - inv.y0;
  return inv;
}

/// The projected ellipse of an oriented splat (a disc of radius r in the plane through the view point v
/// with unit normal n), linearized at its centre (the projection's Jacobian applied to two orthogonal radii
/// of the disc, the first perpendicular to the ray through v). Its semi-axes are clamped to [0.5 px, the
/// cylinder's screen radius]: a disc seen edge-on keeps half a pixel of width (the GPU's minimum point
/// size, as for the cylinders), and the ellipse stays inside the pixel range of the ball's disc.
void oriented_ellipse(const Pixel_inverse& inv, const Vector3& v, const Vector3& n, double radius, Splat_footprint& f) {
  const Vector3 ray = inv.perspective ? Vector3(v.normalized()) : Vector3(0, 0, 1);
  Vector3 t1 = n.cross(ray);
  if (t1.norm() < 1e-9) t1 = n.cross(std::abs(n.x()) < 0.9 ? Vector3(1, 0, 0) : Vector3(0, 1, 0));
  t1.normalize();
  const Vector3 t2 = n.cross(t1);
  auto project = [&](const Vector3& t) {  // pixel displacement of the view displacement radius * t
    const Vector3 d = radius * t;
    if (!inv.perspective) return Eigen::Vector2d(inv.sx * d.x(), inv.sy * d.y());
    const double z = v.z();
    return Eigen::Vector2d(inv.sx * (d.x() / z - v.x() * d.z() / (z * z)), inv.sy * (d.y() / z - v.y() * d.z() / (z * z)));
  };
  const Eigen::Vector2d e1 = project(t1), e2 = project(t2);
  const double a = e1.x() * e1.x() + e2.x() * e2.x(), b = e1.x() * e1.y() + e2.x() * e2.y(),
               c = e1.y() * e1.y() + e2.y() * e2.y();
  const double mean = 0.5 * (a + c), spread = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  const double big = double(f.radius_px) * f.radius_px;
  const double major = std::clamp(mean + spread, 0.25, big);
  const double minor = std::clamp(mean - spread, 0.25, major);
  Eigen::Vector2d axis(1, 0);  // the major axis
  const Eigen::Vector2d u(b, mean + spread - a), w(mean + spread - c, b);
  if (std::max(u.squaredNorm(), w.squaredNorm()) > 1e-24 * (a + c) * (a + c))
    axis = (u.squaredNorm() >= w.squaredNorm() ? u : w).normalized();
  // Inverse of major * axis axis^T + minor * (I - axis axis^T).
  const double p = 1.0 / major - 1.0 / minor;
  f.conic_a = float(1.0 / minor + p * axis.x() * axis.x());
  f.conic_b = float(p * axis.x() * axis.y());
  f.conic_c = float(1.0 / minor + p * axis.y() * axis.y());
  f.nx = float(n.x());
  f.ny = float(n.y());
  f.nz = float(n.z());
  f.plane_d = float(n.dot(v));
  f.depth_centre = float(v.z());
  f.radius = float(radius);
}

/// Whether the splat covers pixel centre (i, j), and its squared normalized distance to the splat's
/// centre: (x / projected radius)^2 for a cylinder, the ellipse's quadratic form for an oriented splat.
bool covers(const Splat_footprint& f, int i, int j, double& distance2) {
  const double dx = i + 0.5 - f.cx, dy = j + 0.5 - f.cy;
  if (f.oriented) {
    distance2 = f.conic_a * dx * dx + 2.0 * f.conic_b * dx * dy + f.conic_c * dy * dy;
    return distance2 <= 1.0;
  }
  const double r2 = double(f.radius_px) * f.radius_px, d2 = dx * dx + dy * dy;
  distance2 = d2 / r2;
  return d2 <= r2;
}

/// Stage 2: depth interval and the exact pixel range. False when culled (a disc covering no pixel centre
/// whose centre lies outside the image). `normal`: the view-frame unit normal of an oriented splat, or null.
bool finish_footprint(const Camera_view& view, const Pixel_inverse& inv, double radius, const Vector3* normal,
                      const Screen_disc& d, Splat_footprint& f) {
  const int w = view.camera().width, h = view.camera().height;
  int i0 = d.i0, i1 = d.i1, j0 = d.j0, j1 = d.j1;
  f.near_depth = float(d.v.z() - radius);
  f.far_depth = float(d.v.z() + radius);
  f.oriented = normal != nullptr;
  if (f.oriented) oriented_ellipse(inv, d.v, *normal, radius, f);
  // Does the disc hold any pixel centre? If not, the splat keeps the pixel its centre falls in. A disc
  // centred in the image and wider than half the pixel diagonal (0.7071) always does: no need to look.
  bool any = !f.oriented && f.radius_px > 0.7072f && centre_in_image(f, w, h);
  double unused;
  for (int j = j0; j <= j1 && !any; ++j)
    for (int i = i0; i <= i1 && !any; ++i) any = covers(f, i, j, unused);
  f.centre_only = !any;
  if (!any) {
    const int i = int(std::floor(f.cx)), j = int(std::floor(f.cy));
    if (i < 0 || j < 0 || i >= w || j >= h) return false;
    i0 = i1 = i;
    j0 = j1 = j;
  }
  f.i0 = std::int16_t(i0);
  f.i1 = std::int16_t(i1);
  f.j0 = std::int16_t(j0);
  f.j1 = std::int16_t(j1);
  return true;
}

/// The splat's normal in the view frame (the source's normal turned by the transform's linear part), or
/// false for a view-aligned cylinder.
bool view_normal(const Camera_view& view, const Splat_source& src, std::size_t i, Vector3& out) {
  if (!src.normals) return false;
  Vector3 n = (*src.normals)[i];
  if (const double* m = src.transform)
    n = Vector3(m[0] * n.x() + m[1] * n.y() + m[2] * n.z(), m[4] * n.x() + m[5] * n.y() + m[6] * n.z(),
                m[8] * n.x() + m[9] * n.y() + m[10] * n.z());
  out = Vector3(view.right().dot(n), view.up().dot(n), view.forward().dot(n));
  const double norm = out.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return false;  // validated clouds never get here
  out /= norm;
  return true;
}

/// The screen footprint of one point; false when culled.
bool footprint(const Camera_view& view, const Pixel_inverse& inv, const Vector3& world, double radius,
               const Vector3* normal, Splat_footprint& f) {
  Screen_disc d;
  return screen_disc(view, world, radius, f, d) && finish_footprint(view, inv, radius, normal, d, f);
}

Vector3 transformed(const Splat_source& src, std::size_t i) {
  const Vector3& p = (*src.points)[i];
  if (!src.transform) return p;
  const double* m = src.transform;
  return Vector3(m[0] * p.x() + m[1] * p.y() + m[2] * p.z() + m[3], m[4] * p.x() + m[5] * p.y() + m[6] * p.z() + m[7],
                 m[8] * p.x() + m[9] * p.y() + m[10] * p.z() + m[11]);
}

/// The covered pixels of a footprint inside [x0, x1) x [y0, y1), with their blending weights and depth
/// intervals (an oriented splat's depth is where the pixel's ray meets its plane, kept within its ball).
template <typename Emit>
void for_each_covered_pixel(const Splat_footprint& f, const Pixel_inverse& inv, int x0, int y0, int x1, int y1,
                            Emit&& emit) {
  const int i0 = std::max<int>(f.i0, x0), i1 = std::min<int>(f.i1, x1 - 1);
  const int j0 = std::max<int>(f.j0, y0), j1 = std::min<int>(f.j1, y1 - 1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      double d2;
      if (!covers(f, i, j, d2) && !f.centre_only) continue;
      const float weight = float(std::exp(-std::min(d2, 4.0)));
      if (!f.oriented) {
        emit(i, j, weight, f.near_depth, f.far_depth);
        continue;
      }
      double z = inv.plane_depth(f, i + 0.5, j + 0.5);
      z = std::isfinite(z) ? std::clamp(z, double(f.depth_centre) - f.radius, double(f.depth_centre) + f.radius)
                           : double(f.depth_centre);
      emit(i, j, weight, float(z - f.radius), float(z + f.radius));
    }
}

template <typename Body>
bool loop(bool parallel, std::size_t n, std::size_t chunk, Body&& body, const Progress_callback& callback) {
  if (parallel) return chunked_for<CGAL::Parallel_if_available_tag>(n, body, callback, chunk);
  return chunked_for<CGAL::Sequential_tag>(n, body, callback, chunk);
}

}  // namespace

bool Splat_tiles::project(const Camera_view& view, const std::vector<Splat_source>& sources, bool parallel,
                          const Progress_callback& callback) {
  view_ = view;
  const Pixel_inverse inverse = pixel_inverse(view);
  sources_ = sources;
  width_ = view.camera().width;
  height_ = view.camera().height;
  tiles_x_ = (width_ + splat_tile_size - 1) / splat_tile_size;
  tiles_y_ = (height_ + splat_tile_size - 1) / splat_tile_size;
  const std::size_t tiles = std::size_t(tiles_x_) * tiles_y_;
  base_.assign(sources.size() + 1, 0);
  for (std::size_t s = 0; s < sources.size(); ++s) {
    const Splat_source& src = sources[s];
    if (src.radii && src.radii->size() != src.points->size())
      throw Parameter_error("radii: expected one radius per point (" + std::to_string(src.points->size()) +
                            "), got " + std::to_string(src.radii->size()));
    base_[s + 1] = base_[s] + src.points->size();
  }
  if (base_.back() > std::size_t(UINT32_MAX)) throw Parameter_error("points: more than 2^32 points in one image");
  const std::size_t total = base_.back();

  // Fixed chunks of points (their number depends on N only, never on the schedule): at most 32, so that
  // the per-chunk tile counters stay small next to the points.
  chunk_ = std::max<std::size_t>(16384, (total + 31) / 32);
  chunks_ = (total + chunk_ - 1) / chunk_;
  ranges_.resize(total);
  chunk_counts_.assign(chunks_ * tiles, 0);
  chunk_drawn_.assign(chunks_, 0);
  // Pass 1, every point: cull, project, and the tiles its disc may touch (stage 1 of the footprint only;
  // the full footprint is made in `fragments` for the tiles that are read).
  const bool done = loop(parallel, total, chunk_, [&](std::size_t b, std::size_t e) {
    const std::size_t c = b / chunk_;
    std::uint32_t* counts = chunk_counts_.data() + c * tiles;
    std::uint32_t drawn = 0;
    std::size_t s = std::size_t(std::upper_bound(base_.begin(), base_.end(), b) - base_.begin()) - 1;
    for (std::size_t g = b; g < e; ++g) {
      while (g >= base_[s + 1]) ++s;
      const Splat_source& src = sources[s];
      const std::size_t i = g - base_[s];
      const double r = src.radii ? (*src.radii)[i] : src.radius;
      Splat_footprint f;
      Screen_disc d;
      Tile_range& range = ranges_[g];
      range = Tile_range{0, -1, 0, -1};
      if (!screen_disc(view, transformed(src, i), r, f, d)) continue;
      if (!centre_in_image(f, width_, height_)) {  // rare (image border): decide the cull exactly now
        Vector3 n;
        if (!finish_footprint(view, inverse, r, view_normal(view, src, i, n) ? &n : nullptr, d, f)) continue;
        d.i0 = f.i0, d.i1 = f.i1, d.j0 = f.j0, d.j1 = f.j1;
      }
      ++drawn;
      range = Tile_range{std::int16_t(d.i0 / splat_tile_size), std::int16_t(d.i1 / splat_tile_size),
                         std::int16_t(d.j0 / splat_tile_size), std::int16_t(d.j1 / splat_tile_size)};
      for (int ty = range.ty0; ty <= range.ty1; ++ty)
        for (int tx = range.tx0; tx <= range.tx1; ++tx) ++counts[std::size_t(ty) * tiles_x_ + tx];
    }
    chunk_drawn_[c] = drawn;
  }, callback);
  if (!done) return false;
  points_drawn_ = 0;
  for (std::uint32_t d : chunk_drawn_) points_drawn_ += d;
  tile_touches_.assign(tiles, 0);
  for (std::size_t c = 0; c < chunks_; ++c)
    for (std::size_t t = 0; t < tiles; ++t) tile_touches_[t] += chunk_counts_[c * tiles + t];
  return true;
}

bool Splat_tiles::bin(const std::vector<char>* active, bool parallel, const Progress_callback& callback) {
  const std::size_t tiles = tile_touches_.size();
  // Prefix sums tile-major, chunk-minor: a tile's points end up in index order. The per-chunk counters
  // become the chunks' write cursors (zero for inactive tiles: nothing is written there).
  tile_begin_.assign(tiles + 1, 0);
  chunk_active_.assign(chunks_, 0);  // chunks with a point in an active tile (the others are skipped)
  std::uint64_t running = 0;
  for (std::size_t t = 0; t < tiles; ++t) {
    tile_begin_[t] = running;
    const bool on = tile_touches_[t] > 0 && (!active || (*active)[t]);
    for (std::size_t c = 0; c < chunks_; ++c) {
      std::uint32_t& count = chunk_counts_[c * tiles + t];
      const std::uint32_t n = on ? count : 0;
      chunk_active_[c] |= n > 0;
      count = std::uint32_t(running - tile_begin_[t]);  // cursor, relative to the tile's first entry
      running += n;
    }
    if (!on) tile_touches_[t] = 0;
  }
  tile_begin_[tiles] = running;
  if (running > std::uint64_t(UINT32_MAX)) throw Parameter_error("points: more than 2^32 tile entries in one image");
  entries_.resize(running);
  // Pass 2: the entries of the points reaching an active tile (their full footprints are made per tile, in
  // `fragments`, only for the tiles a query actually reads).
  return loop(parallel, ranges_.size(), chunk_, [&](std::size_t b, std::size_t e) {
    const std::size_t c = b / chunk_;
    std::uint32_t* cursor = chunk_counts_.data() + c * tiles;
    if (!chunk_active_[c]) return;  // none of its points reaches an active tile
    for (std::size_t g = b; g < e; ++g) {
      const Tile_range& range = ranges_[g];
      for (int ty = range.ty0; ty <= range.ty1; ++ty)
        for (int tx = range.tx0; tx <= range.tx1; ++tx) {
          const std::size_t t = std::size_t(ty) * tiles_x_ + tx;
          if (tile_touches_[t]) entries_[tile_begin_[t] + cursor[t]++] = std::uint32_t(g);
        }
    }
  }, callback);
}

void Splat_tiles::fragments(std::size_t t, Tile_fragments& out) const {
  const Pixel_inverse inverse = pixel_inverse(view_);
  const int tx = int(t % std::size_t(tiles_x_)), ty = int(t / std::size_t(tiles_x_));
  out.x0 = tx * splat_tile_size;
  out.y0 = ty * splat_tile_size;
  out.x1 = std::min(width_, out.x0 + splat_tile_size);
  out.y1 = std::min(height_, out.y0 + splat_tile_size);
  const std::size_t pixels = std::size_t(out.x1 - out.x0) * std::size_t(out.y1 - out.y0);
  out.offsets.assign(pixels + 2, 0);
  const std::uint32_t* first = entries_.data() + tile_begin_[t];
  const std::uint32_t* last = entries_.data() + tile_begin_[t + 1];
  // The full footprints of the tile's points (the same computation as in pass 1, so each keeps the point;
  // an empty range would only be a guard).
  out.footprints.resize(std::size_t(last - first));
  std::size_t s = 0;
  for (const std::uint32_t* g = first; g != last; ++g) {
    while (*g >= base_[s + 1]) ++s;  // entries are in increasing point order
    const Splat_source& src = sources_[s];
    const std::size_t i = *g - base_[s];
    Splat_footprint& f = out.footprints[std::size_t(g - first)];
    Vector3 n;
    if (!footprint(view_, inverse, transformed(src, i), src.radii ? (*src.radii)[i] : src.radius,
                   view_normal(view_, src, i, n) ? &n : nullptr, f))
      f.i0 = 0, f.i1 = -1;
  }
  // Count into offsets[slot + 2], prefix-sum, then fill through offsets[slot + 1] as cursors: afterwards
  // offsets[slot] .. offsets[slot + 1] delimit the pixel's list.
  for (const Splat_footprint& f : out.footprints)
    for_each_covered_pixel(f, inverse, out.x0, out.y0, out.x1, out.y1,
                           [&](int i, int j, float, float, float) { ++out.offsets[out.slot(i, j) + 2]; });
  for (std::size_t q = 2; q < pixels + 2; ++q) out.offsets[q] += out.offsets[q - 1];
  out.fragments.resize(out.offsets[pixels + 1]);
  for (const std::uint32_t* g = first; g != last; ++g) {
    const Splat_footprint& f = out.footprints[std::size_t(g - first)];
    for_each_covered_pixel(f, inverse, out.x0, out.y0, out.x1, out.y1, [&](int i, int j, float weight, float near, float far) {
      out.fragments[out.offsets[out.slot(i, j) + 1]++] = Splat_fragment{near, far, weight, *g};
    });
  }
  out.offsets.pop_back();
  for (std::size_t q = 0; q < pixels; ++q) {
    if (out.offsets[q + 1] - out.offsets[q] < 2) continue;
    std::sort(out.fragments.begin() + out.offsets[q], out.fragments.begin() + out.offsets[q + 1],
              [](const Splat_fragment& a, const Splat_fragment& c) {
                if (a.near_depth != c.near_depth) return a.near_depth < c.near_depth;
                if (a.far_depth != c.far_depth) return a.far_depth < c.far_depth;
                return a.point < c.point;
              });
  }
}

std::size_t Splat_tiles::memory_bytes() const {
  return ranges_.capacity() * sizeof(Tile_range) +
         chunk_active_.capacity() +
         (chunk_counts_.capacity() + chunk_drawn_.capacity() + tile_touches_.capacity() + entries_.capacity()) *
             sizeof(std::uint32_t) +
         tile_begin_.capacity() * sizeof(std::uint64_t);
}

}  // namespace pmorph::internal
