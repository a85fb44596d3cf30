// pmorph (compiled part): what a Tldi_workspace holds between calls.
#ifndef PMORPH_SRC_COLLISION_TLDI_WORKSPACE_H
#define PMORPH_SRC_COLLISION_TLDI_WORKSPACE_H

#include "layer_peeling.h"

#include <pmorph/collision/tldi.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/enumerable_thread_specific.h>
#endif

#include <vector>

namespace pmorph::internal {

/// One thread's scratch space for the tiles it processes.
struct Tile_scratch {
  Tile_fragments a, b;
  std::vector<Peeled_layer> layers_a, layers_b;
  std::size_t memory_bytes() const {
    return (a.offsets.capacity() + b.offsets.capacity()) * sizeof(std::uint32_t) +
           (a.fragments.capacity() + b.fragments.capacity()) * sizeof(Splat_fragment) +
           (a.footprints.capacity() + b.footprints.capacity()) * sizeof(Splat_footprint) +
           (layers_a.capacity() + layers_b.capacity()) * sizeof(Peeled_layer);
  }
};

struct Tldi_workspace_impl {
  Splat_tiles a, b;
  std::vector<char> active;  // per tile: processed by this call
  std::vector<std::vector<Tldi_layer>> tile_layers;  // build_tldi: per tile, its pixels' layers
  std::vector<std::vector<std::uint32_t>> tile_counts;  // build_tldi: per tile, layers per pixel
#ifdef CGAL_LINKED_WITH_TBB
  tbb::enumerable_thread_specific<Tile_scratch> scratch;
  Tile_scratch& local() { return scratch.local(); }
#else
  Tile_scratch single;
  Tile_scratch& local() { return single; }
#endif
  std::size_t memory_bytes() const {
    std::size_t bytes = a.memory_bytes() + b.memory_bytes() + active.capacity();
    for (const auto& v : tile_layers) bytes += v.capacity() * sizeof(Tldi_layer);
    for (const auto& v : tile_counts) bytes += v.capacity() * sizeof(std::uint32_t);
#ifdef CGAL_LINKED_WITH_TBB
    for (const Tile_scratch& s : scratch) bytes += s.memory_bytes();
#else
    bytes += single.memory_bytes();
#endif
    return bytes;
  }
};

}  // namespace pmorph::internal

#endif  // PMORPH_SRC_COLLISION_TLDI_WORKSPACE_H
