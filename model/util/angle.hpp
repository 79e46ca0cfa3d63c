#pragma once
// The angle-conversion constants, each spelled one way: degrees × kDeg = radians, radians ×
// kRadToDeg = degrees. Files may hold degrees when the key says so (`_deg`); the model works in
// radians. (Both are kept, not `x / kDeg`, because printed degrees are compared byte for byte and
// x · (180/π) and x / (π/180) can differ in the last bit.)
#include <numbers>

namespace foldhand::model::inline util {

inline constexpr double kDeg = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

}  // namespace foldhand::model::inline util

// The stages above the model (calibration, optimisation, firmware, studies, CLI) convert angles
// with the same two constants, spelled bare.
namespace foldhand {
using model::util::kDeg;
using model::util::kRadToDeg;
}  // namespace foldhand
