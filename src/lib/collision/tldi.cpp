#include "tldi_workspace.h"

#include <pmorph/collision/tldi.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/internal/sub_progress.h>
#include <pmorph/render/splat_radii.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pmorph {

void Splat_cloud::validate(const std::string& name) const {
  if (!radii.empty() && radii.size() != points.size())
    throw Input_error(name + ": " + std::to_string(radii.size()) + " radii for " + std::to_string(points.size()) +
                      " points");
  if (radii.empty() && !points.empty() && !(radius > 0 && std::isfinite(radius)))
    throw Parameter_error(name + " radius: must be positive (or give per-point radii)");
  for (std::size_t i = 0; i < radii.size(); ++i)
    if (!(radii[i] >= 0) || !std::isfinite(radii[i]))
      throw Input_error(name + ": radius of point " + std::to_string(i) + " is negative or not finite");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x()) || !std::isfinite(points[i].y()) || !std::isfinite(points[i].z()))
      throw Input_error(name + ": point " + std::to_string(i) + " has a non-finite coordinate");
  for (double m : transform)
    if (!std::isfinite(m)) throw Parameter_error(name + " transform: not finite");
  if (!normals.empty() && normals.size() != points.size())
    throw Input_error(name + ": " + std::to_string(normals.size()) + " normals for " + std::to_string(points.size()) +
                      " points");
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (!(normals[i].norm() > 0) || !std::isfinite(normals[i].norm()))
      throw Input_error(name + ": normal of point " + std::to_string(i) + " is zero or not finite");
}

void Splat_cloud::set_transform(const std::array<double, 16>& m) {
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
    throw Parameter_error("transform: the last row must be 0 0 0 1 (affine transforms only)");
  std::copy(m.begin(), m.begin() + 12, transform.begin());
}

void estimate_radii(Splat_cloud& cloud, unsigned int k, double scale, double splat_scale, bool parallel,
                    const Progress_callback& callback) {
  cloud.radii = knn_splat_radii(cloud.points, k, scale, parallel, callback);
  if (splat_scale != 1.0)
    for (double& r : cloud.radii) r *= splat_scale;
}

void estimate_normals(Splat_cloud& cloud, unsigned int k, bool parallel) {
  if (k < 2) throw Parameter_error("k: a normal needs at least 2 neighbours");
  if (cloud.points.size() <= k)
    throw Input_error("splat normals: need more than k = " + std::to_string(k) + " points, got " +
                      std::to_string(cloud.points.size()));
  const internal::Neighbor_search search(cloud.points);
  cloud.normals.assign(cloud.points.size(), Vector3(0, 0, 1));
  auto body = [&](std::size_t b, std::size_t e) {
    std::vector<std::size_t> indices;
    std::vector<double> squared;
    for (std::size_t i = b; i < e; ++i) {
      search.k_nearest(cloud.points[i], k + 1, indices, squared);  // the point itself comes back first
      Vector3 mean = Vector3::Zero();
      for (std::size_t q : indices) mean += cloud.points[q];
      mean /= double(indices.size());
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (std::size_t q : indices) covariance += (cloud.points[q] - mean) * (cloud.points[q] - mean).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
      const Vector3 n = solver.eigenvectors().col(0);  // eigenvalues in increasing order
      if (n.allFinite() && n.norm() > 0) cloud.normals[i] = n.normalized();
    }
  };
  if (parallel)
    internal::chunked_for<CGAL::Parallel_if_available_tag>(cloud.points.size(), body);
  else
    internal::chunked_for<CGAL::Sequential_tag>(cloud.points.size(), body);
}

Tldi_workspace::Tldi_workspace() : impl_(std::make_unique<internal::Tldi_workspace_impl>()) {}
Tldi_workspace::~Tldi_workspace() = default;
Tldi_workspace::Tldi_workspace(Tldi_workspace&&) noexcept = default;
Tldi_workspace& Tldi_workspace::operator=(Tldi_workspace&&) noexcept = default;
std::size_t Tldi_workspace::memory_bytes() const { return impl_->memory_bytes(); }

