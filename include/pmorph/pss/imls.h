// pmorph: the IMLS point set surface.
#ifndef PMORPH_PSS_IMLS_H
#define PMORPH_PSS_IMLS_H

#include <pmorph/internal/fitted_surface.h>

namespace pmorph {

/// \ingroup PkgPmorphPss
/// \cgalModels `PointSetSurface`
///
/// Implicit MLS (Kolluri 2008): f(x) = sum_i w_i(x) (x - p_i).n_i / sum_i w_i(x), with pmorph's
/// compact kernel instead of Kolluri's Gaussian (same shape, finite support). value(x) = f(x),
/// gradient(x) its exact gradient. It is RiMLS without the robust refitting.
///
/// Projections iterate x <- x - value-step x direction, refitting at the moved point (see project()).
class Imls_surface final : public internal::Fitted_surface<Imls_surface, Surface_kind::imls> {
 public:
  /// Throws Input_error on an empty cloud, missing/zero normals or non-finite points, Parameter_error on bad
  /// parameters. `parameters.scale == 0` picks the default support (see mean_spacing.h).
  Imls_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters);

 private:
  friend class internal::Fitted_surface<Imls_surface, Surface_kind::imls>;
  internal::Pss_step fit(const internal::Pss_neighborhood& nb, const Vector3& x) const;
};

extern template class internal::Fitted_surface<Imls_surface, Surface_kind::imls>;

}  // namespace pmorph

#endif  // PMORPH_PSS_IMLS_H
