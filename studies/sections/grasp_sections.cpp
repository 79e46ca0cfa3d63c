// Grasp capability: Table I with its trends (computed and rendered by the shared studies/table1/,
// as `foldhand table1` does) and the grasping workspace of Fig. 3e.
#include <filesystem>

#include "model/grasp/grasp_configuration.hpp"
#include "model/grasp/grasp_workspace.hpp"
#include "model/io/text_format.hpp"
#include "model/plot/hand_figure.hpp"
#include "studies/sections/section.hpp"
#include "studies/table1/table1.hpp"

namespace foldhand::studies::sections {
namespace {

Table1Options table1_options(const StudyContext& ctx) {
  Table1Options t1;
  t1.grasp.samples = ctx.grasp_samples;
  t1.grasp.seed = ctx.opt.seed;
  return t1;
}

class Table1Section : public Section {
 public:
  std::string name() const override { return "table1"; }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    Table1Options t1 = table1_options(ctx);
    t1.progress = [](const std::string& cell) { progress("Table I " + cell + " ..."); };
    Step s;
    s.cache_name = "table1";
    s.label = "Table I";
    s.key = ctx.key({"table1", u64(ctx.grasp_samples), u64(ctx.opt.seed), u64(t1.min_instances)});
    s.compute = [&ctx, t1] {
      return table1_json(compute_table1(ctx.in.hand, t1, ctx.fold_table_if_folding()));
    };
    return {s};
  }
  void render(const StudyContext& ctx, const std::vector<Json>& r, ReportDocument& doc,
              Json& results) const override {
    const Json& j = r[0];
    doc.heading(2, "Grasp capability: Table I");
    doc.paragraph(io::fmt(
        "%llu postures per cell (seed %llu), nominal tendon tension 5 N, μ = %.2f; an instance is "
        "a posture where every finger of Ω touches and the wrench balance is achievable in the "
        "friction cones. G in metres. ± is one standard error (η: over %d replicates; MSSV, MVM: "
        "of the mean over the instances). The paper's configurations are matched by finger name "
        "(1 thumb, 2 index, 3 middle, 4 ring, 5 little); rows this hand cannot have are n/a. A "
        "trend comparison counts only between cells with at least %llu instances whose "
        "difference exceeds two standard errors; otherwise the trend is undetermined. Paper "
        "values from Table I.",
        static_cast<unsigned long long>(ctx.grasp_samples),
        static_cast<unsigned long long>(ctx.opt.seed), ctx.in.hand.contact.friction_mu,
        table1_options(ctx).grasp.replicates,
        static_cast<unsigned long long>(j["min_instances"].get<uint64_t>())));
    doc.table(table1_table_header(), table1_table_rows(j));
    doc.paragraph(table1_trends_markdown(j));
    results["table1"] = j["rows"];
    results["table1_trends"] = j["trends"];
  }
};

// Every finger together, on the folding palm where it folds: the contact points of the grasp
// instances, plotted; no instance, no figure.
class GraspingWorkspace : public Section {
 public:
  std::string name() const override { return "fig3e"; }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    static const std::string png = "grasping_workspace.png";
    Step s;
    s.cache_name = "fig3e";
    s.label = "Fig. 3e";
    s.key = ctx.key({"fig3e", u64(ctx.grasp_samples), u64(ctx.opt.seed)});
    s.files_present = [&ctx](const Json& j) {
      return j["points"].get<uint64_t>() == 0 || ctx.has_file(png);
    };
    s.compute = [&ctx] { return compute(ctx, png); };
    return {s};
  }
  void render(const StudyContext& ctx, const std::vector<Json>& r, ReportDocument& doc,
              Json& results) const override {
    const Json& j = r[0];
    doc.heading(2, "Grasping workspace (Fig. 3e)");
    doc.paragraph(io::fmt(
        "Every finger, %s and compliant bases, %llu postures (seed %llu): the contact "
        "points of the %llu grasp instances, %.1f cm³ by Quickhull against %.1f cm³ for all "
        "contact candidates (η = %.3f ± %.3f).",
        ctx.folds ? "folding palm" : "fixed palm",
        static_cast<unsigned long long>(ctx.grasp_samples),
        static_cast<unsigned long long>(ctx.opt.seed),
        static_cast<unsigned long long>(j["instances"].get<uint64_t>()),
        j["grasp_hull_m3"].get<double>() * 1e6, j["reach_hull_m3"].get<double>() * 1e6,
        j["eta"].get<double>(), j["eta_se"].get<double>()));
    if (j["points"].get<uint64_t>() > 0)
      doc.image("grasping_workspace.png",
                "Grasping workspace of the all-finger configuration (Fig. 3e style)");
    else
      doc.paragraph(
          "No posture of the sample is a grasp instance, so there is nothing to plot; "
          "more postures (--grasp-samples) may find some.");
    results["grasping_workspace"] = j;
  }

 private:
  static Json compute(const StudyContext& ctx, const std::string& png) {
    model::grasp::GraspConfiguration cfg;
    for (size_t i = 0; i < ctx.in.hand.fingers.size(); ++i)
      cfg.fingers.push_back(static_cast<int>(i));
    cfg.palm = ctx.folds ? model::grasp::PalmMode::kFolding : model::grasp::PalmMode::kAdducted;
    model::grasp::GraspOptions go;
    go.samples = ctx.grasp_samples;
    go.seed = ctx.opt.seed;
    go.keep_points = true;
    const auto r = model::grasp::grasp_analysis(ctx.in.hand, cfg, go, ctx.fold_table_if_folding());
    if (r.grasp_points.empty())
      std::filesystem::remove(ctx.file(png));
    else
      model::plot::plot_grasp_workspace(
          ctx.in.hand, r.grasp_points, ctx.file(png),
          io::fmt("Grasping workspace P (Eq. 2), all fingers, %s palm: %llu instances, hull %.1f "
                  "cm^3, eta = %.3f",
                  ctx.folds ? "folding" : "fixed", static_cast<unsigned long long>(r.instances),
                  r.grasp_hull_m3 * 1e6, r.eta));
    return {{"config", cfg.fingers.size()},
            {"instances", r.instances},
            {"points", r.grasp_points.size()},
            {"grasp_hull_m3", r.grasp_hull_m3},
            {"reach_hull_m3", r.reach_hull_m3},
            {"eta", r.eta},
            {"eta_se", r.eta_se}};
  }
};

}  // namespace

std::unique_ptr<Section> table1_section() {
  return std::make_unique<Table1Section>();
}
std::unique_ptr<Section> grasping_workspace_section() {
  return std::make_unique<GraspingWorkspace>();
}

}  // namespace foldhand::studies::sections