Tldi build_tldi(const Splat_cloud& cloud, const Camera& camera, std::size_t max_layers, bool parallel,
                Tldi_workspace* workspace, const Progress_callback& callback) {
  static_assert(Tldi::tile_size == internal::splat_tile_size, "a Tldi stores the rasterizer's tiles");
  const Camera_view view(camera);
  cloud.validate("build_tldi");
  auto cancelled = [] { return Operation_cancelled("build_tldi: cancelled"); };
  if (callback && !callback(0.0)) throw cancelled();
  Tldi_workspace local_workspace;
  internal::Tldi_workspace_impl& ws = (workspace ? *workspace : local_workspace).impl();
  internal::Splat_source source;
  source.points = &cloud.points;
  source.radii = cloud.radii.empty() ? nullptr : &cloud.radii;
  source.radius = cloud.radius;
  source.normals = cloud.normals.empty() ? nullptr : &cloud.normals;
  source.transform = cloud.transform.data();
  internal::Splat_tiles& tiles = ws.a;
  // Progress: projection 0-30 %, binning 30-40 %, the tiles' layers 40-100 % (the concatenation after
  // them is a copy of the layers: a few ms at 10^6 points).
  if (!tiles.project(view, {source}, parallel, internal::sub_progress(callback, 0.0, 0.3))) throw cancelled();
  if (!tiles.bin(nullptr, parallel, internal::sub_progress(callback, 0.3, 0.4))) throw cancelled();

  // Tiles are peeled in parallel into their own buffers (each writes only its slots), then concatenated
  // in tile order: deterministic.
  const std::size_t tile_count = tiles.tile_count();
  ws.tile_layers.resize(tile_count);
  ws.tile_counts.resize(tile_count);
  auto peel_tiles = [&](std::size_t b, std::size_t e) {
    internal::Tile_scratch& scratch = ws.local();
    for (std::size_t t = b; t < e; ++t) {
      std::vector<Tldi_layer>& layers = ws.tile_layers[t];
      layers.clear();
      ws.tile_counts[t].clear();
      if (!tiles.tile_touches(t)) continue;
      internal::Tile_fragments& fragments = scratch.a;
      tiles.fragments(t, fragments);
      std::vector<std::uint32_t>& counts = ws.tile_counts[t];
      counts.assign(Tldi::tile_pixels, 0);
      for (int j = fragments.y0; j < fragments.y1; ++j)
        for (int i = fragments.x0; i < fragments.x1; ++i) {
          internal::Layer_peeler peeler(fragments.begin(i, j), fragments.end(i, j));
          internal::Peeled_layer layer;
          std::uint32_t n = 0;
          while (n < max_layers && peeler.next(layer)) {
            layers.push_back(Tldi_layer{float(0.5 * (layer.near_depth + layer.far_depth)),
                                        float(0.5 * (layer.far_depth - layer.near_depth))});
            ++n;
          }
          counts[std::size_t(j - fragments.y0) * Tldi::tile_size + std::size_t(i - fragments.x0)] = n;
        }
      if (layers.empty()) counts.clear();
    }
  };
  const Progress_callback peeling = internal::sub_progress(callback, 0.4, 1.0);
  if (!(parallel ? internal::chunked_for<CGAL::Parallel_if_available_tag>(tile_count, peel_tiles, peeling, 1)
                 : internal::chunked_for<CGAL::Sequential_tag>(tile_count, peel_tiles, peeling, 1)))
    throw cancelled();

  Tldi tldi;
  tldi.camera_ = camera;
  tldi.points_drawn_ = tiles.points_drawn();
  tldi.tiles_x_ = std::size_t(tiles.tiles_x());
  tldi.tile_slot_.assign(tile_count, Tldi::no_tile);
  std::size_t total = 0, stored = 0;
  for (std::size_t t = 0; t < tile_count; ++t) {
    total += ws.tile_layers[t].size();
    stored += !ws.tile_counts[t].empty();
  }
  if (total > std::size_t(UINT32_MAX)) throw Parameter_error("build_tldi: more than 2^32 layers");
  tldi.layers_.reserve(total);
  tldi.offsets_.reserve(stored * (Tldi::tile_pixels + 1));
  for (std::size_t t = 0; t < tile_count; ++t) {
    const std::vector<std::uint32_t>& counts = ws.tile_counts[t];
    if (counts.empty()) continue;
    tldi.tile_slot_[t] = std::uint32_t(tldi.offsets_.size() / (Tldi::tile_pixels + 1));
    auto offset = std::uint32_t(tldi.layers_.size());
    for (std::uint32_t n : counts) {
      tldi.offsets_.push_back(offset);
      offset += n;
      tldi.max_layers_ = std::max<std::size_t>(tldi.max_layers_, n);
      tldi.covered_pixels_ += n > 0;
    }
    tldi.offsets_.push_back(offset);
    tldi.layers_.insert(tldi.layers_.end(), ws.tile_layers[t].begin(), ws.tile_layers[t].end());
  }
  tldi.peak_build_bytes_ = ws.memory_bytes() + tldi.memory_bytes();
  return tldi;
}

}  // namespace pmorph
