#pragma once
// The built-in hand's compliant workspace with every sample kept (WorkspaceOptions::keep_points):
// the blocks exactly as the workspace drew them, for the tests of what it does with them.
#include <cstdint>

#include "model/hand/default_hand.hpp"
#include "model/workspace/reachable_workspace.hpp"

namespace foldhand::testing {

inline model::WorkspaceResult compliant_workspace_with_samples(uint64_t samples) {
  model::WorkspaceOptions o;
  o.state = model::HandState::kCompliant;
  o.samples = samples;
  o.keep_points = true;
  return model::reachable_workspace(model::default_hand(), o);
}

}  // namespace foldhand::testing
