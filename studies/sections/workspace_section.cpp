// Reachable workspace, Fig. 3b–d: one cached step per hand state (fixed, compliant, folding where
// the palm folds), so a study stopped inside the section resumes at the next state; the volumes
// table and the paper's growth claim are rendered from the three results.
#include "model/io/text_format.hpp"
#include "model/workspace/workspace_export.hpp"
#include "studies/sections/section.hpp"

namespace foldhand::studies::sections {
namespace {

std::string cm3(double m3, double se) {
  return io::fmt("%.1f ± %.1f", m3 * 1e6, se * 1e6);
}

std::vector<std::string> states(const StudyContext& ctx) {
  std::vector<std::string> s = {"fixed", "compliant"};
  if (ctx.folds) s.push_back("folding");
  return s;
}

// Each step decided against two standard errors of both states; a smaller step within the noise
// leaves the claim undetermined rather than refuted.
const char* grows_verdict(const std::vector<Json>& r) {
  bool up = true, down = false;
  for (size_t k = 0; k + 1 < r.size(); ++k) {
    const double lo = r[k]["hull_volume_m3"].get<double>();
    const double hi = r[k + 1]["hull_volume_m3"].get<double>();
    const double m =
        2 * (r[k]["hull_volume_se_m3"].get<double>() + r[k + 1]["hull_volume_se_m3"].get<double>());
    up = up && hi - lo > m;
    down = down || lo - hi > m;
  }
  return up ? "holds" : (down ? "does not hold" : "undetermined");
}

class Workspace : public Section {
 public:
  std::string name() const override { return "workspace"; }

  std::vector<Step> steps(const StudyContext& ctx) const override {
    std::vector<Step> out;
    for (const std::string& state : states(ctx)) {
      const std::string png = "workspace_" + state + ".png";
      Step s;
      s.cache_name = "workspace_" + state;
      s.label = "workspace " + state;
      s.key = ctx.key({"ws", state, u64(ctx.workspace_samples), u64(ctx.opt.seed),
                       std::to_string(ctx.opt.replicates)});
      s.files_present = [&ctx, png](const Json&) { return ctx.has_file(png); };
      s.compute = [&ctx, state, png] {
        model::WorkspaceOptions w;
        w.state = model::parse_hand_state(state);
        w.samples = ctx.workspace_samples;
        w.seed = ctx.opt.seed;
        w.replicates = ctx.opt.replicates;
        w.keep_points = true;
        const auto r = model::reachable_workspace(
            ctx.in.hand, w, w.state == model::HandState::kFolding ? &ctx.fold_table() : nullptr);
        model::plot_workspace(&ctx.in.hand, r, ctx.file(png), "Reachable workspace, " + state);
        return Json(model::workspace_to_json(r, {ctx.in.hand_source, ctx.in.hand_sha256}));
      };
      out.push_back(std::move(s));
    }
    return out;
  }

  void render(const StudyContext& ctx, const std::vector<Json>& r, ReportDocument& doc,
              Json& results) const override {
    doc.heading(2, "Reachable workspace (Fig. 3b–d)");
    doc.paragraph(io::fmt(
        "Monte Carlo over every finger's joints (flexion, compliant base, palm-servo angle as the "
        "state allows), %llu scrambled-Sobol' samples per finger in %d independent replicates, "
        "seed %llu. Fingertip positions; the hand's set is the union of the fingers'. Volumes by "
        "Quickhull (convex hull, the paper's estimator) and by 2 mm voxel occupancy; ± is one "
        "standard error over the replicates.",
        static_cast<unsigned long long>(ctx.workspace_samples), ctx.opt.replicates,
        static_cast<unsigned long long>(ctx.opt.seed)));
    const std::vector<std::string> st = states(ctx);
    std::vector<std::vector<std::string>> rows;
    Json ws = Json::object();
    for (size_t k = 0; k < st.size(); ++k) {
      const Json& j = r[k];
      ws[st[k]] = j;
      rows.push_back({st[k], cm3(j["hull_volume_m3"], j["hull_volume_se_m3"]),
                      cm3(j["voxel_volume_m3"], j["voxel_volume_se_m3"])});
    }
    if (!ctx.folds) rows.push_back({"folding", "n/a: " + ctx.no_fold_reason, "n/a"});
    doc.table({"state", "hull volume [cm³]", "voxel volume [cm³]"}, rows);
    const char* verdict = grows_verdict(r);
    doc.paragraph(std::string("Paper's claim (Fig. 3): the reachable volume grows from fixed palm "
                              "→ compliant base") +
                  (ctx.folds ? " → folding palm with compliant base" : "") + ". **" + verdict +
                  "** here (each step larger than two standard errors of both states" +
                  (ctx.folds ? "" : "; the folding state is n/a: " + ctx.no_fold_reason) + ").");
    for (const std::string& s : st)
      doc.image("workspace_" + s + ".png", "Reachable workspace, " + s);
    results["workspace"] = ws;
    results["workspace_grows_fixed_compliant_folding"] = verdict;
  }
};

}  // namespace

std::unique_ptr<Section> workspace_section() {
  return std::make_unique<Workspace>();
}

}  // namespace foldhand::studies::sections
