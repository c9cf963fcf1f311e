#include "study/version.h"

namespace hush {

std::string VersionText() { return std::string("hush ") + HUSH_VERSION + " (" + HUSH_COMMIT + ")"; }

}  // namespace hush
