// pmorph: the morphological projection (Sec. 3.3-3.4): PSE fitting by mean shift, projection onto the
// fitted element, the shifting that selects the dilation or the erosion, and their converged forms.
#ifndef PMORPH_MORPHOLOGY_MORPHOLOGICAL_PROJECTION_H
#define PMORPH_MORPHOLOGY_MORPHOLOGICAL_PROJECTION_H

#include <pmorph/internal/neighbor_search.h>
#include <pmorph/morphology/internal/closest_sample.h>
#include <pmorph/point_cloud.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/structuring_element/structuring_element.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace pmorph {

enum class Morphology_side { dilation, erosion };
std::string to_string(Morphology_side side);

/// How a (converged) morphological projection ended.
enum class Morphological_projection_status {
  converged,      ///< P^inf reached its stationary set: the point is on the dilation / erosion
  not_converged,  ///< the iteration budget ran out (typical where an erosion consumed the shape)
  undefined,      ///< no sample within the mean shift kernel of the seeds
  wrong_side,     ///< converged on the other crust (inside for a dilation, outside for an erosion)
};
std::string to_string(Morphological_projection_status status);

/// One converged candidate c_j* of the mean shift (Eq. 10) and B_{c_j*}(x) at the returned point.
/// Two distinct modes with (nearly) equal values mean the point lies on a crease of the result; the
/// projective medial axis (Sec. 5.1) reads them from here.
struct Morphological_mode {
  Vector3 center = Vector3::Zero();
  Vector3 normal = Vector3::Zero();  ///< surface normal at the centre (outward of the input shape)
  double value = 0;
  std::size_t best_sample = 0;  ///< index (in the input) of the sample of lowest B_p(x) near the mode
};

struct Morphological_projection {
  static constexpr int max_modes = 4;
  Vector3 point = Vector3::Zero();
  Vector3 normal = Vector3::Zero();  ///< unit, outward of the dilated / eroded shape
  Vector3 center = Vector3::Zero();  ///< c*, the global minimiser among the modes (Eq. 11)
  Morphological_projection_status status = Morphological_projection_status::undefined;
  int projections = 0;               ///< number of P_SE (fit + projection) computed
  int number_of_modes = 0;
  std::array<Morphological_mode, max_modes> modes{};
};

/// Parameters of the projection; zero means "derived from the data" as documented.
struct Morphological_projection_parameters {
  /// Mean shift kernel width sigma (Eq. 10). 0: twice the samples' mean nearest-neighbour spacing.
  double bandwidth = 0;
  /// Radius of the coarse Poisson-disk subsample that seeds the mean shift (Sec. 4). 0: scale / 5.
  double coarse_radius = 0;
  /// Mean shift seeds per projection: the closest coarse samples under the element distance, each at
  /// least 2 sigma from the others (the paper uses "usually 2").
  int number_of_seeds = 2;
  int mean_shift_iterations = 24;
  /// Budget of P_SE steps for the converged projection P^inf.
  int max_iterations = 40;
  /// Absolute stopping tolerance of P^inf on the point's displacement. 0: 1e-5 x scale.
  double tolerance = 0;
  /// Project the converged centres onto the point set surface (the constraint I(c) = 0 of Eq. 9; the
  /// mean of the samples lies off a curved surface by about curvature x sigma^2).
  bool snap_to_surface = true;
  /// Euclidean balls only: fit the element exactly instead of by mean shift. For B_c(x) = |x - c| - s the
  /// minimiser of Eq. 9 over the samples is the nearest sample to x at any distance, found by a tree of
  /// boxes and slabs; false runs the paper's mean shift as for every other element (kept for comparison).
  bool closest_sample_ball = true;
  /// Build the set-up's structures (sample order, spacing, closest-sample tree) with TBB tasks: the same
  /// projector either way. sample_morphology sets it from its own `parallel`.
  bool parallel = true;
};

/// \ingroup PkgPmorphMorphology
/// The dilation (or erosion) projection P_D (P_E) of a sampled shape by a structuring element, for any
/// model `Element` of StructuringElement. For an erosion it works with the reflected element B† and the
/// indicator flipped (the erosion is the dilation of the complement by B†, Eq. 14).
///
/// The samples are the surface's samples (Pi-bar = Pi, the paper's choice for dense input); the surface
/// gives the inside/outside indicator near the samples and, when snapping, the projection of the centres.
/// All queries are const and thread safe; `surface` must outlive the projector.
template <typename Element>
class Morphological_projector {
 public:
  Morphological_projector(const Point_set_surface& surface, const Element& element, Morphology_side side,
                          const Morphological_projection_parameters& parameters = {});
  /// Without a point set surface: the indicator comes from the sample normals only, no snapping.
  /// `samples` must outlive the projector.
  Morphological_projector(const Oriented_point_cloud& samples, const Element& element, Morphology_side side,
                          const Morphological_projection_parameters& parameters = {});

