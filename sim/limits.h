// The limits of hush's numeric settings, in world files, sweep files and on
// the command line alike (README "World files"), and of the input files
// themselves (size, YAML nesting). One table, so that a value the command line
// accepts is one a world file accepts too.
#pragma once

#include <cstddef>

#include "sim/link_model.h"

namespace hush {

// Integer settings take exact integers only.
namespace limits {
inline constexpr int kAgents = 8;                      // robots in a world
inline constexpr long long kEpisodes = 1'000'000'000;  // evaluation.episodes, --episodes
inline constexpr int kMaxSteps = 1'000'000;            // evaluation.max_steps
inline constexpr int kIterations = 1'000'000;          // synthesis.iterations, --iterations
inline constexpr int kStarts = 1000;                   // synthesis.starts, --starts
inline constexpr int kThreads = 1024;                  // --threads
inline constexpr int kQValues = 1000;                  // entries of evaluation.q, --betas
inline constexpr double kMinWeight = 1e-6;             // every objective weight and beta
inline constexpr double kMaxWeight = 1e6;
inline constexpr double kMaxLength = 1e9;                  // max_length caps (>= 1)
inline constexpr std::size_t kFileBytes = 1 << 20;         // size of an input file
inline constexpr int kNesting = 32;                        // YAML nesting depth
inline constexpr double kCoordinate = 1e5;                 // m, |x| and |y| of every point (100 km)
static_assert(kMaxLineOfSightRange == 2.0 * kCoordinate);  // communication.range, --comm los:R
inline constexpr int kTerrainItems = 1024;                 // items of terrain:
inline constexpr int kPolygonVertices = 256;               // vertices of one terrain polygon
inline constexpr int kCells = 10'000;                      // abstraction rows and columns, each
// Cells of an abstraction grid, rows x cols: checked when the world file is
// read, before any grid is built (a 10,000 x 10,000 grid takes seconds to
// classify and more memory than its game could ever be given).
inline constexpr long long kGridCells = 1'000'000;
inline constexpr double kRate = 10'000.0;               // Hz, physics.rate
inline constexpr double kEpoch = 3600.0;                // s, physics.epoch
inline constexpr int kCalibrationSamples = 10'000'000;  // abstraction.calibrate.samples
}  // namespace limits

}  // namespace hush
