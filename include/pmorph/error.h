// pmorph: the exception types the library throws for bad input and bad parameters.
#ifndef PMORPH_ERROR_H
#define PMORPH_ERROR_H

#include <stdexcept>
#include <string>

namespace pmorph {

/// Thrown when input data cannot be used: unreadable or malformed files, NaN coordinates, empty clouds...
/// The message names the file and the line or element where that is known. The CLI maps it to exit status 1.
class Input_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown when a parameter is out of its domain (negative size, p < 1, memory budget exceeded...).
/// The message names the parameter. The CLI maps it to exit status 1 as well (bad input, not bad usage).
class Parameter_error : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Thrown by the long operations that hand back data rather than a report (read_point_cloud/set(), normal
/// estimation, sample_triangle_soup(), a point set surface, estimate_mean_spacing() with a callback,
/// build_tldi(), collide() and its variants, render_points(), knn_splat_radii()) when their `callback` said
/// false: their cancelled status. Nothing is returned or written. Operations with a report (sample_morphology(),
/// the sequences, dilate() ... open(), project_points()) report `cancelled` (or return false) instead, also
/// when the cancellation came during their own point set surface construction. The CLI maps it to exit
/// status 130.
class Operation_cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pmorph

#endif  // PMORPH_ERROR_H
