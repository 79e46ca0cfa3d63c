#pragma once
// The optimisation journal: one JSON line per evaluation, appended and flushed as each finishes,
// after a header line naming the spec, the hand and the tool version. A stopped run resumes by
// replaying the journal: the optimiser is deterministic (fixed point set, seeded NLopt), so it asks
// for the same designs in the same order, and each is answered from the journal, bit for bit,
// until the journal runs out; from there it evaluates anew. A journal that disagrees with the
// replay (another spec, hand or code) is refused, never mixed.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "optimize/constraints/design_constraints.hpp"

namespace foldhand::optimize {

struct Evaluation {
  int index = 0;
  std::string phase;            // start | global | local | replicate | sensitivity
  uint64_t seed = 0;            // the sampling seed of this evaluation
  std::vector<double> x;        // variable values in their file units
  double objective = 0;         // the maximised value (normalised weighted sum, or a penalty)
  std::vector<double> metrics;  // raw value per objective term
  std::vector<ConstraintValue> constraints;
  bool feasible = false;
  bool metrics_evaluated = false;
  std::string error;  // the model or hand-file error that made the design invalid
  double seconds = 0;
};

struct JournalHeader {
  std::string spec_sha256, hand_sha256, version;
};

class Journal {
 public:
  // Opens `path`. With resume, reads the existing entries (a torn last line is dropped) and
  // checks the header; without, refuses an existing non-empty journal. Throws InputError.
  Journal(const std::string& path, const JournalHeader& header, bool resume);

  const std::vector<Evaluation>& recorded() const { return recorded_; }
  void append(const Evaluation& e);

 private:
  std::string path_;
  std::vector<Evaluation> recorded_;
  std::ofstream out_;
};

}  // namespace foldhand::optimize