  /// One step P_D(x) (or P_E(x)): fit from fresh seeds, shift when on the wrong side, project (one P_SE).
  Morphological_projection project(const Vector3& x) const;
  /// P_D^inf(x) (or P_E^inf): iterated to the stationary set, warm-started from the previous modes, then
  /// checked against a fresh global seed search, polished on the snapped centres and classified.
  Morphological_projection project_converged(const Vector3& x) const;

  /// A point near the result for sample i: p_i + b*(n_i), b* the support point of the element in the
  /// direction of the normal (exact on the convex parts of the input).
  Vector3 offset_seed(std::size_t i) const;

  Morphology_side side() const { return side_; }
  /// The element used: B for a dilation, B† for an erosion.
  const Element& element() const { return element_; }
  double bandwidth() const { return sigma_; }
  double mean_sample_spacing() const { return spacing_; }
  double tolerance() const { return tol_; }
  std::size_t number_of_samples() const { return points_.size(); }
  /// Size of the coarse subsample seeding the mean shift (0 for the ball's exact fit, which needs none).
  std::size_t number_of_coarse_samples() const { return coarse_points_.size(); }

 private:
  struct Fit {
    int n = 0;
    std::array<Morphological_mode, Morphological_projection::max_modes> modes{};
    int best = -1;
  };
  // `sample_grid`: a neighbour grid over `samples` with the automatic cell size (the surface's), or null.
  void init(const Oriented_point_cloud& samples, const internal::Neighbor_search* sample_grid,
            const Morphological_projection_parameters& parameters);
  int global_seeds(const Vector3& x, Vector3* seeds, int max_seeds) const;
  bool mean_shift(const Vector3& x, Vector3 c, Morphological_mode& mode) const;
  void fit(const Vector3& x, const Vector3* seeds, int n_seeds, Fit& fit) const;
  void closest_sample_fit(const Vector3& x, Fit& fit) const;
  std::size_t nearest_sample(const Vector3& x) const;
  bool inside(const Vector3& x, const Morphological_mode& mode) const;
  Vector3 step(const Vector3& x, const Fit& fit) const;
  double coarse_minimum(const Vector3& x, Vector3* argmin) const;
  double unrepresented_minimum(const Vector3& x, const Fit& fit, double threshold, std::size_t& arg,
                               std::size_t* nearest = nullptr) const;
  // `nearest`: x's nearest sample when known, else -1 (then searched).
  bool behind_nearest_sample(const Vector3& x, std::size_t nearest = std::size_t(-1)) const;
  bool behind_rim_sample(const Vector3& x, std::size_t i) const;  // x behind sample i's tangent plane: at a rim?
  void to_original_indices(Morphological_projection& r) const;
  // face_tolerance: support_face()'s tolerance, kept per mode across rounds (see refine_center).
  void refine_center(const Vector3& x, Morphological_mode& mode, bool on_surface, double& face_tolerance) const;
  enum class Free_step { converged, moved, failed, not_convex };
  int support_face(const Vector3& c, const Vector3& n, double tolerance, Vector3* directions,
                   Vector3& face_normal) const;
  Free_step free_step(const Vector3& x, const Vector3* directions, int k, Vector3& c, Vector3& n, double& value) const;
  Vector3 result_normal(const Vector3& x, const Morphological_mode& mode) const;

  Element element_;
  Morphology_side side_;
  double sign_;
  const Point_set_surface* surface_ = nullptr;
  Morphological_projection_parameters params_;
  std::vector<Vector3> points_, normals_;  // in grid order; normals_ flipped for an erosion (the complement's)
  std::vector<std::size_t> original_index_;
  const Oriented_point_cloud* surface_samples_ = nullptr;
  internal::Neighbor_search fine_;
  std::vector<Vector3> coarse_points_;
  internal::Neighbor_search coarse_;
  internal::Closest_sample_search closest_;  // built for the ball's exact fit only
  double sigma_ = 0, inv_sigma2_ = 0, inv_sigma_b2_ = 0, coarse_radius_ = 0, tol_ = 0, gamma_ = 0;
  double spacing_ = 0, support_ = 0, separation_ = 0, margin_ = 0, search_ratio_ = 1;
};

}  // namespace pmorph

#include <pmorph/morphology/internal/morphological_projection_impl.h>

namespace pmorph {
// The library's own models are compiled once in src/lib; other models instantiate from the header.
extern template class Morphological_projector<Ball_element>;
extern template class Morphological_projector<Cube_element>;
extern template class Morphological_projector<Octahedron_element>;
extern template class Morphological_projector<Lp_ball_element>;
extern template class Morphological_projector<Point_sampled_element>;
}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_MORPHOLOGICAL_PROJECTION_H
