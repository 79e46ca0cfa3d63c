#pragma once
// `study paper` as a list of sections (issue 17 point 4). A section is an object with a name, an
// applicability check (why it does not apply to this hand), its cached steps and a render step.
//
// A step is one cached computation: a key spelling every input its result depends on (tool
// version, canonical hand hash, then the section's own counts, seed and options), a compute step
// that returns the result as JSON, and a check that the files the result refers to (plots, model
// files) are still in the folder. The driver (run_section) serves a step from cache/NAME.json when
// the stored key is equal and its files are present, and otherwise computes and stores it; a
// study stopped at any point therefore resumes at its first unfinished step. Plots are drawn in
// the compute step because they need the raw samples (workspace points, grasp contacts), which
// the cached JSON does not keep.
//
// The render step writes the section's report blocks and results.json entries from the steps'
// JSON alone, so a cached and a freshly computed section give the same bytes.
#include <functional>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/palm/palm_table.hpp"
#include "model/util/angle.hpp"
#include "studies/paper_study.hpp"
#include "studies/report_document.hpp"

namespace foldhand::studies::sections {

using Json = nlohmann::ordered_json;

void progress(const std::string& msg);  // "foldhand study paper: MSG" on stderr

// What every section reads: the hand, the options (out_dir is the staging folder), the counts
// derived from them and the one 65-row fold table the folding computations share.
class StudyContext {
 public:
  StudyContext(const StudyInput& in, const PaperStudyOptions& opt);
  const StudyInput& in;
  const PaperStudyOptions& opt;
  bool folds;                  // the palm folds (model::palm_folds)
  std::string no_fold_reason;  // why it does not, "" when it does
  uint64_t workspace_samples;  // per finger
  uint64_t grasp_samples;      // per Table I cell and for Fig. 3e

  // Solved on first use, so a study whose folding sections are all cached never solves it.
  const model::PalmTable& fold_table() const;
  const model::PalmTable* fold_table_if_folding() const { return folds ? &fold_table() : nullptr; }
  std::string file(const std::string& rel) const { return opt.out_dir + "/" + rel; }
  bool has_file(const std::string& rel) const;
  // "VERSION|HAND_SHA256|part|part…": the cache key of a step.
  std::string key(std::initializer_list<std::string> parts) const;

 private:
  mutable std::optional<model::PalmTable> fold_table_;
};

std::string u64(uint64_t v);  // decimal, for keys

struct Step {
  std::string cache_name;  // cache/CACHE_NAME.json
  std::string label;       // progress text: "LABEL ...", "LABEL: cached"
  std::string key;
  std::function<Json()> compute;
  // Whether the files a cached result refers to still exist; unset: it refers to none.
  std::function<bool(const Json&)> files_present;
};

class Section {
 public:
  virtual ~Section() = default;
  virtual std::string name() const = 0;
  // Why the section does not apply to this hand; "" when it does.
  virtual std::string not_applicable(const StudyContext&) const { return ""; }
  // The cached computations, in order; none for a section that only writes text.
  virtual std::vector<Step> steps(const StudyContext&) const { return {}; }
  // Report blocks and results.json entries from the steps' results (one per step, in order).
  virtual void render(const StudyContext& ctx, const std::vector<Json>& step_results,
                      ReportDocument& doc, Json& results) const = 0;
  // What the report and results.json say when not_applicable() gave `why`.
  virtual void render_not_applicable(const StudyContext&, const std::string& /*why*/,
                                     ReportDocument&, Json& /*results*/) const {}
};

// A finished step's result, stored with its key in DIR/cache/.
class SectionCache {
 public:
  explicit SectionCache(std::string dir);
  bool load(const std::string& name, const std::string& key, Json& out) const;
  void store(const std::string& name, const std::string& key, const Json& result) const;

 private:
  std::string dir_;
};

// Runs one section (applicability, steps from cache or computed, render) and returns its entry of
// cache/sections.json: {section, applicable, reason | steps: [{cache, key}]}.
Json run_section(const Section& s, const StudyContext& ctx, const SectionCache& cache,
                 ReportDocument& doc, Json& results);

// The sections of the paper study, one factory each (studies/sections/*.cpp).
std::unique_ptr<Section> title_section();
std::unique_ptr<Section> hand_figure_section();
std::unique_ptr<Section> workspace_section();
std::unique_ptr<Section> palm_table_section();
std::unique_ptr<Section> table1_section();
std::unique_ptr<Section> grasping_workspace_section();
std::unique_ptr<Section> table2_section();
std::unique_ptr<Section> inhand_section();
std::unique_ptr<Section> model_files_section();
std::unique_ptr<Section> provenance_section();

}  // namespace foldhand::studies::sections
