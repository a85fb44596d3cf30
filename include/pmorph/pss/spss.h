// pmorph: the SPSS point set surface.
#ifndef PMORPH_PSS_SPSS_H
#define PMORPH_PSS_SPSS_H

#include <pmorph/internal/fitted_surface.h>

namespace pmorph {

/// \ingroup PkgPmorphPss
/// \cgalModels `PointSetSurface`
///
/// Simple point set surface (Adamson & Alexa 2004): at x, the plane through the kernel-weighted
/// centroid of the samples with their weighted mean normal. value(x) is the signed distance to that plane,
/// gradient(x) its unit normal.
///
/// Projections iterate x <- x - value-step x direction, refitting at the moved point (see project()).
class Spss_surface final : public internal::Fitted_surface<Spss_surface, Surface_kind::spss> {
 public:
  /// Throws Input_error on an empty cloud, missing/zero normals or non-finite points, Parameter_error on bad
  /// parameters. `parameters.scale == 0` picks the default support (see mean_spacing.h).
  Spss_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters);

 private:
  friend class internal::Fitted_surface<Spss_surface, Surface_kind::spss>;
  internal::Pss_step fit(const internal::Pss_neighborhood& nb, const Vector3& x) const;
};

extern template class internal::Fitted_surface<Spss_surface, Surface_kind::spss>;

}  // namespace pmorph

#endif  // PMORPH_PSS_SPSS_H
