// pmorph: the APSS point set surface.
#ifndef PMORPH_PSS_APSS_H
#define PMORPH_PSS_APSS_H

#include <pmorph/internal/fitted_surface.h>

namespace pmorph {

/// \ingroup PkgPmorphPss
/// \cgalModels `PointSetSurface`
///
/// Algebraic point set surface (Guennebaud & Gross 2007): at x, the algebraic sphere
/// u0 + u.y + u4 |y|^2 fitted to the positions and normals of the samples in reach (the closed form with
/// derivative constraints). The spherical parameter beta = apss_beta scales u4: 0 gives the mean-normal
/// plane, 1 the full sphere. value(x) is the signed Euclidean distance to the fitted sphere, computed in the
/// stable form 2 u0 / (|u| + sqrt(|u|^2 - 4 u0 u4)) that tends to the plane distance as the curvature
/// vanishes; gradient(x) is the sphere's unit normal direction at x. A degenerate neighbourhood (one
/// sample, collinear samples) falls back to the plane (u4 = 0).
///
/// Projections iterate x <- x - value-step x direction, refitting at the moved point (see project()).
class Apss_surface final : public internal::Fitted_surface<Apss_surface, Surface_kind::apss> {
 public:
  /// Throws Input_error on an empty cloud, missing/zero normals or non-finite points, Parameter_error on bad
  /// parameters. `parameters.scale == 0` picks the default support (see mean_spacing.h).
  Apss_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters);

 private:
  friend class internal::Fitted_surface<Apss_surface, Surface_kind::apss>;
  internal::Pss_step fit(const internal::Pss_neighborhood& nb, const Vector3& x) const;
};

extern template class internal::Fitted_surface<Apss_surface, Surface_kind::apss>;

}  // namespace pmorph

#endif  // PMORPH_PSS_APSS_H
