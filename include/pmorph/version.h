// pmorph: library version.
#ifndef PMORPH_VERSION_H
#define PMORPH_VERSION_H

namespace pmorph {
/// The version of the compiled library, e.g. "0.1.0".
const char* version();
}  // namespace pmorph

#endif  // PMORPH_VERSION_H
