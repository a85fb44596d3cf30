// pmorph (compiled part): the software splat rasterizer shared by the renderer and the TLDI.
//
// Design (CPU stand-in for the paper's GPU passes): per-pixel fragment lists built in two parallel passes
// over the points (count, prefix sum, fill), then each pixel's list sorted by depth. Everything the GPU
// pipeline derives per pixel (visibility, stacking, counter, back visibility, blending, normalization) is
// then a sweep over that sorted list. Work and memory are O(N + fragments + pixels): no spatial hierarchy.
#ifndef PMORPH_SRC_RENDER_SPLAT_RASTERIZER_H
#define PMORPH_SRC_RENDER_SPLAT_RASTERIZER_H

#include <pmorph/render/camera.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace pmorph::internal {

/// One pixel covered by one point's view-aligned cylinder: its depth interval [near, far] (view depth,
/// centre depth -/+ radius) and the Gaussian blending weight exp(-x^2), x = distance of the pixel centre to
/// the projected centre over the projected radius.
struct Splat_fragment {
  float near_depth;
  float far_depth;
  float weight;
  std::uint32_t point;  // index into the concatenation of the sources
};

/// A set of points with their radii: `radii` empty means every point has `radius`.
struct Splat_source {
  const std::vector<Vector3>* points = nullptr;
  const std::vector<double>* radii = nullptr;
  double radius = 0;
  /// Optional affine transform applied on the fly (row-major 3x4, identity when null): moving a cloud
  /// between frames then costs no copy.
  const double* transform = nullptr;
};

/// The fragment lists of the pixels of the rectangle [x0, x1) x [y0, y1) that the splats touch (the rest of
/// the image is empty and costs nothing): fragments[offsets[q] .. offsets[q+1]) for the rectangle's pixel
/// q, sorted by (near, far, point) so that the result does not depend on the thread schedule. begin/end take
/// image pixels p = j * width + i.
struct Fragment_buffer {
  int width = 0;
  int height = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::vector<std::uint64_t> offsets;
  std::unique_ptr<Splat_fragment[]> storage;  // not value-initialized: every slot is written by the fill pass
  Splat_fragment* fragments = nullptr;
  std::size_t fragment_count = 0;
  std::size_t points_drawn = 0;  // points inside the depth range

  bool empty() const { return x1 <= x0 || y1 <= y0; }
  const Splat_fragment* begin(std::size_t pixel) const { return fragments + offsets[local(pixel)]; }
  const Splat_fragment* end(std::size_t pixel) const {
    const std::size_t q = local(pixel);
    return fragments + (q == npos ? offsets[q] : offsets[q + 1]);
  }
  static constexpr std::size_t npos = 0;  // an empty slot: offsets[0] == 0, so begin == end
  std::size_t local(std::size_t pixel) const {
    const int i = int(pixel % std::size_t(width)), j = int(pixel / std::size_t(width));
    if (i < x0 || i >= x1 || j < y0 || j >= y1) return npos;
    return 1 + std::size_t(j - y0) * std::size_t(x1 - x0) + std::size_t(i - x0);
  }
  std::size_t memory_bytes() const {
    return offsets.capacity() * sizeof(std::uint64_t) + fragment_count * sizeof(Splat_fragment);
  }
};

/// Rasterizes the sources' cylinders (truncated cones under perspective: the screen radius is r times
/// the pixel scale at the centre's depth). A splat smaller than half a pixel is widened to half a pixel
/// so that it still covers the pixel holding its centre (the GPU's minimum point size). Points whose centre
/// lies outside [near, far] are culled. `parallel` selects TBB; the output is identical either way.
Fragment_buffer rasterize_splats(const Camera_view& view, const std::vector<Splat_source>& sources, bool parallel);

}  // namespace pmorph::internal

#endif  // PMORPH_SRC_RENDER_SPLAT_RASTERIZER_H
