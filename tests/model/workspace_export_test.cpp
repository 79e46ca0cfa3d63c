// The PLY export thinned to a point budget keeps the workspace it thins
// (model/workspace/workspace_export.cpp: stride_for).
#include <gtest/gtest.h>

#include <sstream>

#include "model/geometry/convex_hull_3d.hpp"
#include "model/hand/default_hand.hpp"
#include "model/workspace/reachable_workspace.hpp"
#include "model/workspace/workspace_export.hpp"
#include "tests/support/workspace_samples.hpp"

using namespace foldhand::model;

// The samples are Sobol' points in index order, and every 2^k-th of them lies in one 2^−k slice
// of the first joint's range: thinned with the stride of 4 that a budget of a quarter asks for,
// the exported cloud spanned a quarter of that joint (a fraction of each finger's hull). An odd
// stride thins without slicing: every finger's exported points span ≥ 90 % of its hull volume.
TEST(WorkspaceExport, ThinnedPlyKeepsEachFingersExtent) {
  const WorkspaceResult r = foldhand::testing::compliant_workspace_with_samples(1 << 15);
  const WorkspaceOptions& o = r.options;
  std::istringstream ply(workspace_to_ply(r, o.samples / 4));
  std::string line;
  while (std::getline(ply, line) && line != "end_header") {
  }
  std::vector<std::vector<Eigen::Vector3d>> per(r.fingers.size());
  double x, y, z;
  int red, green, blue;
  size_t finger;
  while (ply >> x >> y >> z >> red >> green >> blue >> finger) {
    ASSERT_GE(finger, 1u);
    ASSERT_LE(finger, per.size());
    per[finger - 1].emplace_back(x, y, z);
  }
  for (size_t i = 0; i < r.fingers.size(); ++i) {
    EXPECT_LE(per[i].size(), o.samples / 4) << r.fingers[i].name;
    const double full = r.fingers[i].volume.hull_m3;
    if (full > 0) {
      EXPECT_GT(convex_hull_3d(per[i]).volume_m3, 0.9 * full) << r.fingers[i].name;
    }
  }
}
