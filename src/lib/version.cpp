#include <pmorph/version.h>

namespace pmorph {
const char* version() { return PMORPH_VERSION_STRING; }
}  // namespace pmorph
