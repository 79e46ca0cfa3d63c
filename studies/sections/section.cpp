#include "studies/sections/section.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>

#include "model/io/atomic_file.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_folds.hpp"

namespace foldhand::studies::sections {

namespace fs = std::filesystem;

void progress(const std::string& msg) {
  std::cerr << "foldhand study paper: " << msg << std::endl;
}

std::string u64(uint64_t v) {
  return std::to_string(v);
}

StudyContext::StudyContext(const StudyInput& in_, const PaperStudyOptions& opt_)
    : in(in_),
      opt(opt_),
      folds(model::palm_folds(in_.hand)),
      no_fold_reason(model::palm_fold_refusal(in_.hand)),
      workspace_samples(opt_.workspace_samples ? opt_.workspace_samples
                                               : (opt_.quick ? (1u << 12) : (1u << 18))),
      // Only 0.02–0.25 % of sampled postures are grasp instances (fewest in the five-finger U
      // cell), so quick takes 2^17 postures per cell: on the default hand every cell then has
      // its 20 instances and each trend comparison is decided (measured: all five trends
      // decided). The default 2^19 halves the standard errors.
      grasp_samples(opt_.grasp_samples ? opt_.grasp_samples
                                       : (opt_.quick ? (1u << 17) : (1u << 19))) {}

const model::PalmTable& StudyContext::fold_table() const {
  if (!fold_table_) {
    progress("palm fold table (65 rows) ...");
    fold_table_ = model::palm_fold_table(in.hand, 65);
  }
  return *fold_table_;
}

bool StudyContext::has_file(const std::string& rel) const {
  return fs::exists(file(rel));
}

std::string StudyContext::key(std::initializer_list<std::string> parts) const {
  std::string k = std::string(kVersion) + "|" + in.hand_sha256;
  for (const auto& p : parts) k += "|" + p;
  return k;
}

SectionCache::SectionCache(std::string dir) : dir_(std::move(dir)) {
  io::make_directories(dir_);
}

bool SectionCache::load(const std::string& name, const std::string& key, Json& out) const {
  const std::string p = dir_ + "/" + name + ".json";
  if (!fs::exists(p)) return false;
  try {
    Json j = Json::parse(io::read_file(p));
    if (j.value("key", "") != key) return false;
    out = j["result"];
    return true;
  } catch (const std::exception&) {
    return false;  // unreadable cache: recompute
  }
}

void SectionCache::store(const std::string& name, const std::string& key,
                         const Json& result) const {
  Json j;
  j["key"] = key;
  j["result"] = result;
  io::write_file_atomic(dir_ + "/" + name + ".json", j.dump());
}

Json run_section(const Section& s, const StudyContext& ctx, const SectionCache& cache,
                 ReportDocument& doc, Json& results) {
  Json entry = {{"section", s.name()}};
  if (const std::string why = s.not_applicable(ctx); !why.empty()) {
    progress(s.name() + ": n/a (" + why + ")");
    s.render_not_applicable(ctx, why, doc, results);
    entry["applicable"] = false;
    entry["reason"] = why;
    return entry;
  }
  entry["applicable"] = true;
  entry["steps"] = Json::array();
  std::vector<Json> got;
  for (const Step& step : s.steps(ctx)) {
    Json j;
    if (cache.load(step.cache_name, step.key, j) &&
        (!step.files_present || step.files_present(j))) {
      progress(step.label + ": cached");
    } else {
      progress(step.label + " ...");
      const auto t0 = std::chrono::steady_clock::now();
      j = step.compute();
      cache.store(step.cache_name, step.key, j);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      progress(io::fmt("%s: done in %.1f s", step.label.c_str(), secs));
    }
    entry["steps"].push_back({{"cache", step.cache_name}, {"key", step.key}});
    got.push_back(std::move(j));
  }
  s.render(ctx, got, doc, results);
  return entry;
}

}  // namespace foldhand::studies::sections
