// pmorph (compiled part): the software splat rasterizer shared by the renderer and the TLDI.
//
// Design (CPU stand-in for the paper's GPU passes), tile-binned so that every pass stays in cache:
// 1. project: every point once (transform, cull, projected disc), counting per fixed chunk of points how
//    many discs may touch each 32 x 32 screen tile;
// 2. bin: a counting sort of the points into the tiles that are asked for (all touched tiles for a full
//    TLDI or a picture; for a collision only the tiles both clouds touch: the query needs no other pixel),
//    each tile's points in index order (fixed chunks + prefix sums: independent of the thread schedule);
// 3. per tile, on demand and in parallel over tiles: the full footprints of the tile's points and its
//    per-pixel fragment lists (count, prefix sum, fill, sort by depth) in a small reusable buffer.
//    Everything the GPU pipeline derives per pixel (visibility, stacking, counter, back visibility,
//    blending, normalization) is then a sweep over that
//    sorted list. Work and memory are O(N + fragments of the tiles asked for + tiles): no spatial
//    hierarchy, no per-pixel array of the whole image.
#ifndef PMORPH_SRC_RENDER_SPLAT_RASTERIZER_H
#define PMORPH_SRC_RENDER_SPLAT_RASTERIZER_H

#include <pmorph/internal/parallel.h>
#include <pmorph/render/camera.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace pmorph::internal {

/// One pixel covered by one point's splat: its depth interval [near, far] (view depth -/+ radius: the
/// centre's depth for a view-aligned cylinder, the depth where the pixel's ray meets the splat's plane for
/// an oriented splat) and the Gaussian blending weight exp(-x^2), x = distance of the pixel centre to the
/// projected centre over the projected radius (an ellipse's Mahalanobis distance for an oriented splat).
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
  /// Optional unit normals (one per point): oriented splats. Null: view-aligned cylinders (the paper's).
  const std::vector<Vector3>* normals = nullptr;
  /// Optional affine transform applied on the fly (row-major 3x4, identity when null): moving a cloud
  /// between frames then costs no copy.
  const double* transform = nullptr;
};

/// Screen tiles are this many pixels square (32 x 32 x 4-byte counters = 4 KB: a tile's lists stay in L1/L2).
constexpr int splat_tile_size = 32;

/// The screen footprint of one point (pixel range inclusive; i1 < i0 when culled).
struct Splat_footprint {
  float cx, cy, radius_px;
  float near_depth, far_depth;
  std::int16_t i0, i1, j0, j1;
  bool centre_only;  // no pixel centre inside the disc: the splat keeps the pixel holding its centre
  // Oriented splats only (oriented = false: a view-aligned cylinder). The projected disc is the ellipse
  // q^T [conic_a conic_b; conic_b conic_c] q <= 1 (q: pixel offset from (cx, cy)); the plane is
  // n . x = plane_d in view coordinates; depth_centre is the centre's view depth, radius its radius.
  bool oriented;
  float conic_a, conic_b, conic_c;
  float nx, ny, nz, plane_d, depth_centre, radius;
};

/// The tiles a point's disc may touch (inclusive; tx1 < tx0 when culled).
struct Tile_range {
  std::int16_t tx0, tx1, ty0, ty1;
};

/// The per-pixel fragment lists of one tile, sorted by (near, far, point) so that the result does not
/// depend on the thread schedule. Pixels are addressed by image coordinates (i, j) inside the tile.
struct Tile_fragments {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the tile's pixel rectangle [x0, x1) x [y0, y1)
  std::vector<std::uint32_t> offsets;
  std::vector<Splat_fragment> fragments;
  std::vector<Splat_footprint> footprints;  // scratch: the full footprints of the tile's points
  std::size_t slot(int i, int j) const { return std::size_t(j - y0) * std::size_t(x1 - x0) + std::size_t(i - x0); }
  const Splat_fragment* begin(int i, int j) const { return fragments.data() + offsets[slot(i, j)]; }
  const Splat_fragment* end(int i, int j) const { return fragments.data() + offsets[slot(i, j) + 1]; }
  bool empty(int i, int j) const { return offsets[slot(i, j)] == offsets[slot(i, j) + 1]; }
};

/// The splats of one image binned into tiles. Rasterizes cylinders (truncated cones under perspective: the
/// screen radius is r times the pixel scale at the centre's depth). A splat smaller than half a pixel is
/// widened to half a pixel so that it still covers the pixel holding its centre (the GPU's minimum point
/// size). Points whose centre lies outside [near, far] are culled. Reusable: buffers keep their capacity
/// from one frame to the next. `parallel` selects TBB; the output is identical either way.
class Splat_tiles {
 public:
  Splat_tiles() : view_(Camera()) {}
  /// Pass 1: every point of the sources projected, and per tile the number of points whose disc may touch
  /// it. The sources must stay alive until the last call of `bin`. `callback` is polled between chunks of
  /// points (1/32 of them, at least 16384); false when it asked to stop (the tiles are then unusable).
  bool project(const Camera_view& view, const std::vector<Splat_source>& sources, bool parallel,
               const Progress_callback& callback = {});
  /// Pass 2 (once per project): the points reaching a tile t with active[t] != 0 (every touched tile when
  /// `active` is null), binned into those tiles. Polled as `project`; false when cancelled.
  bool bin(const std::vector<char>* active, bool parallel, const Progress_callback& callback = {});
  /// Pass 3, on demand: the full footprints of tile t's points and its fragment lists; `out` is reused.
  void fragments(std::size_t t, Tile_fragments& out) const;

  int width() const { return width_; }
  int height() const { return height_; }
  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }
  std::size_t tile_count() const { return tile_touches_.size(); }
  /// Points whose disc may reach tile t (an upper bound of the splats with fragments there).
  std::uint32_t tile_touches(std::size_t t) const { return tile_touches_[t]; }
  std::size_t points_drawn() const { return points_drawn_; }
  /// Bytes held by the footprints, counters and bins (capacity: what the reusable buffers occupy).
  std::size_t memory_bytes() const;

 private:
  int width_ = 0, height_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  std::size_t chunk_ = 1, chunks_ = 0, points_drawn_ = 0;
  Camera_view view_;
  std::vector<Splat_source> sources_;
  std::vector<std::size_t> base_;  // first point index of each source
  std::vector<Tile_range> ranges_;
  std::vector<std::uint32_t> chunk_counts_;  // chunks_ x tiles, row-major by chunk; then per-chunk cursors
  std::vector<std::uint32_t> chunk_drawn_;
  std::vector<char> chunk_active_;
  std::vector<std::uint32_t> tile_touches_;
  std::vector<std::uint64_t> tile_begin_;  // tiles + 1: the bins of the active tiles in `entries_`
  std::vector<std::uint32_t> entries_;
};

}  // namespace pmorph::internal

#endif  // PMORPH_SRC_RENDER_SPLAT_RASTERIZER_H
