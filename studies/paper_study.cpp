// `study paper`: a short driver over the study's sections (studies/sections/section.hpp). Each
// section checks whether it applies, serves or computes its cached steps, and renders its part of
// the report and of results.json; the order of the list is the order of the report.
#include "studies/paper_study.hpp"

#include <chrono>

#include "model/io/atomic_file.hpp"
#include "model/io/text_format.hpp"
#include "studies/report_document.hpp"
#include "studies/sections/section.hpp"
#include "studies/staged_folder.hpp"

namespace foldhand::studies {

namespace {

std::vector<std::unique_ptr<sections::Section>> paper_sections() {
  std::vector<std::unique_ptr<sections::Section>> s;
  s.push_back(sections::title_section());
  s.push_back(sections::hand_figure_section());
  s.push_back(sections::workspace_section());           // Fig. 3b–d
  s.push_back(sections::palm_table_section());          // Sec. II.B
  s.push_back(sections::table1_section());              // Table I
  s.push_back(sections::grasping_workspace_section());  // Fig. 3e
  s.push_back(sections::table2_section());              // Table II (MuJoCo)
  s.push_back(sections::inhand_section());              // Table III
  s.push_back(sections::model_files_section());
  s.push_back(sections::provenance_section());
  return s;
}

}  // namespace

std::string run_paper_study(const StudyInput& in, const PaperStudyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything is written into DIR.partial and swapped into DIR at the end: a failed or killed
  // run leaves no half-written DIR, and the next run resumes from DIR.partial's cache.
  StagedFolder folder(options.out_dir);
  PaperStudyOptions opt = options;
  opt.out_dir = folder.path();
  const sections::StudyContext ctx(in, opt);
  const sections::SectionCache cache(opt.out_dir + "/cache");
  ReportDocument doc;
  sections::Json results = sections::Json::object();
  // Which sections applied and the key of every step: bookkeeping beside the cache, kept out of
  // results.json so that its bytes stay what they were before the sections had keys.
  sections::Json manifest = sections::Json::array();
  for (const auto& s : paper_sections())
    manifest.push_back(sections::run_section(*s, ctx, cache, doc, results));

  io::write_file_atomic(opt.out_dir + "/report.md", doc.markdown());
  io::write_file_atomic(opt.out_dir + "/report.html", doc.html("Folding Hand: paper study"));
  io::write_file_atomic(opt.out_dir + "/results.json", results.dump(2) + "\n");
  io::write_file_atomic(opt.out_dir + "/cache/sections.json", manifest.dump(2) + "\n");
  folder.commit();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string md = folder.final_path() + "/report.md";
  sections::progress(io::fmt("done in %.1f s: %s", secs, md.c_str()));
  return md;
}

}  // namespace foldhand::studies
