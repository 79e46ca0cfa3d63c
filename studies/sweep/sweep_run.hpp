#pragma once
// `foldhand study sweep` and `foldhand study merge` (issue #7): evaluate the points of a design
// sweep (studies/sweep/sweep_spec.hpp), one file per finished point, and combine the folders of
// independent shards into one table, plots and report.
//
// Shard K of N owns the points i with i mod N = K−1 (round-robin: neighbouring grid points cost
// about the same, so the shards finish together). Because point i depends only on (spec, i), the
// merged results of N shards are byte-identical to one unsharded run.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"
#include "studies/sweep/sweep_spec.hpp"
#include "studies/sweep/sweep_store.hpp"

namespace foldhand::studies::sweep {

struct SweepInput {
  SweepSpec spec;
  model::Hand hand;
  std::string hand_source;  // the hand file, or "<default>"
  std::string hand_sha256;
};

struct Shard {
  int k = 1, n = 1;  // 1 ≤ k ≤ n
};
// "K/N"; throws InputError naming `--shard`.
Shard parse_shard(const std::string& text);
bool shard_owns(const Shard& s, uint64_t index);

struct SweepRunOptions {
  std::string out_dir = "out/sweep";
  Shard shard;
  int threads = 0;            // GraspOptions.threads inside each point (0: all cores)
  bool retry_failed = false;  // recompute points recorded as failed (else they count as done)
};

struct SweepRunSummary {
  uint64_t owned = 0;     // points of this shard
  uint64_t resumed = 0;   // already in DIR/points (not recomputed)
  uint64_t computed = 0;  // evaluated by this run
  uint64_t failed = 0;    // of owned, recorded as failed
  double seconds = 0;
  std::string report;  // report.md when the run was unsharded (merged outputs written)
};

// Evaluates point `index`: the design values applied to the hand (set_hand_parameters), then the
// spec's metrics. A hand the values make invalid, or a model failure, gives ok = false and the
// reason; it never throws for that.
// `palm_table`, if given, is used for every folding metric instead of computing the fold table of
// the point's hand: pass shared_palm_table(in) (the caller keeps it alive).
PointRecord evaluate_point(const SweepInput& in, uint64_t index, int threads = 0,
                           const model::PalmTable* palm_table = nullptr);

// The palm fold table depends only on the hand's `palm` section and the servos (palm geometry,
// springs, tendons, servo travel). When no swept path is there and a metric is a folding one,
// every point has the base hand's table: computed once here, it is the same table each point
// would compute (deterministic), so results do not change, only the time (~1 s of Ipopt per
// point). nullopt when points must compute their own.
std::optional<model::PalmTable> shared_palm_table(const SweepInput& in);

// The design points a shard owns as CSV (index and parameter values), without evaluating them:
// `study sweep --dry-run`, to check a spec before a cluster job is submitted.
std::string design_csv(const SweepSpec& spec, const Shard& shard);

// Evaluates this shard's unfinished points into options.out_dir, progress on stderr. Refuses
// (InputError) a folder that holds another sweep (spec/hand hash or tool version differ). An
// unsharded run (1/1) then writes the merged outputs into the same folder.
SweepRunSummary run_sweep(const SweepInput& in, const SweepRunOptions& options);

// Combines sweep folders into out_dir: results.csv, results.json, plots/*.png, report.md/.html,
// hand.yaml. Refuses (InputError) mismatched hashes or versions, a folder given twice, points in
// two folders and missing points, naming them. Returns the report path.
std::string merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace foldhand::studies::sweep
