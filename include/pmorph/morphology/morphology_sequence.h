// pmorph: sequences of morphological operators (Point Morphology, Sec. 3.6): closing C = E∘Σ∘D, opening
// O = D∘Σ∘E and any chain of dilations, erosions, closings and openings, each with its own element, with the
// morphological sampler Σ between consecutive steps and one spacing σ_p for the whole sequence.
#ifndef PMORPH_MORPHOLOGY_MORPHOLOGY_SEQUENCE_H
#define PMORPH_MORPHOLOGY_MORPHOLOGY_SEQUENCE_H

#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/pss/point_set_surface.h>
#include <pmorph/sampling/morphological_sampler.h>
#include <pmorph/structuring_element/structuring_element.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pmorph {

/// \ingroup PkgPmorphMorphology
enum class Morphology_operation { dilation, erosion, closing, opening };
/// "dilate", "erode", "close", "open".
std::string to_string(Morphology_operation operation);
/// Parses "dilate"/"dilation", "erode"/"erosion", "close"/"closing", "open"/"opening"; throws
/// Parameter_error naming `parameter` otherwise.
Morphology_operation morphology_operation_from_string(const std::string& name,
                                                      const std::string& parameter = "operation");

/// One operator of a sequence and its element.
struct Morphology_step {
  Morphology_operation operation = Morphology_operation::dilation;
  Any_structuring_element element = Ball_element(1.0);
};

/// A list of steps, applied in order (a closing or an opening counts as its two elementary steps).
using Morphology_sequence = std::vector<Morphology_step>;

/// The knobs of apply_morphology_sequence(), in the units of the input.
struct Morphology_sequence_parameters {
  /// σ_p, the spacing of Σ's output, kept by every step. 0: min(σ, l) / 2 (Sec. 3.5), σ the PSS support of
  /// the input, l the smallest element scale of the sequence (the radius of a ball, the half side of a
  /// cube, scale_of() in general: pmorph's elements have no finer feature than their scale).
  double spacing = 0;
  /// Each elementary step samples its result this many times finer than σ_p (the dense Π_2D that Σ thins;
  /// the sampler wants several candidates per σ_p² to choose from).
  double dense_oversampling = 3;
  /// Memory budget of every step's dense sampling (Morphology_sampling_parameters::max_points).
  std::size_t max_points = 50'000'000;
  /// Also pass the last step's result through Σ (then the output has feature_count > 0 where there are
  /// creases); false: the output is the last step's dense sampling.
  bool resample_result = false;
  Surface_kind surface = Surface_kind::apss;  ///< the PSS built on the input and on every intermediate Σ(Π)
  double pss_scale = 0;                       ///< PSS support of the input; 0: automatic (default_pss_scale)
  Morphological_projection_parameters projection;
  bool detect_features = true;  ///< Σ's sharp-feature lines Π_1D* (false: blue noise only)
  std::uint64_t random_seed = 0;
  bool parallel = true;
  Progress_callback callback;  ///< fraction of the whole sequence; returning false cancels
};

/// What one elementary step did.
struct Morphology_step_report {
  Morphology_side side = Morphology_side::dilation;
  std::string element;            ///< name_of(element)
  double scale = 0;               ///< scale_of(element)
  std::size_t input_points = 0;   ///< samples of the PSS this step was built on
  double pss_support = 0;
  Morphology_report morphology;   ///< the dense sampling of this step (sample_morphology)
  std::size_t resampled_points = 0;  ///< |Σ(Π)| passed on (0 for the last step unless resample_result)
  std::size_t feature_points = 0;    ///< |Π_1D*| among them
  double morphology_seconds = 0, sampler_seconds = 0;
};

struct Morphology_sequence_report {
  Morphology_status status = Morphology_status::success;
  std::string message;
  double spacing = 0;  ///< σ_p used
  std::vector<Morphology_step_report> steps;
  double seconds = 0;
};

/// Applies `sequence` to the oriented cloud `input`: closings and openings are expanded into their two
/// elementary steps; each elementary step builds a PSS on its input, samples its dilation or erosion
/// densely (spacing σ_p / dense_oversampling) with the fitted element centres, and, unless it is the last,
/// hands Σ of that sampling (spacing σ_p) to the next step. `output` receives the last step's sampling
/// and its centres (Σ's output when resample_result). Deterministic for a seed, whatever the thread count.
/// Status empty_result when a step leaves nothing (an erosion larger than the shape's thickness), cancelled
/// when the callback stopped it; the output is then empty.
/// Throws Input_error (no normals, empty input) and Parameter_error (empty sequence, bad spacing or scale).
Morphology_sequence_report apply_morphology_sequence(const Oriented_point_cloud& input,
                                                     const Morphology_sequence& sequence,
                                                     const Morphology_sequence_parameters& parameters,
                                                     Morphological_samples& output);

}  // namespace pmorph

#endif  // PMORPH_MORPHOLOGY_MORPHOLOGY_SEQUENCE_H
