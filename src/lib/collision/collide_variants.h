// pmorph (compiled part): several (compression factor, solid, stack surfaces) variants of one collision query from a single
// rasterization: what the benchmark's rho sweep of both tests needs.
#ifndef PMORPH_SRC_COLLISION_COLLIDE_VARIANTS_H
#define PMORPH_SRC_COLLISION_COLLIDE_VARIANTS_H

#include "tldi_workspace.h"

#include <pmorph/collision/collide.h>

#include <vector>

namespace pmorph::internal {

struct Compression_variant {
  double compression_factor;
  bool solid;
  bool stack_surfaces;
};

/// One result per variant from one rasterization and one sweep (options.compression_factor, options.solid
/// and options.stack_surfaces are ignored); each carries the shared build time and the sweep's query time.
std::vector<Collision_result> collide_for_each_variant(const Splat_cloud& a, const Splat_cloud& b, const Camera& camera,
                                                       const std::vector<Compression_variant>& variants,
                                                       const Collision_options& options);

/// A cloud that stays put over many queries with one camera (the benchmark's A): projected, binned into
/// every tile it touches and given its per-tile fragment lists once. A query against it reads the same
/// fragments the query would make (a tile's list does not depend on which tiles are binned), so its answers
/// are those of collide_for_each_variant on the cloud itself; its build_ms counts only B. The tiles point
/// into `cloud`'s arrays only while the constructor runs.
struct Fixed_splat_cloud {
  Fixed_splat_cloud(const Splat_cloud& cloud, const Camera& camera, bool parallel = true);
  int width, height;
  Splat_tiles tiles;
  std::vector<Tile_fragments> fragments;  // per tile (empty for the tiles it does not touch)
};

std::vector<Collision_result> collide_for_each_variant(const Fixed_splat_cloud& a, const Splat_cloud& b,
                                                       const Camera& camera,
                                                       const std::vector<Compression_variant>& variants,
                                                       const Collision_options& options);

}  // namespace pmorph::internal

#endif  // PMORPH_SRC_COLLISION_COLLIDE_VARIANTS_H
