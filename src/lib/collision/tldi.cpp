#include "layer_peeling.h"

#include <pmorph/collision/tldi.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/render/splat_radii.h>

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
}

void Splat_cloud::set_transform(const std::array<double, 16>& m) {
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
    throw Parameter_error("transform: the last row must be 0 0 0 1 (affine transforms only)");
  std::copy(m.begin(), m.begin() + 12, transform.begin());
}

void estimate_radii(Splat_cloud& cloud, unsigned int k, double scale, double splat_scale, bool parallel) {
  cloud.radii = knn_splat_radii(cloud.points, k, scale, parallel);
  if (splat_scale != 1.0)
    for (double& r : cloud.radii) r *= splat_scale;
}

Tldi build_tldi(const Splat_cloud& cloud, const Camera& camera, std::size_t max_layers, bool parallel) {
  const Camera_view view(camera);
  cloud.validate("build_tldi");
  internal::Splat_source source;
  source.points = &cloud.points;
  source.radii = cloud.radii.empty() ? nullptr : &cloud.radii;
  source.radius = cloud.radius;
  source.transform = cloud.transform.data();
  const internal::Fragment_buffer fragments = internal::rasterize_splats(view, {source}, parallel);

  // Rows are peeled in parallel into their own buffers, then concatenated in row order (deterministic).
  const int w = camera.width, h = camera.height;
  std::vector<std::vector<Tldi_layer>> rows(h);
  std::vector<std::vector<std::uint32_t>> counts(h);
  auto peel_rows = [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j) {
      counts[j].assign(w, 0);
      for (int i = 0; i < w; ++i) {
        const std::size_t p = j * w + i;
        internal::Layer_peeler peeler(fragments.begin(p), fragments.end(p));
        internal::Peeled_layer layer;
        std::uint32_t n = 0;
        while (n < max_layers && peeler.next(layer)) {
          rows[j].push_back(Tldi_layer{float(0.5 * (layer.near_depth + layer.far_depth)),
                                       float(0.5 * (layer.far_depth - layer.near_depth))});
          ++n;
        }
        counts[j][i] = n;
      }
    }
  };
  if (parallel)
    internal::chunked_for<CGAL::Parallel_if_available_tag>(h, peel_rows, {}, 4);
  else
    internal::chunked_for<CGAL::Sequential_tag>(h, peel_rows, {}, 4);

  Tldi tldi;
  tldi.camera_ = camera;
  tldi.points_drawn_ = fragments.points_drawn;
  tldi.offsets_.resize(std::size_t(w) * h + 1, 0);
  std::size_t total = 0;
  for (int j = 0; j < h; ++j) total += rows[j].size();
  if (total > std::size_t(UINT32_MAX)) throw Parameter_error("build_tldi: more than 2^32 layers");
  tldi.layers_.reserve(total);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t p = std::size_t(j) * w + i;
      tldi.offsets_[p + 1] = tldi.offsets_[p] + counts[j][i];
      tldi.max_layers_ = std::max<std::size_t>(tldi.max_layers_, counts[j][i]);
    }
    tldi.layers_.insert(tldi.layers_.end(), rows[j].begin(), rows[j].end());
  }
  tldi.peak_build_bytes_ = fragments.memory_bytes() + 2 * tldi.memory_bytes();
  return tldi;
}

}  // namespace pmorph
