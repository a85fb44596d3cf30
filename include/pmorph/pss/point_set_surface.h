// pmorph: the PointSetSurface concept's common interface (see doc/concepts/PointSetSurface.md).
#ifndef PMORPH_PSS_POINT_SET_SURFACE_H
#define PMORPH_PSS_POINT_SET_SURFACE_H

#include <pmorph/point_cloud.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pmorph {

/// How a projection onto a surface ended.
enum class Projection_status {
  converged,      ///< reached the stationary set within the tolerance
  too_far,        ///< no sample within the kernel support: the surface is undefined there
  not_converged,  ///< the iteration budget ran out (the last iterate is returned)
  unstable,       ///< a later fit degenerated (no sample left in reach, normals cancelling out): Ponca's UNSTABLE
};

/// Result of projecting one point.
struct Surface_projection {
  Vector3 point = Vector3::Zero();
  Vector3 normal = Vector3::Zero();  ///< unit, outward
  Projection_status status = Projection_status::too_far;
  int iterations = 0;
};

/// The four point set surface models of the paper's Sec. 2.1.
enum class Surface_kind { spss, apss, rimls, imls };
/// "spss", "apss", "rimls", "imls".
std::string to_string(Surface_kind kind);
/// Parses a model name; throws Parameter_error naming `parameter` otherwise.
Surface_kind surface_kind_from_string(const std::string& name, const std::string& parameter = "surface");

/// Parameters shared by every model.
struct Pss_parameters {
  /// Kernel support sigma (absolute length): the kernel (1 - d^2/sigma^2)^4 vanishes beyond sigma.
  /// When `per_point_radii` is set it is a factor instead: the support of sample i is scale x distance to its
  /// k-th neighbour (k = radius_neighbors). 0 picks the default: default_pss_scale(points) (about 30 samples
  /// in reach), or default_pss_radius_factor with per-point radii (see pmorph/mean_spacing.h).
  double scale = 0;
  bool per_point_radii = false;
  int radius_neighbors = 16;  ///< k for the per-point radii
  int max_iterations = 16;    ///< projection iterations
  /// Stop when a step is below tolerance x local kernel support (the global scale, or the weighted mean of
  /// the radii of the samples in reach): it scales with the local spacing.
  double tolerance = 1e-7;
  double apss_beta = 1.0;     ///< APSS spherical parameter: 0 plane-like, 1 full sphere
  double rimls_sigma_n = 0.8; ///< RiMLS normal residual
  double rimls_sigma_r = 0.0; ///< RiMLS spatial residual, relative to the local support (0: 0.5)
  /// Progress of the construction (the grid, the default scale's neighbour search or the per-point radii);
  /// returning false stops it within a few ms with Operation_cancelled. Not kept: parameters() of a built
  /// surface has none.
  std::function<bool(double)> callback;
};

/// Common interface of the PointSetSurface models (SPSS, APSS, RiMLS, IMLS). Every query is const and safe
/// to call from several threads at once. Fits are made in a frame centred on the query, in double precision,
/// so a cloud translated by 1e6 answers like at the origin.
namespace internal {
class Neighbor_search;
}

class Point_set_surface {
 public:
  virtual ~Point_set_surface() = default;
  /// Signed implicit value: negative inside, positive outside, 0 on the surface (a distance near it).
  /// Where no sample is in reach it continues as the signed distance to the nearest sample's tangent plane,
  /// so the sign stays meaningful far from the samples.
  virtual double value(const Vector3& x) const = 0;
  /// Gradient of value() at x (outward). SPSS/APSS: the unit normal of the primitive fitted at x (as Ponca
  /// and MeshLab return); IMLS/RiMLS: the gradient of the implicit.
  virtual Vector3 gradient(const Vector3& x) const = 0;
  /// Iterated projection onto the stationary set: x <- x - d(x) g(x), refitting at the moved point, until
  /// |d| <= tolerance x local support (converged), or max_iterations (not_converged); too_far when no
  /// sample is within reach of x, unstable when a fit along the way degenerated.
  virtual Surface_projection project(const Vector3& x) const = 0;
  /// value(x) < 0 (far from the samples: behind the nearest sample's tangent plane).
  virtual bool is_inside(const Vector3& x) const = 0;
  /// True when at least one sample lies within the kernel support of x.
  virtual bool is_defined_at(const Vector3& x) const = 0;
  /// The samples the surface is built on.
  virtual const Oriented_point_cloud& samples() const = 0;
  virtual Surface_kind kind() const = 0;
  /// The kernel support actually used at the samples (global scale, or the mean of per-point radii).
  virtual double support() const = 0;
  /// The parameters actually used (defaults resolved: scale > 0).
  virtual const Pss_parameters& parameters() const = 0;
  /// The neighbour grid the surface built over samples() with its automatic cell size, if any: the
  /// morphological projector copies it instead of laying out the same grid again.
  virtual const internal::Neighbor_search* sample_grid() const { return nullptr; }
};

/// Builds a model of the given kind on `cloud` (which needs normals; they are normalised). Throws
/// Input_error on an empty cloud, missing or zero normals, non-finite points; Parameter_error on a negative
/// scale or other out-of-range parameter; Operation_cancelled when `parameters.callback` stops it. The
/// models are declared in pmorph/pss/{spss,apss,rimls,imls}.h.
std::unique_ptr<Point_set_surface> make_point_set_surface(Surface_kind kind, Oriented_point_cloud cloud,
                                                          const Pss_parameters& parameters);

}  // namespace pmorph

#endif  // PMORPH_PSS_POINT_SET_SURFACE_H
