// pmorph internal: what the four point set surface models share, written once around each model's fit.
#ifndef PMORPH_INTERNAL_FITTED_SURFACE_H
#define PMORPH_INTERNAL_FITTED_SURFACE_H

#include <pmorph/internal/pss_samples.h>
#include <pmorph/pss/point_set_surface.h>

#include <utility>

namespace pmorph::internal {

/// A model only defines `Pss_step fit(const Pss_neighborhood& nb, const Vector3& x) const` (the primitive
/// fitted at x to the samples of nb, which holds every sample in reach of x); value, gradient
/// and the iterated projection follow from it the same way for every model. CRTP rather than a virtual fit,
/// so the projection loop calls the model's fit directly. Each model's translation unit instantiates it
/// explicitly (its header declares the instantiation extern), keeping the loops compiled once.
template <typename Model, Surface_kind Kind>
class Fitted_surface : public Point_set_surface {
 public:
  double value(const Vector3& x) const override { return evaluate(samples_, x, fitter()).value; }
  Vector3 gradient(const Vector3& x) const override { return evaluate(samples_, x, fitter()).gradient; }
  Surface_projection project(const Vector3& x) const override { return iterate_projection(samples_, x, fitter()); }
  bool is_inside(const Vector3& x) const override { return value(x) < 0; }
  bool is_defined_at(const Vector3& x) const override { return samples_.is_defined_at(x); }
  const Oriented_point_cloud& samples() const override { return samples_.cloud(); }
  Surface_kind kind() const override { return Kind; }
  double support() const override { return samples_.support(); }
  /// The parameters actually used (defaults resolved).
  const Pss_parameters& parameters() const override { return samples_.parameters(); }
  const Neighbor_search* sample_grid() const override { return &samples_.grid(); }

 protected:
  Fitted_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
      : samples_(std::move(cloud), parameters) {}

  Pss_samples samples_;

 private:
  auto fitter() const {
    return [this](const Pss_neighborhood& nb, const Vector3& y) { return static_cast<const Model&>(*this).fit(nb, y); };
  }
};

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_FITTED_SURFACE_H
