// pmorph: the methods of the mesh sampler (Poisson disk or stratified), apart so that option structs can name
// them without the sampler's CGAL headers.
#ifndef PMORPH_SAMPLING_MESH_SAMPLING_METHOD_H
#define PMORPH_SAMPLING_MESH_SAMPLING_METHOD_H

namespace pmorph {

/// \ingroup PkgPmorphSampling
/// How sample_triangle_soup() places its samples.
enum class Mesh_sampling_method {
  /// Poisson disk: weighted sample elimination (Yuksel 2015) of `oversampling` x N random candidates.
  /// Nearest-neighbour distances around 0.8 h, covering radius about 1.05 h; sequential elimination (~20 us
  /// per sample).
  sample_elimination,
  /// Stratified: one jittered sample in each of N strata of equal area along a space-filling order of the
  /// surface (triangles in Morton order of their centroids, inside each triangle a continuous curve through
  /// its recursive 4-split), so every sample is uniform over its own 1/N of the area and any triangle holds
  /// its share of the N samples within less than 2. No minimum distance (samples of adjacent strata can be
  /// close) and a covering radius of about 1.3-1.45 h, but exactly N samples, parallel, 60-120x faster at
  /// 680k samples. For inputs that need a dense sampling without holes rather than blue noise.
  stratified
};

}  // namespace pmorph

#endif  // PMORPH_SAMPLING_MESH_SAMPLING_METHOD_H
