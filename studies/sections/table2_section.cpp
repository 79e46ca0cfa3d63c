// Grasp benchmark, Sec. IV.A and Table II, simulated in MuJoCo (studies/benchmark/).
#include <algorithm>
#include <cmath>

#include "model/io/text_format.hpp"
#include "model/io/version.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"
#include "studies/sections/section.hpp"

namespace foldhand::studies::sections {
namespace {

namespace bm = benchmark;

// Quick: the short protocol (1 s windows) and one run a cell; default: the paper's 2 s windows,
// three perturbed repeats, and every run's plot, trace and scene in table2/.
bm::GraspBenchmarkOptions benchmark_options(const StudyContext& ctx) {
  bm::GraspBenchmarkOptions bo;
  if (ctx.opt.quick) {
    bo.protocol = bm::GraspProtocol::quick();
    bo.repeats = 1;
  }
  bo.seed = ctx.opt.seed;
  bo.keep_traces = !ctx.opt.quick;
  return bo;
}

// The score table beside the paper's, and the note: cells within 1 point, F against U.
void render_scores(const Json& j, ReportDocument& doc) {
  std::vector<std::string> header = {"object"};
  for (const auto& c : j["columns"]) {
    header.push_back(c.get<std::string>() + " U");
    header.push_back(c.get<std::string>() + " F");
  }
  std::vector<std::vector<std::string>> rows;
  int f_above = 0, f_below = 0, compared = 0, within1 = 0;
  std::vector<std::string> reasons;
  for (const auto& r : j["rows"]) {
    std::vector<std::string> row = {r["object"].get<std::string>()};
    const auto& cells = r["cells"];
    for (size_t k = 0; k < cells.size(); ++k) {
      const auto& c = cells[k];
      const std::string paper =
          c["paper"].is_null() ? "/" : io::fmt("%.0f", c["paper"].get<double>());
      if (c["score"].is_null()) {
        row.push_back("n/a (" + paper + ")");
        const std::string why = c.value("not_applicable", "");
        if (!why.empty() && std::find(reasons.begin(), reasons.end(), why) == reasons.end())
          reasons.push_back(why);
        continue;
      }
      row.push_back(io::fmt("%.2g (%s)", c["score"].get<double>(), paper.c_str()));
      if (!c["paper"].is_null()) {
        ++compared;
        within1 += std::abs(c["score"].get<double>() - c["paper"].get<double>()) <= 1.0;
      }
      // U and F of one configuration stand side by side: k even is U, k + 1 its F.
      if (k % 2 == 0 && k + 1 < cells.size() && !cells[k + 1]["score"].is_null()) {
        const double u = c["score"].get<double>(), f = cells[k + 1]["score"].get<double>();
        f_above += f > u;
        f_below += f < u;
      }
    }
    rows.push_back(row);
  }
  doc.table(header, rows);
  std::string note = io::fmt(
      "%d of %d cells with a published score are within 1 point of it. The paper's claim that "
      "palm extension raises the score: F above U in %d (configuration, object) pairs, below "
      "in %d, equal in the rest.",
      within1, compared, f_above, f_below);
  for (const auto& why : reasons) note += " n/a: " + why + ".";
  doc.paragraph(note);
}

class Table2Section : public Section {
 public:
  std::string name() const override { return "table2"; }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    bm::GraspBenchmarkOptions bo = benchmark_options(ctx);
    bo.progress = [](const std::string& cell) { progress("Table II " + cell + " ..."); };
    Step s;
    s.cache_name = "table2";
    s.label = "Table II benchmark";
    s.key =
        ctx.key({"table2", ctx.opt.quick ? "1" : "0", std::to_string(bo.repeats), u64(bo.seed)});
    // Quick keeps no per-run files; default needs its table2/ folder.
    s.files_present = [&ctx](const Json&) {
      return ctx.opt.quick || ctx.has_file("table2/table2.json");
    };
    s.compute = [&ctx, bo] {
      const bm::GraspBenchmarkResult r = bm::run_grasp_benchmark(ctx.in.hand, bo);
      if (!ctx.opt.quick)
        bm::write_benchmark(r, ctx.file("table2"),
                            {{"version", kVersion},
                             {"hand_file", ctx.in.hand_source},
                             {"hand_sha256", ctx.in.hand_sha256}});
      return Json(bm::score_table_json(r));
    };
    return {s};
  }
  void render(const StudyContext& ctx, const std::vector<Json>& r, ReportDocument& doc,
              Json& results) const override {
    const bm::GraspBenchmarkOptions bo = benchmark_options(ctx);
    const bool quick = ctx.opt.quick;
    doc.heading(2, "Grasp benchmark: Table II (MuJoCo)");
    doc.paragraph(io::fmt(
        "Each configuration grasps each object, lifts it, then the wrist shakes it about x and "
        "about y (Sec. IV.A after Jamone et al.); 2 points a stage held still, 0 dropped or "
        "shaken violently, 1 in between; mean of %d run%s with perturbed start poses (seed "
        "%llu)%s. Cells `simulated (paper)`; the protocol, its thresholds and the contact "
        "parameters are estimates stated in studies/benchmark/README.md%s.",
        bo.repeats, bo.repeats == 1 ? "" : "s", static_cast<unsigned long long>(bo.seed),
        quick ? ", short protocol (1 s windows instead of 2 s)" : "",
        quick ? "" : "; every run's plot, trace and MuJoCo scene are in `table2/`"));
    render_scores(r[0], doc);
    results["table2"] = r[0];
  }
};

}  // namespace

std::unique_ptr<Section> table2_section() {
  return std::make_unique<Table2Section>();
}

}  // namespace foldhand::studies::sections
