#include "layer_peeling.h"

#include <algorithm>
#include <cmath>

namespace pmorph::internal {

namespace {

constexpr int stack_bits = 128;

/// The paper's 128-bit occupancy array (four 32-bit RGBA channels), as two 64-bit words.
struct Occupancy {
  std::uint64_t word[2] = {0, 0};
  void fill(int s0, int s1) {  // segments s0..s1 inclusive, 0 <= s0 <= s1 < 128
    for (int w = 0; w < 2; ++w) {
      const int lo = std::max(s0, 64 * w), hi = std::min(s1, 64 * w + 63);
      if (lo > hi) continue;
      const int count = hi - lo + 1;
      const std::uint64_t run = count == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << count) - 1);
      word[w] |= run << (lo - 64 * w);
    }
  }
  /// Length of the run of set bits starting at bit 0 (the counter pass).
  int leading_run() const {
    if (word[0] != ~std::uint64_t(0)) return __builtin_ctzll(~word[0]);
    if (word[1] != ~std::uint64_t(0)) return 64 + __builtin_ctzll(~word[1]);
    return stack_bits;
  }
};

/// Segment index of a depth offset, clamped to the array.
int segment(double offset, double length, bool upper) {
  const double s = offset / length;
  const double index = upper ? std::ceil(s) - 1 : std::floor(s);
  return int(std::clamp(index, 0.0, double(stack_bits - 1)));
}

/// Depth extent of the first cylinder, never zero (a zero radius would make the quantization undefined).
double segment_length(const Splat_fragment& f) {
  const double extent = double(f.far_depth) - double(f.near_depth);
  return std::max(extent, 1e-7 * std::max(1.0, std::abs(double(f.near_depth))));
}

}  // namespace

std::uint64_t Fragment_labels::operator()(std::uint32_t point) const {
  if (parts == 0) return 0;
  const std::size_t part = std::size_t(std::upper_bound(base, base + parts + 1, std::uint64_t(point)) - base) - 1;
  return part < 64 ? (std::uint64_t(1) << part) : 0;
}

bool Layer_peeler::next(Peeled_layer& layer) {
  if (current_ == end_) return false;
  const Splat_fragment& first = *current_;  // visibility pass: the list is sorted by near depth
  const double base = first.near_depth;
  const double length = segment_length(first);
  const double limit = base + stack_bits * length;

  Occupancy bits;  // stacking pass
  for (const Splat_fragment* f = current_; f != end_ && f->near_depth < limit; ++f)
    bits.fill(segment(f->near_depth - base, length, false),
              std::max(segment(f->near_depth - base, length, false), segment(f->far_depth - base, length, true)));
  const int run = bits.leading_run();  // counter pass
  const double stack_end = run == stack_bits ? limit : base + run * length;

  const Splat_fragment* stop = current_;
  const Splat_fragment* back = current_;  // back visibility pass
  for (; stop != end_ && stop->near_depth < stack_end; ++stop)
    if (stop->far_depth >= back->far_depth) back = stop;

  double near_sum = 0, front_far_sum = 0, near_weight = 0, far_sum = 0, back_near_sum = 0, far_weight = 0;  // blending
  std::uint64_t labels = 0;
  for (const Splat_fragment* f = current_; f != stop; ++f) {
    if (f->near_depth <= first.far_depth) {
      near_sum += double(f->weight) * f->near_depth;
      front_far_sum += double(f->weight) * f->far_depth;
      near_weight += f->weight;
    }
    if (f->far_depth >= back->near_depth && f->near_depth <= back->far_depth) {
      far_sum += double(f->weight) * f->far_depth;
      back_near_sum += double(f->weight) * f->near_depth;
      far_weight += f->weight;
    }
    if (labels_.parts) labels |= labels_(f->point);
  }
  // Normalization (the weights are positive: every fragment has exp(-x^2) with x bounded).
  layer.near_depth = near_weight > 0 ? near_sum / near_weight : double(first.near_depth);
  layer.far_depth = far_weight > 0 ? far_sum / far_weight : double(back->far_depth);
  layer.front_far = near_weight > 0 ? front_far_sum / near_weight : double(first.far_depth);
  layer.back_near = far_weight > 0 ? back_near_sum / far_weight : double(back->near_depth);
  layer.labels = labels;
  current_ = stop;
  return true;
}

}  // namespace pmorph::internal
