#pragma once
// `foldhand study paper`: everything the paper computes, on one hand, in one self-contained
// report folder beside the paper's own figures. Sections are cached in DIR/cache/ under a key of
// (tool version, hand hash, section options), so an interrupted study resumes without redoing
// finished sections.
#include <cstdint>
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::studies {

struct PaperStudyOptions {
  std::string out_dir = "out/paper";
  bool quick = false;  // smoke run: small sample counts
  uint64_t seed = 1;
  uint64_t workspace_samples = 0;  // per finger; 0: 2^18 (quick: 2^12)
  int replicates = 4;
  uint64_t grasp_samples = 0;  // per Table I cell; 0: 2^19 (quick: 2^17, where the default
                               // hand's trends are first decided)
};

struct StudyInput {
  model::Hand hand;
  std::string hand_source;
  std::string hand_sha256;
};

// Writes DIR/report.md, DIR/report.html, DIR/results.json and the plots; returns the report path.
std::string run_paper_study(const StudyInput& in, const PaperStudyOptions& options);

}  // namespace foldhand::studies
