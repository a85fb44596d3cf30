// Sequences of morphological operators: PSS → dense dilation/erosion with centres → Σ → PSS → ...
#include <pmorph/morphology/morphology_sequence.h>

#include <pmorph/error.h>
#include <pmorph/mean_spacing.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace pmorph {

std::string to_string(Morphology_operation operation) {
  switch (operation) {
    case Morphology_operation::dilation: return "dilate";
    case Morphology_operation::erosion: return "erode";
    case Morphology_operation::closing: return "close";
    case Morphology_operation::opening: return "open";
  }
  return "unknown";
}

Morphology_operation morphology_operation_from_string(const std::string& name, const std::string& parameter) {
  if (name == "dilate" || name == "dilation") return Morphology_operation::dilation;
  if (name == "erode" || name == "erosion") return Morphology_operation::erosion;
  if (name == "close" || name == "closing") return Morphology_operation::closing;
  if (name == "open" || name == "opening") return Morphology_operation::opening;
  throw Parameter_error(parameter + ": unknown operation '" + name + "' (dilate, erode, close, open)");
}

namespace {

struct Elementary_step {
  Morphology_side side;
  const Any_structuring_element* element;
};

std::vector<Elementary_step> expand(const Morphology_sequence& sequence) {
  std::vector<Elementary_step> steps;
  for (const Morphology_step& s : sequence) {
    switch (s.operation) {
      case Morphology_operation::dilation: steps.push_back({Morphology_side::dilation, &s.element}); break;
      case Morphology_operation::erosion: steps.push_back({Morphology_side::erosion, &s.element}); break;
      case Morphology_operation::closing:
        steps.push_back({Morphology_side::dilation, &s.element});
        steps.push_back({Morphology_side::erosion, &s.element});
        break;
      case Morphology_operation::opening:
        steps.push_back({Morphology_side::erosion, &s.element});
        steps.push_back({Morphology_side::dilation, &s.element});
        break;
    }
  }
  return steps;
}

// A distinct, reproducible seed per elementary step (splitmix64 of the user's seed and the step index).
std::uint64_t step_seed(std::uint64_t seed, std::size_t step) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (step + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Morphology_sequence_report apply_morphology_sequence(const Oriented_point_cloud& input,
                                                     const Morphology_sequence& sequence,
                                                     const Morphology_sequence_parameters& parameters,
                                                     Morphological_samples& output) {
  const auto start = std::chrono::steady_clock::now();
  output = Morphological_samples();
  if (sequence.empty()) throw Parameter_error("apply_morphology_sequence: the sequence has no step");
  if (!(parameters.spacing >= 0) || !std::isfinite(parameters.spacing))
    throw Parameter_error("apply_morphology_sequence: spacing must be >= 0 and finite");
  if (!(parameters.dense_oversampling >= 1) || !std::isfinite(parameters.dense_oversampling))
    throw Parameter_error("apply_morphology_sequence: dense_oversampling must be >= 1 and finite");
  const std::vector<Elementary_step> steps = expand(sequence);
  double smallest_scale = std::numeric_limits<double>::infinity();
  for (const Elementary_step& s : steps) smallest_scale = std::min(smallest_scale, scale_of(*s.element));

  Morphology_sequence_report report;
  // Progress: each elementary step gets an equal share, 80 % of it for the dilation/erosion, 20 % for Σ;
  // the point set surfaces (quick next to a step) report the fraction at which they are built.
  bool cancelled = false;
  const double share = 1.0 / double(steps.size());
  auto sub_callback = [&](double begin, double width) -> Progress_callback {
    if (!parameters.callback) return {};
    return [&, begin, width](double t) {
      if (!parameters.callback(std::clamp(begin + width * t, 0.0, 1.0))) cancelled = true;
      return !cancelled;
    };
  };
  auto cancelled_report = [&](const std::string& message) {
    output = Morphological_samples();
    report.status = Morphology_status::cancelled;
    report.message = message;
    report.seconds = seconds_since(start);
    return report;
  };

  Pss_parameters pss;
  pss.scale = parameters.pss_scale;
  pss.callback = sub_callback(0.0, 0.0);
  std::unique_ptr<Point_set_surface> surface;
  try {
    surface = make_point_set_surface(parameters.surface, input, pss);
  } catch (const Operation_cancelled&) {
    return cancelled_report("the point set surface of the input: cancelled");
  }
  // Sec. 3.5: σ_p is fixed once, from the input's support and the element, and inherited by every step.
  report.spacing = parameters.spacing > 0 ? parameters.spacing
                                          : morphological_spacing(surface->support(), smallest_scale);
  // Every step after the first works on the point set surface of the previous result. When the samples are
  // isolated at the scale of the element (4 points 5 apart, a ball of 0.1), their dilations and erosions are
  // separate caps around each sample, not a surface, and the next step's surface and the sequence's result
  // mean nothing: refuse, rather than return a few points around some of the samples. The automatic PSS
  // support is default_pss_scale_factor times the mean spacing; a given one says nothing about it.
  if (steps.size() > 1) {
    const double mean_spacing = parameters.pss_scale > 0 ? estimate_mean_spacing(input)
                                                         : surface->support() / default_pss_scale_factor;
    if (smallest_scale < mean_spacing / 4) {
      std::ostringstream message;
      message << "element scale: " << smallest_scale << " is too small for the input, whose samples are "
              << mean_spacing << " apart (mean distance to their 6 nearest neighbours, more than 4 times the "
              << "scale): the dilations and erosions of isolated samples do not join into a surface for the next "
              << "step to work on; use an element of scale >= " << mean_spacing / 4 << " or a denser cloud";
      throw Parameter_error(message.str());
    }
  }

  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Elementary_step& step = steps[k];
    const bool last = k + 1 == steps.size();
    const bool resample = !last || parameters.resample_result;
    Morphology_step_report step_report;
    step_report.side = step.side;
    step_report.element = name_of(*step.element);
    step_report.scale = scale_of(*step.element);
    step_report.input_points = surface->samples().size();
    step_report.pss_support = surface->support();

    Morphology_sampling_parameters sampling;
    sampling.spacing = report.spacing / parameters.dense_oversampling;
    sampling.max_points = parameters.max_points;
    sampling.random_seed = step_seed(parameters.random_seed, k);
    sampling.parallel = parameters.parallel;
    sampling.projection = parameters.projection;
    sampling.callback = sub_callback(k * share, (resample ? 0.8 : 1.0) * share);
    Morphological_samples dense;
    auto t0 = std::chrono::steady_clock::now();
    step_report.morphology = sample_morphology(*surface, *step.element, step.side, sampling, dense.cloud,
                                               &dense.centroids);
    step_report.morphology_seconds = seconds_since(t0);
    const Morphology_status status = cancelled ? Morphology_status::cancelled : step_report.morphology.status;
    if (status != Morphology_status::success || dense.size() == 0) {
      report.status = status == Morphology_status::success ? Morphology_status::empty_result : status;
      report.message = "step " + std::to_string(k + 1) + " (" + to_string(step.side) + " by " +
                       step_report.element + "): " +
                       (report.status == Morphology_status::cancelled ? std::string("cancelled")
                                                                      : step_report.morphology.message);
      report.steps.push_back(step_report);
      report.seconds = seconds_since(start);
      return report;
    }
    if (!resample) {
      output = std::move(dense);
      report.steps.push_back(step_report);
      break;
    }

    Morphological_sampler_options options;
    options.spacing = report.spacing;
    // Eq. 18: σ_c ≈ s, the scale of the element that produced the centres.
    options.centroid_scale = step_report.scale;
    options.detect_features = parameters.detect_features;
    options.random_seed = sampling.random_seed;
    t0 = std::chrono::steady_clock::now();
    Morphological_samples sigma = internal::morphological_sample(
        dense, options, parameters.parallel, sub_callback(k * share + 0.8 * share, 0.2 * share));
    step_report.sampler_seconds = seconds_since(t0);
    step_report.resampled_points = sigma.size();
    step_report.feature_points = sigma.feature_count;
    report.steps.push_back(step_report);
    if (cancelled || sigma.size() == 0) {
      report.status = cancelled ? Morphology_status::cancelled : Morphology_status::empty_result;
      report.message = "step " + std::to_string(k + 1) + ": " +
                       (cancelled ? std::string("cancelled") : std::string("the sampler kept no point"));
      report.seconds = seconds_since(start);
      return report;
    }
    if (last) {
      output = std::move(sigma);
      break;
    }
    // The next operator works on the surface of Σ(Π), with its own automatic support.
    Pss_parameters next;
    next.callback = sub_callback((k + 1) * share, 0.0);
    try {
      surface = make_point_set_surface(parameters.surface, sigma.cloud, next);
    } catch (const Operation_cancelled&) {
      return cancelled_report("step " + std::to_string(k + 2) + ": the point set surface of step " +
                              std::to_string(k + 1) + "'s result: cancelled");
    }
  }
  report.seconds = seconds_since(start);
  return report;
}

}  // namespace pmorph
