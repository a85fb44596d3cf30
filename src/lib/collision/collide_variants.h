// pmorph (compiled part): several (compression factor, solid) variants of one collision query from a single
// rasterization: what the benchmark's rho sweep of both tests needs.
#ifndef PMORPH_SRC_COLLISION_COLLIDE_VARIANTS_H
#define PMORPH_SRC_COLLISION_COLLIDE_VARIANTS_H

#include <pmorph/collision/collide.h>

#include <vector>

namespace pmorph::internal {

struct Compression_variant {
  double compression_factor;
  bool solid;
};

/// One result per variant (options.compression_factor and options.solid are ignored); each carries the
/// shared build time.
std::vector<Collision_result> collide_for_each_variant(const Splat_cloud& a, const Splat_cloud& b, const Camera& camera,
                                                       const std::vector<Compression_variant>& variants,
                                                       const Collision_options& options);

}  // namespace pmorph::internal

#endif  // PMORPH_SRC_COLLISION_COLLIDE_VARIANTS_H
