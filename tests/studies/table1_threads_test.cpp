// Table I's cells run side by side when there are more cells than threads (studies/table1): the
// table must not depend on that. Checked against the one-thread table, cell by cell, on the
// built-in hand and on a variant the suite builds (three phalanges a finger), and a failing cell's
// error must still reach the caller from a worker thread.
#include <gtest/gtest.h>

#include <stdexcept>

#include "model/hand/default_hand.hpp"
#include "studies/table1/table1.hpp"
#include "tests/support/variant_hands.hpp"

namespace {

using foldhand::studies::compute_table1;
using foldhand::studies::table1_json;
using foldhand::studies::Table1Options;

Table1Options options(int threads) {
  Table1Options o;
  o.grasp.samples = 1 << 13;
  o.grasp.threads = threads;
  return o;
}

TEST(Table1Threads, SideBySideCellsGiveTheOneThreadTable) {
  for (const auto& [id, hand] :
       {std::pair{std::string("default"), foldhand::model::default_hand()},
        std::pair{std::string("three_phalanges"), foldhand::testing::variant_three_phalanges()}}) {
    SCOPED_TRACE(id);
    const auto one = compute_table1(hand, options(1));
    int computed = 0;
    for (const auto& r : one.rows) computed += r.u.computed() + r.f.computed();
    ASSERT_GT(computed, 2) << "fewer cells than threads would not run side by side";
    const auto two = compute_table1(hand, options(2));
    const auto three = compute_table1(hand, options(3));
    EXPECT_EQ(table1_json(one).dump(), table1_json(two).dump());
    EXPECT_EQ(table1_json(one).dump(), table1_json(three).dump());
    // Not a table of zeros: some cell found grasp instances.
    uint64_t instances = 0;
    for (const auto& r : two.rows) instances += r.u.result.instances + r.f.result.instances;
    EXPECT_GT(instances, 0u);
  }
}

TEST(Table1Threads, ACellsErrorReachesTheCallerFromAWorker) {
  Table1Options o = options(2);
  o.grasp.samples = 2;  // fewer samples than the 4 replicates: every cell refuses
  EXPECT_THROW(compute_table1(foldhand::model::default_hand(), o), std::invalid_argument);
}

}  // namespace
