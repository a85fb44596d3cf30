#include "splat_rasterizer.h"

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

namespace pmorph::internal {

namespace {

struct Footprint {
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;  // inclusive pixel range
  double cx = 0, cy = 0, radius_px = 0;
  float near_depth = 0, far_depth = 0;
  bool centre_only = false;  // no pixel centre inside the disc: the pixel holding the centre
};

/// The screen footprint of one point; false when culled.
bool footprint(const Camera_view& view, const Vector3& world, double radius, Footprint& f) {
  const Vector3 v = view.to_view(world);
  if (!view.in_depth_range(v.z()) || !std::isfinite(radius) || radius < 0) return false;
  const int w = view.camera().width, h = view.camera().height;
  view.to_pixel(v, f.cx, f.cy);
  f.radius_px = std::max(0.5, radius * view.pixels_per_unit(v.z()));
  if (!std::isfinite(f.cx) || !std::isfinite(f.cy)) return false;
  if (f.cx + f.radius_px < 0 || f.cy + f.radius_px < 0 || f.cx - f.radius_px > w || f.cy - f.radius_px > h)
    return false;
  f.i0 = std::max(0, int(std::ceil(f.cx - f.radius_px - 0.5)));
  f.i1 = std::min(w - 1, int(std::floor(f.cx + f.radius_px - 0.5)));
  f.j0 = std::max(0, int(std::ceil(f.cy - f.radius_px - 0.5)));
  f.j1 = std::min(h - 1, int(std::floor(f.cy + f.radius_px - 0.5)));
  f.near_depth = float(v.z() - radius);
  f.far_depth = float(v.z() + radius);
  // Does the disc hold any pixel centre? If not, the splat keeps the pixel its centre falls in.
  bool any = false;
  const double r2 = f.radius_px * f.radius_px;
  for (int j = f.j0; j <= f.j1 && !any; ++j)
    for (int i = f.i0; i <= f.i1 && !any; ++i) {
      const double dx = i + 0.5 - f.cx, dy = j + 0.5 - f.cy;
      any = dx * dx + dy * dy <= r2;
    }
  if (!any) {
    const int i = int(std::floor(f.cx)), j = int(std::floor(f.cy));
    if (i < 0 || j < 0 || i >= w || j >= h) return false;
    f.i0 = f.i1 = i;
    f.j0 = f.j1 = j;
    f.centre_only = true;
  }
  return true;
}

template <typename Emit>
void for_each_covered_pixel(const Footprint& f, int width, Emit&& emit) {
  const double r2 = f.radius_px * f.radius_px;
  for (int j = f.j0; j <= f.j1; ++j)
    for (int i = f.i0; i <= f.i1; ++i) {
      const double dx = i + 0.5 - f.cx, dy = j + 0.5 - f.cy;
      const double d2 = dx * dx + dy * dy;
      if (f.centre_only)
        emit(std::size_t(j) * width + i, float(std::exp(-std::min(d2 / r2, 4.0))));
      else if (d2 <= r2)
        emit(std::size_t(j) * width + i, float(std::exp(-d2 / r2)));
    }
}

}  // namespace

Fragment_buffer rasterize_splats(const Camera_view& view, const std::vector<Splat_source>& sources, bool parallel) {
  const int w = view.camera().width, h = view.camera().height;
  const std::size_t pixels = std::size_t(w) * h;
  std::vector<std::size_t> base(sources.size() + 1, 0);
  for (std::size_t s = 0; s < sources.size(); ++s) {
    const Splat_source& src = sources[s];
    if (src.radii && src.radii->size() != src.points->size())
      throw Parameter_error("radii: expected one radius per point (" + std::to_string(src.points->size()) +
                            "), got " + std::to_string(src.radii->size()));
    base[s + 1] = base[s] + src.points->size();
  }
  if (base.back() > std::size_t(UINT32_MAX)) throw Parameter_error("points: more than 2^32 points in one image");
  const std::size_t total = base.back();

  auto loop = [&](std::size_t n, const std::function<void(std::size_t, std::size_t)>& body) {
    if (parallel)
      chunked_for<CGAL::Parallel_if_available_tag>(n, body, {}, 1024);
    else
      chunked_for<CGAL::Sequential_tag>(n, body, {}, 1024);
  };
  auto locate = [&](std::size_t g, Vector3& p, double& r) {
    const std::size_t s = std::size_t(std::upper_bound(base.begin(), base.end(), g) - base.begin()) - 1;
    const Splat_source& src = sources[s];
    const std::size_t i = g - base[s];
    p = (*src.points)[i];
    if (src.transform) {
      const double* m = src.transform;
      p = Vector3(m[0] * p.x() + m[1] * p.y() + m[2] * p.z() + m[3], m[4] * p.x() + m[5] * p.y() + m[6] * p.z() + m[7],
                  m[8] * p.x() + m[9] * p.y() + m[10] * p.z() + m[11]);
    }
    r = src.radii ? (*src.radii)[i] : src.radius;
  };

  // Pass 1: count the fragments of every pixel.
  std::unique_ptr<std::atomic<std::uint32_t>[]> counts(new std::atomic<std::uint32_t>[pixels]);
  loop(pixels, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) counts[p].store(0, std::memory_order_relaxed);
  });
  std::atomic<std::size_t> drawn{0};
  loop(total, [&](std::size_t b, std::size_t e) {
    std::size_t local = 0;
    for (std::size_t g = b; g < e; ++g) {
      Vector3 p;
      double r;
      locate(g, p, r);
      Footprint f;
      if (!footprint(view, p, r, f)) continue;
      ++local;
      for_each_covered_pixel(f, w, [&](std::size_t pixel, float) {
        counts[pixel].fetch_add(1, std::memory_order_relaxed);
      });
    }
    drawn += local;
  });

  Fragment_buffer out;
  out.width = w;
  out.height = h;
  out.points_drawn = drawn;
  out.offsets.resize(pixels + 1);
  out.offsets[0] = 0;
  for (std::size_t p = 0; p < pixels; ++p) out.offsets[p + 1] = out.offsets[p] + counts[p].load();
  out.fragments.resize(out.offsets[pixels]);

  // Pass 2: fill (the slot order inside a pixel depends on the schedule; the sort below removes that).
  loop(pixels, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) counts[p].store(0, std::memory_order_relaxed);
  });
  loop(total, [&](std::size_t b, std::size_t e) {
    for (std::size_t g = b; g < e; ++g) {
      Vector3 p;
      double r;
      locate(g, p, r);
      Footprint f;
      if (!footprint(view, p, r, f)) continue;
      for_each_covered_pixel(f, w, [&](std::size_t pixel, float weight) {
        const std::uint32_t slot = counts[pixel].fetch_add(1, std::memory_order_relaxed);
        out.fragments[out.offsets[pixel] + slot] =
            Splat_fragment{f.near_depth, f.far_depth, weight, std::uint32_t(g)};
      });
    }
  });

  loop(pixels, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p)
      std::sort(out.fragments.begin() + out.offsets[p], out.fragments.begin() + out.offsets[p + 1],
                [](const Splat_fragment& a, const Splat_fragment& c) {
                  if (a.near_depth != c.near_depth) return a.near_depth < c.near_depth;
                  if (a.far_depth != c.far_depth) return a.far_depth < c.far_depth;
                  return a.point < c.point;
                });
  });
  return out;
}

}  // namespace pmorph::internal
