// pmorph: samples of the whole dilated / eroded surface at a requested spacing (the engine behind
// pmorph::dilate and pmorph::erode, usable directly with a prebuilt point set surface).
#ifndef PMORPH_MORPHOLOGY_MORPHOLOGY_SAMPLING_H
#define PMORPH_MORPHOLOGY_MORPHOLOGY_SAMPLING_H

#include <pmorph/internal/parallel.h>
#include <pmorph/morphology/morphological_projection.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pmorph {

struct Morphology_sampling_parameters {
  /// Output spacing h: no two output points are closer than h and every point of the result has one
  /// within about h. 0: half the input's mean spacing, at most scale / 2.
  double spacing = 0;
  /// Memory budget: Parameter_error, before any work, when the output is estimated to exceed this many
  /// points (see morphology_output_estimate()). The default bounds a run to a few GB.
  std::size_t max_points = 50'000'000;
  std::uint64_t random_seed = 0;
  bool parallel = true;
  Progress_callback callback;
  Morphological_projection_parameters projection;
};

enum class Morphology_status {
  success,
  empty_result,  ///< nothing remains: an erosion by an element larger than the shape's thickness
  cancelled,     ///< the callback asked to stop (no output)
};
std::string to_string(Morphology_status status);

/// What a dilation or erosion did.
struct Morphology_report {
  Morphology_status status = Morphology_status::success;
  std::string message;
  std::size_t number_of_points = 0;
  double spacing = 0;
  std::size_t number_of_projections = 0;  ///< P_SE computed (one fit + projection each)
  double projection_seconds = 0;          ///< wall time of the projection passes
  /// Where the rest of the wall time went (for profiling an end-to-end run): building the point set
  /// surface (set by dilate() / erode(); 0 from sample_morphology(), which receives it built), the
  /// projector's set-up (sample order, search structures), and the sequential Poisson-disk selection
  /// (thinning the samples, accepting results, proposing the growing rings).
  double surface_seconds = 0, setup_seconds = 0, selection_seconds = 0;
  double projections_per_second = 0;
  std::size_t number_of_candidates = 0;   ///< starting points projected with P^inf
  std::size_t not_converged = 0, wrong_side = 0, undefined = 0;
  int rounds = 0;                         ///< surface-growing rounds after the initial seeds
};

/// The output size sample_morphology() expects, checked against max_points before any projection: the input
/// samples (n of them, mean nearest-neighbour spacing d) cover an area of about n (sqrt(3)/2) d^2, which a
/// packing of spacing h covers with n (d/h)^2 points; a dilation grows the area by at most
/// ((D + 2 r) / D)^2 (D the samples' bounding-box diagonal, r the element's bounding radius). `bytes` is
/// what those points and their search grid take (the lower bound of the run's memory).
struct Morphology_output_estimate {
  double points = 0;
  double bytes = 0;
};
Morphology_output_estimate morphology_output_estimate(const Oriented_point_cloud& samples, double mean_spacing,
                                                      double spacing, Morphology_side side, double element_radius);
/// Parameter_error naming `max_points` (and the estimate in points and GB) when `estimate` exceeds it.
void check_morphology_budget(const Morphology_output_estimate& estimate, double spacing, std::size_t max_points);

/// Samples the dilation (or erosion) of `surface` by `element`: the input samples offset by the element
/// (p + b*(n)) are projected with P^inf and thinned (Poisson disk of radius = spacing, in a fixed order);
/// then the sampled region grows over the parts no offset reaches (around convex edges for a dilation):
/// every accepted point proposes six points on a ring of radius 1.5 spacing in its tangent plane (rotated
/// by a random phase from `random_seed`), those not yet covered are projected and thinned, until no new
/// point is accepted. The result is deterministic for a seed, with any number of threads.
/// `centers`, when given, receives the fitted element centre c* of every output point (the PSE centroids
/// the morphological sampler of Sec. 3.5 measures its 6D distances with).
template <typename Element>
Morphology_report sample_morphology(const Point_set_surface& surface, const Element& element, Morphology_side side,
                                    const Morphology_sampling_parameters& parameters, Oriented_point_cloud& output,
                                    std::vector<Vector3>* centers = nullptr);

/// Run-time element: dispatches once to the compiled loop of its model.
Morphology_report sample_morphology(const Point_set_surface& surface, const Any_structuring_element& element,
                                    Morphology_side side, const Morphology_sampling_parameters& parameters,
                                    Oriented_point_cloud& output, std::vector<Vector3>* centers = nullptr);

}  // namespace pmorph

#include <pmorph/morphology/internal/morphology_sampling_impl.h>

namespace pmorph {
extern template Morphology_report sample_morphology<Ball_element>(const Point_set_surface&, const Ball_element&,
    Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
extern template Morphology_report sample_morphology<Cube_element>(const Point_set_surface&, const Cube_element&,
    Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
extern template Morphology_report sample_morphology<Octahedron_element>(const Point_set_surface&,
    const Octahedron_element&, Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
extern template Morphology_report sample_morphology<Lp_ball_element>(const Point_set_surface&, const Lp_ball_element&,
    Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
extern template Morphology_report sample_morphology<Point_sampled_element>(const Point_set_surface&,
    const Point_sampled_element&, Morphology_side, const Morphology_sampling_parameters&, Oriented_point_cloud&, std::vector<Vector3>*);
}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_MORPHOLOGY_SAMPLING_H
