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
  float cx = 0, cy = 0, radius_px = 0;
  float near_depth = 0, far_depth = 0;
  bool centre_only = false;  // no pixel centre inside the disc: the pixel holding the centre
};

/// The screen footprint of one point; false when culled.
bool footprint(const Camera_view& view, const Vector3& world, double radius, Footprint& f) {
  const Vector3 v = view.to_view(world);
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
  f.i0 = std::max(0, int(std::ceil(f.cx - f.radius_px - 0.5)));
  f.i1 = std::min(w - 1, int(std::floor(f.cx + f.radius_px - 0.5)));
  f.j0 = std::max(0, int(std::ceil(f.cy - f.radius_px - 0.5)));
  f.j1 = std::min(h - 1, int(std::floor(f.cy + f.radius_px - 0.5)));
  f.near_depth = float(v.z() - radius);
  f.far_depth = float(v.z() + radius);
  // Does the disc hold any pixel centre? If not, the splat keeps the pixel its centre falls in.
  bool any = false;
  const double r2 = double(f.radius_px) * f.radius_px;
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
  const double r2 = double(f.radius_px) * f.radius_px;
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
      chunked_for<CGAL::Parallel_if_available_tag>(n, body, {}, 2048);
    else
      chunked_for<CGAL::Sequential_tag>(n, body, {}, 2048);
  };

  // Pass 1: every point's footprint (transform, cull, project) once, and the rectangle they cover.
  std::vector<Footprint> footprints(total);
  std::vector<char> visible(total, 0);
  std::atomic<int> x0{w}, y0{h}, x1{0}, y1{0};
  std::atomic<std::size_t> drawn{0};
  auto lower = [](std::atomic<int>& a, int v) {
    for (int cur = a.load(); v < cur && !a.compare_exchange_weak(cur, v);) {
    }
  };
  auto raise = [](std::atomic<int>& a, int v) {
    for (int cur = a.load(); v > cur && !a.compare_exchange_weak(cur, v);) {
    }
  };
  for (std::size_t s = 0; s < sources.size(); ++s) {
    const Splat_source& src = sources[s];
    loop(src.points->size(), [&](std::size_t b, std::size_t e) {
      int bx0 = w, by0 = h, bx1 = 0, by1 = 0;
      std::size_t local = 0;
      for (std::size_t i = b; i < e; ++i) {
        Vector3 p = (*src.points)[i];
        if (src.transform) {
          const double* m = src.transform;
          p = Vector3(m[0] * p.x() + m[1] * p.y() + m[2] * p.z() + m[3], m[4] * p.x() + m[5] * p.y() + m[6] * p.z() + m[7],
                      m[8] * p.x() + m[9] * p.y() + m[10] * p.z() + m[11]);
        }
        const double r = src.radii ? (*src.radii)[i] : src.radius;
        Footprint& f = footprints[base[s] + i];
        if (!footprint(view, p, r, f)) continue;
        visible[base[s] + i] = 1;
        ++local;
        bx0 = std::min(bx0, f.i0);
        by0 = std::min(by0, f.j0);
        bx1 = std::max(bx1, f.i1 + 1);
        by1 = std::max(by1, f.j1 + 1);
      }
      drawn += local;
      if (local) {
        lower(x0, bx0);
        lower(y0, by0);
        raise(x1, bx1);
        raise(y1, by1);
      }
    });
  }

  Fragment_buffer out;
  out.width = w;
  out.height = h;
  out.points_drawn = drawn;
  if (drawn == 0) {
    out.offsets.assign(2, 0);
    return out;
  }
  out.x0 = x0;
  out.y0 = y0;
  out.x1 = x1;
  out.y1 = y1;
  const std::size_t rw = std::size_t(out.x1 - out.x0), pixels = rw * std::size_t(out.y1 - out.y0);
  auto slot = [&](std::size_t pixel) {  // image pixel -> rectangle slot (1-based, see Fragment_buffer)
    return 1 + (pixel / w - out.y0) * rw + (pixel % w - out.x0);
  };

  // Pass 2: count the fragments of every pixel of the rectangle.
  std::unique_ptr<std::atomic<std::uint32_t>[]> counts(new std::atomic<std::uint32_t>[pixels + 1]);
  loop(pixels + 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) counts[q].store(0, std::memory_order_relaxed);
  });
  loop(total, [&](std::size_t b, std::size_t e) {
    for (std::size_t g = b; g < e; ++g)
      if (visible[g])
        for_each_covered_pixel(footprints[g], w, [&](std::size_t pixel, float) {
          counts[slot(pixel)].fetch_add(1, std::memory_order_relaxed);
        });
  });
  out.offsets.resize(pixels + 2);
  out.offsets[0] = out.offsets[1] = 0;
  for (std::size_t q = 1; q <= pixels; ++q) out.offsets[q + 1] = out.offsets[q] + counts[q].load();
  out.fragment_count = out.offsets[pixels + 1];
  out.storage.reset(new Splat_fragment[out.fragment_count]);
  out.fragments = out.storage.get();

  // Pass 3: fill (the slot order inside a pixel depends on the schedule; the sort below removes that).
  loop(pixels + 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b; q < e; ++q) counts[q].store(0, std::memory_order_relaxed);
  });
  loop(total, [&](std::size_t b, std::size_t e) {
    for (std::size_t g = b; g < e; ++g) {
      if (!visible[g]) continue;
      const Footprint& f = footprints[g];
      for_each_covered_pixel(f, w, [&](std::size_t pixel, float weight) {
        const std::size_t q = slot(pixel);
        const std::uint32_t k = counts[q].fetch_add(1, std::memory_order_relaxed);
        out.fragments[out.offsets[q] + k] = Splat_fragment{f.near_depth, f.far_depth, weight, std::uint32_t(g)};
      });
    }
  });

  loop(pixels, [&](std::size_t b, std::size_t e) {
    for (std::size_t q = b + 1; q < e + 1; ++q) {
      if (out.offsets[q + 1] - out.offsets[q] < 2) continue;
      std::sort(out.fragments + out.offsets[q], out.fragments + out.offsets[q + 1],
                [](const Splat_fragment& a, const Splat_fragment& c) {
                  if (a.near_depth != c.near_depth) return a.near_depth < c.near_depth;
                  if (a.far_depth != c.far_depth) return a.far_depth < c.far_depth;
                  return a.point < c.point;
                });
    }
  });
  return out;
}

}  // namespace pmorph::internal
