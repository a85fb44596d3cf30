// pmorph internal: the progress callback of one stage of a longer operation.
#ifndef PMORPH_INTERNAL_SUB_PROGRESS_H
#define PMORPH_INTERNAL_SUB_PROGRESS_H

#include <pmorph/internal/parallel.h>

namespace pmorph::internal {

/// The callback of a stage covering [begin, end] of a whole operation's progress: its fractions mapped
/// there. Empty when `callback` is; refers to `callback`, which must outlive it.
inline Progress_callback sub_progress(const Progress_callback& callback, double begin, double end) {
  if (!callback) return {};
  return [&callback, begin, end](double f) { return callback(begin + f * (end - begin)); };
}

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_SUB_PROGRESS_H
