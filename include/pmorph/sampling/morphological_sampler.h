// pmorph: the morphological sampler Σ of Point Morphology (Calderon & Boubekeur 2014, Sec. 3.5).
//
// Σ turns a dense sampling Π_2D of a dilation or an erosion (positions, normals and, per sample, the fitted
// element centre c*(p)) into a sampling fit for the next operator of a sequence:
//   Σ(Π) = Π_1D* ∪ Π_2D*,
// Π_1D* a Poisson-disk sampling of the sharp feature lines (and corners) detected with quadric error
// metrics, Π_2D* a blue-noise sampling of the rest whose distances are measured in 6D, positions scaled by
// σ_p (Eq. 17) and element centres scaled by σ_c (Eq. 18), so that two sides of a thin sheet, close in
// space but fitted by different element positions, are sampled independently.
#ifndef PMORPH_SAMPLING_MORPHOLOGICAL_SAMPLER_H
#define PMORPH_SAMPLING_MORPHOLOGICAL_SAMPLER_H

#include <pmorph/internal/parallel.h>
#include <pmorph/named_parameters.h>
#include <pmorph/point_cloud.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/tags.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

PMORPH_ADD_NAMED_PARAMETER(centroid_scale_t, centroid_scale)
PMORPH_ADD_NAMED_PARAMETER(feature_threshold_t, feature_threshold)
PMORPH_ADD_NAMED_PARAMETER(feature_radius_t, feature_radius)
PMORPH_ADD_NAMED_PARAMETER(detect_features_t, detect_features)

namespace pmorph {

/// \ingroup PkgPmorphRef
/// A sampling of a morphological surface: oriented points and, per point, the centre c*(p) of the fitted
/// structuring element (the PSE centroid of Sec. 3.3). This is both what a dilation/erosion produces and
/// what the sampler returns, so the output of one step feeds the next.
///
/// In a sampler's output the samples are ordered: first `corner_count` corners, then the other
/// `feature_count - corner_count` feature-line samples (together Π_1D*), then Π_2D*. Both counts are 0 for
/// a sampling that did not come out of the sampler.
struct Morphological_samples {
  Oriented_point_cloud cloud;
  std::vector<Vector3> centroids;
  std::size_t feature_count = 0;
  std::size_t corner_count = 0;

  std::size_t size() const { return cloud.size(); }
};

/// The spacing σ_p = min(σ, l) / 2 of Sec. 3.5: σ the PSS support of the input surface, l the minimum local
/// feature size of the structuring element (its radius for a ball, its half side for a cube). Every later
/// step of a sequence keeps that spacing. Throws Parameter_error unless both are positive and finite.
double morphological_spacing(double pss_support, double element_min_feature_size);

/// Options of the sampler, in the units of the input (what the named parameters below fill in).
struct Morphological_sampler_options {
  double spacing = 0;               ///< σ_p: target spacing, the Poisson-disk radius in 6D units
  double centroid_scale = 0;        ///< σ_c of Eq. 18; 0 means 2 σ_p (= s when σ_p = s / 2, the usual case)
  double feature_threshold = 1e3;   ///< singular-value ratio above which a QEM neighbourhood is a line
  double feature_radius = 0;        ///< radius of the QEM vicinity; 0 means 2.5 σ_p
  bool detect_features = true;      ///< false: Π_1D* is empty and Σ is the morpho-adaptive blue noise only
  std::uint64_t random_seed = 0;
};

namespace internal {
Morphological_samples morphological_sample(const Morphological_samples& dense,
                                           const Morphological_sampler_options& options, bool parallel,
                                           const Progress_callback& callback);
}  // namespace internal

/// \ingroup PkgPmorphRef
/// The morphological sampler Σ (Sec. 3.5): returns Π_1D* ∪ Π_2D*, a subset of the dense sampling `dense`
/// except for the feature samples, which are projected onto their feature lines (or corners).
///
/// `spacing` is σ_p (see morphological_spacing()). Named parameters:
///  - `pmorph::parameters::centroid_scale(σ_c)` (default 2 σ_p), Eq. 18;
///  - `pmorph::parameters::feature_threshold(r)` (default 10^3), the singular-value ratio of feature lines;
///  - `pmorph::parameters::feature_radius(ρ)` (default 2.5 σ_p), the QEM vicinity;
///  - `pmorph::parameters::detect_features(bool)` (default true);
///  - `CGAL::parameters::random_seed(seed)` (default 0): the output is a function of input and seed only,
///    bit-identical with any number of threads;
///  - `CGAL::parameters::callback(f)`: progress in [0, 1], return false to stop (then the result is empty).
///
/// Throws Input_error if `dense` has no normals, centroids of another size, or non-finite coordinates, and
/// Parameter_error for a spacing or scale that is not positive and finite.
template <typename ConcurrencyTag = CGAL::Sequential_tag,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Morphological_samples morphological_sample(const Morphological_samples& dense, double spacing,
                                           const NamedParameters& np = CGAL::parameters::default_values()) {
#ifndef CGAL_LINKED_WITH_TBB
  static_assert(!std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value,
                "Parallel_tag is enabled but TBB is unavailable.");
#endif
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  Morphological_sampler_options options;
  options.spacing = spacing;
  options.centroid_scale = choose_parameter(get_parameter(np, internal_np::centroid_scale_t{}), 0.0);
  options.feature_threshold = choose_parameter(get_parameter(np, internal_np::feature_threshold_t{}), 1e3);
  options.feature_radius = choose_parameter(get_parameter(np, internal_np::feature_radius_t{}), 0.0);
  options.detect_features = choose_parameter(get_parameter(np, internal_np::detect_features_t{}), true);
  options.random_seed = static_cast<std::uint64_t>(
      choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u));
  const Progress_callback callback =
      choose_parameter(get_parameter(np, CGAL::internal_np::callback), Progress_callback());
  return internal::morphological_sample(dense, options,
                                        std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value,
                                        callback);
}

}  // namespace pmorph

#endif  // PMORPH_SAMPLING_MORPHOLOGICAL_SAMPLER_H
