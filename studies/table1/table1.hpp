#pragma once
// Table I of the paper on any hand (Sec. III.B): MSSV, MVM and η per grasp configuration Ω,
// without (U) and with (F) the folding palm, beside the published values, and the trends the
// paper states judged with their sampling error. Shared by `foldhand table1` and `study paper`.
//
// Rows: the paper's five configurations where the hand has those fingers (matched by name:
// thumb, index, middle, ring, little), then any extra configurations the caller lists. A paper
// row whose fingers the hand lacks, and an F cell on a palm that does not fold, are "n/a" with
// the reason; they are never computed.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/grasp/grasp_workspace.hpp"
#include "model/grasp/paper_table1.hpp"
#include "model/hand/hand.hpp"
#include "model/palm/palm_table.hpp"

namespace foldhand::studies {

struct Table1Cell {
  model::grasp::PalmMode palm = model::grasp::PalmMode::kAdducted;
  std::string not_applicable;  // why the cell is not computed; "" when it is
  model::grasp::GraspResult result;
  double paper_mssv = 0, paper_mvm = 0, paper_eta = 0;  // with Table1Row::paper
  bool computed() const { return not_applicable.empty(); }
};

struct Table1Row {
  std::vector<std::string> names;                // the configuration in finger names
  std::vector<int> fingers;                      // 0-based indices into the hand (empty when n/a)
  std::optional<std::vector<int>> paper_config;  // the paper's 1-based numbers, for paper rows
  std::string not_applicable;                    // why the whole row is not computed
  Table1Cell u, f;
};

// A trend the paper states, judged from the cells. A comparison of two cells is decided when both
// have at least `min_instances` grasp instances and the difference exceeds two standard errors
// of the difference; the trend holds when every comparison is decided its way, does not hold when
// any is decided the other way, and is undetermined otherwise (too few instances, or differences
// within the noise), with the instance counts named.
enum class Verdict { kHolds, kDoesNotHold, kUndetermined, kNotApplicable };
const char* verdict_text(Verdict v);  // "holds", "does not hold", "undetermined", "n/a"

struct Trend {
  std::string claim;
  Verdict verdict = Verdict::kNotApplicable;
  std::string detail;  // the comparisons that decided it, or why it is undetermined
};

struct Table1 {
  std::vector<Table1Row> rows;
  std::vector<Trend> trends;
  model::grasp::GraspOptions options;
  uint64_t min_instances = 0;
};

struct Table1Options {
  model::grasp::GraspOptions grasp;
  std::vector<std::vector<int>> extra_configs;  // 0-based finger indices, each a row after the
                                                // paper's rows
  // Fewer instances in a cell: its comparisons stay undetermined. 20 values give the mean's
  // normal approximation and a standard error good to about ±16 % (1/√(2(n−1))).
  uint64_t min_instances = 20;
  std::function<void(const std::string&)> progress;  // called before each cell
};

// The rows the hand supports (paper rows by finger name, then the extras), not yet computed.
std::vector<Table1Row> table1_rows(const model::Hand& hand,
                                   const std::vector<std::vector<int>>& extra_configs);

// Computes every applicable cell. `fold_table` serves the F cells (solved when null and needed).
Table1 compute_table1(const model::Hand& hand, const Table1Options& options,
                      const model::PalmTable* fold_table = nullptr);

// The paper's trends judged on computed rows (called by compute_table1; exposed for tests).
std::vector<Trend> table1_trends(const std::vector<Table1Row>& rows, uint64_t min_instances);

// JSON: {"rows": [cells: config, fingers, palm, applicable, reason | results, paper], "trends":
// [claim, verdict, detail], "min_instances"}. The study caches it; both renderings read it.
nlohmann::ordered_json table1_json(const Table1& t);

// Markdown rows of the table ({Ω, palm, MSSV, paper, MVM, paper, η, paper, instances}) and the
// trends as a list, from table1_json's output.
std::vector<std::vector<std::string>> table1_table_rows(const nlohmann::ordered_json& j);
const std::vector<std::string>& table1_table_header();
std::string table1_trends_markdown(const nlohmann::ordered_json& j);
std::string table1_markdown(const nlohmann::ordered_json& j);  // table + trends

}  // namespace foldhand::studies
