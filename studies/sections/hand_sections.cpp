// The sections about the hand itself: the title, the hand figure, the model files and the
// provenance table.
#include "model/export/export_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/version.hpp"
#include "model/plot/hand_figure.hpp"
#include "studies/sections/section.hpp"

namespace foldhand::studies::sections {
namespace {

class Title : public Section {
 public:
  std::string name() const override { return "title"; }
  void render(const StudyContext& ctx, const std::vector<Json>&, ReportDocument& doc,
              Json& results) const override {
    const StudyInput& in = ctx.in;
    results["version"] = kVersion;
    results["hand_file"] = in.hand_source;
    results["hand_sha256"] = in.hand_sha256;
    doc.heading(1, "Folding Hand: paper study");
    doc.paragraph("Hand **" + in.hand.name + "** (`" + in.hand_source + "`, canonical sha256 `" +
                  in.hand_sha256 + "`), foldhand " + kVersion +
                  ". Units: lengths in mm, volumes in cm³, angles in degrees (computed in SI).");
  }
};

// The hand, first: what every number below is about (model/plot/).
class HandFigure : public Section {
 public:
  std::string name() const override { return "hand_figure"; }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    static const std::string png = "hand.png";
    Step s;
    s.cache_name = "hand_figure";
    s.label = "hand figure";
    s.key = ctx.key({"hand_figure"});
    s.files_present = [&ctx](const Json&) { return ctx.has_file(png); };
    s.compute = [&ctx] {
      model::plot::HandFigureOptions ho;
      ho.palm_table = ctx.fold_table_if_folding();
      model::plot::plot_hand(ctx.in.hand, ctx.file(png), ho);
      return Json{{"png", png}};
    };
    return {s};
  }
  void render(const StudyContext&, const std::vector<Json>&, ReportDocument& doc,
              Json&) const override {
    doc.image("hand.png",
              "The hand studied: palm frames, fingers extended with the palm adducted (dashed) and "
              "at half of every joint's range, half the base range and half the fold travel "
              "(solid), mounts, fan axis and compliant-base axes, in three orthographic views and "
              "one perspective");
  }
};

// The hand for the tools a lab already has (model/export/).
class ModelFiles : public Section {
 public:
  std::string name() const override { return "model_files"; }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    Step s;
    s.cache_name = "model_files";
    s.label = "model files";
    s.key = ctx.key({"model_files"});
    s.files_present = [&ctx](const Json&) {
      return ctx.has_file("hand.yaml") && ctx.has_file("hand.urdf") &&
             ctx.has_file("hand.mjcf.xml");
    };
    s.compute = [&ctx] {
      namespace ex = model::exporting;
      const StudyInput& in = ctx.in;
      auto file = [&](ex::ExportFormat f) {
        return ex::export_hand(in.hand, f, in.hand_source, in.hand_sha256, {},
                               ctx.fold_table_if_folding());
      };
      const ex::ExportedHand mjcf = file(ex::ExportFormat::kMjcf);
      io::write_file_atomic(ctx.file("hand.yaml"), model::hand_to_yaml(in.hand));
      io::write_file_atomic(ctx.file("hand.urdf"), file(ex::ExportFormat::kUrdf).text);
      io::write_file_atomic(ctx.file("hand.mjcf.xml"), mjcf.text);
      return Json{{"mjcf_warning", mjcf.warning}};
    };
    return {s};
  }
  void render(const StudyContext&, const std::vector<Json>& r, ReportDocument& doc,
              Json&) const override {
    const std::string warning = r[0]["mjcf_warning"].get<std::string>();
    doc.heading(2, "Model files");
    doc.paragraph(
        "The hand this report is about: `hand.yaml` (canonical, its sha256 the one below), "
        "`hand.urdf` (ROS: RViz, MoveIt, Gazebo) and `hand.mjcf.xml` (MuJoCo: springs, tendons, "
        "servos" +
        (warning.empty() ? std::string(", the palm folding with its one servo") : "; " + warning) +
        "), as `foldhand hand export` writes them (model/export/README.md).");
  }
};

// No clock reading goes into the report: the same inputs give the same bytes whether the study
// ran at once or was stopped and resumed (the wall time is on stderr).
class Provenance : public Section {
 public:
  std::string name() const override { return "provenance"; }
  void render(const StudyContext& ctx, const std::vector<Json>&, ReportDocument& doc,
              Json& results) const override {
    const PaperStudyOptions& opt = ctx.opt;
    doc.heading(2, "Provenance");
    doc.table({"item", "value"},
              {{"foldhand version", kVersion},
               {"hand", ctx.in.hand_source},
               {"hand sha256 (canonical YAML)", ctx.in.hand_sha256},
               {"seed", std::to_string(opt.seed)},
               {"workspace samples per finger", std::to_string(ctx.workspace_samples)},
               {"replicates", std::to_string(opt.replicates)},
               {"grasp postures per Table I cell", std::to_string(ctx.grasp_samples)},
               {"mode", opt.quick ? "quick" : "default"}});
    results["seed"] = opt.seed;
    results["workspace_samples"] = ctx.workspace_samples;
    results["replicates"] = opt.replicates;
  }
};

}  // namespace

std::unique_ptr<Section> title_section() {
  return std::make_unique<Title>();
}
std::unique_ptr<Section> hand_figure_section() {
  return std::make_unique<HandFigure>();
}
std::unique_ptr<Section> model_files_section() {
  return std::make_unique<ModelFiles>();
}
std::unique_ptr<Section> provenance_section() {
  return std::make_unique<Provenance>();
}

}  // namespace foldhand::studies::sections
