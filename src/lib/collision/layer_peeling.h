// pmorph (compiled part): the TLDI layer passes on one pixel's sorted fragment list.
#ifndef PMORPH_SRC_COLLISION_LAYER_PEELING_H
#define PMORPH_SRC_COLLISION_LAYER_PEELING_H

#include "../render/splat_rasterizer.h"

#include <cstdint>

namespace pmorph::internal {

/// A layer as blended from its fragments (near/far in view depth), with the labels of its points.
/// `front_far` is the blended far depth of the cylinders overlapping the front cylinder (the group that
/// gives `near_depth`), `back_near` the blended near depth of those overlapping the back cylinder (the group
/// of `far_depth`): in a stack (Fig. 3, ray x1) [near, front_far] and [back_near, far] are the front and back
/// groups' own depth ranges, whose centres are the two maximal balls of Sec. 4.2 (from the entry and from
/// the exit); when all of a layer's cylinders overlap, both equal the layer's range.
struct Peeled_layer {
  double near_depth = 0;
  double far_depth = 0;
  double front_far = 0;
  double back_near = 0;
  std::uint64_t labels = 0;
};

/// Returns the label mask of the fragment's point (bit of its part), or 0 when unlabelled.
struct Fragment_labels {
  const std::uint64_t* base = nullptr;  // part boundaries, `parts + 1` entries
  std::size_t parts = 0;
  std::uint64_t operator()(std::uint32_t point) const;
};

/// Peels the layers of one pixel front to back, one per call (layers on demand). For each layer:
/// - visibility pass: the front-most remaining cylinder (the list is sorted by near depth);
/// - stacking pass: the 128-bit occupancy array of the paper's Fig. 4, segments as long as that first
///   cylinder's depth extent, the first aligned to its near end; every remaining cylinder starting in the
///   covered range marks the segments its depth interval touches;
/// - counter pass: the run of set bits from bit 0 delimits the stack; a run filling all 128 bits splits
///   the layer there (the rest becomes the next layer);
/// - back visibility pass: the stack's cylinder reaching farthest;
/// - blending + normalization: near = Gaussian-weighted mean of the near depths of the cylinders
///   overlapping the front cylinder in depth, far = same with the far depths of those overlapping the
///   back cylinder (Sec. 4.2, Fig. 3); the same groups' far and near depths give front_far and back_near.
class Layer_peeler {
 public:
  Layer_peeler(const Splat_fragment* begin, const Splat_fragment* end, Fragment_labels labels = {})
      : current_(begin), end_(end), labels_(labels) {}
  bool next(Peeled_layer& layer);
  bool done() const { return current_ == end_; }

 private:
  const Splat_fragment* current_;
  const Splat_fragment* end_;
  Fragment_labels labels_;
};

}  // namespace pmorph::internal

#endif  // PMORPH_SRC_COLLISION_LAYER_PEELING_H
