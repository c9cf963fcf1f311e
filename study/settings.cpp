#include "study/settings.h"

#include "abstraction/calibration_cache.h"

namespace hush {

GridAbstraction BuildStudyAbstraction(const WorldSpec& world, const StageProgress& progress) {
  GridAbstractionOptions options;
  options.calibration_cache = DefaultCalibrationCache().value_or(std::filesystem::path());
  options.progress = progress;
  return BuildGridAbstraction(world, options);
}

}  // namespace hush
