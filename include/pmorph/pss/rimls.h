// pmorph: the RiMLS point set surface.
#ifndef PMORPH_PSS_RIMLS_H
#define PMORPH_PSS_RIMLS_H

#include <pmorph/internal/fitted_surface.h>

namespace pmorph {

/// \ingroup PkgPmorphPss
/// \cgalModels `PointSetSurface`
///
/// Robust implicit MLS (Oeztireli, Guennebaud & Gross 2009): Kolluri's implicit refitted with
/// robust weights, exp(-(r_i / (sigma_r h))^2) on the spatial residual r_i = (x - p_i).n_i - f(x) and
/// exp(-(|grad f(x) - n_i| / sigma_n)^2) on the normal residual, h the local kernel support. Sharp features
/// survive because samples across an edge get low weights. value(x) = f(x), gradient(x) its gradient
/// (the derivative of the last refit, holding the robust weights fixed, as in the paper).
///
/// Projections iterate x <- x - value-step x direction, refitting at the moved point (see project()).
class Rimls_surface final : public internal::Fitted_surface<Rimls_surface, Surface_kind::rimls> {
 public:
  /// Throws Input_error on an empty cloud, missing/zero normals or non-finite points, Parameter_error on bad
  /// parameters. `parameters.scale == 0` picks the default support (see mean_spacing.h).
  Rimls_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters);

 private:
  friend class internal::Fitted_surface<Rimls_surface, Surface_kind::rimls>;
  internal::Pss_step fit(const internal::Pss_neighborhood& nb, const Vector3& x) const;
};

extern template class internal::Fitted_surface<Rimls_surface, Surface_kind::rimls>;

}  // namespace pmorph

#endif  // PMORPH_PSS_RIMLS_H
