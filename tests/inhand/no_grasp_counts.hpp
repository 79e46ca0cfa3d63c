#pragma once
// The no-grasp sentence's counts (GraspSearchCounts::summary), one group per count in the order
// of the search's criteria: placements, touching, clear of the palm, on the pads, the pad
// half-angle, within the servo margin, balanced. The nearest placement's pad angle, stated when
// none is on the pads, is matched but not captured.
#include <regex>

namespace foldhand::testing {

inline const std::regex& no_grasp_counts() {
  static const std::regex r(
      "([0-9]+) candidate placements, ([0-9]+) touch the sphere with all three pads, ([0-9]+) "
      "clear the palm, ([0-9]+) touch within ([0-9]+) deg of the pad normals(?: \\(the nearest "
      "has the [^']+'s contact [0-9.]+ deg off its pad normal\\))?, ([0-9]+) leave the thumb "
      "servo its margin, ([0-9]+) are balanced within the friction cones");
  return r;
}

}  // namespace foldhand::testing
