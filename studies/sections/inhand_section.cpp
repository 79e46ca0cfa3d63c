// In-hand rotation, Sec. III.C and Table III: the three spheres simulated through the palm's travel
// (model/inhand/), beside the paper's rotation and translation, and its trend with object size.
#include "model/inhand/inhand_applicability.hpp"
#include "model/inhand/inhand_plot.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/io/text_format.hpp"
#include "studies/sections/section.hpp"

namespace foldhand::studies::sections {
namespace {

const char* const kHeading = "In-hand rotation (Sec. III.C, Table III)";
const char* const kPng = "inhand.png";

bool any_simulated(const Json& rows) {
  for (const auto& r : rows)
    if (r["simulated"].get<bool>()) return true;
  return false;
}

// Simulates Table III's objects, plots the simulated ones, returns one row per object.
Json simulate(const StudyContext& ctx) {
  const model::Hand& hand = ctx.in.hand;
  model::inhand::InHandOptions io;  // 10 palm steps, the hand's control gains
  Json j = Json::array();
  const auto table3 = model::inhand::inhand_table3(hand, io);
  std::vector<model::inhand::InHandPlotSeries> series;
  for (const auto& r : table3)
    if (r.simulated)
      series.push_back(
          {model::inhand::inhand_series_label(r.object, r.steps, r.completed), r.steps});
  if (!series.empty())
    model::inhand::plot_inhand(series, ctx.file(kPng),
                               "In-hand rotation of the Table III spheres, " + hand.name);
  for (const auto& r : table3) {
    j.push_back({{"object", r.name},
                 {"diameter_mm", r.object.diameter_m * 1e3},
                 {"mass_g", r.object.mass_kg * 1e3},
                 {"simulated", r.simulated},
                 {"completed", r.completed},
                 {"rotation_deg", r.rotation_rad * kRadToDeg},
                 {"translation_mm", r.translation_m * 1e3},
                 {"max_residual_n", r.max_residual_n},
                 {"paper_rotation_deg", r.paper_rotation_rad * kRadToDeg},
                 {"paper_translation_mm", r.paper_translation_m * 1e3},
                 {"note", r.note}});
  }
  return j;
}

// Table III's trend (rotation falls, translation grows with size), judged only when all three
// objects ran to the end.
void render_trend(const Json& j, ReportDocument& doc, Json& results) {
  bool all = true;
  for (const auto& r : j) all = all && r["simulated"].get<bool>() && r["completed"].get<bool>();
  if (all && j.size() == 3) {
    const bool falls =
        j[0]["rotation_deg"] > j[1]["rotation_deg"] && j[1]["rotation_deg"] > j[2]["rotation_deg"];
    const bool grows = j[0]["translation_mm"] < j[1]["translation_mm"] &&
                       j[1]["translation_mm"] < j[2]["translation_mm"];
    doc.paragraph(std::string("Paper's trend: rotation falls with object size — **") +
                  (falls ? "holds" : "does not hold") + "**; translation grows — **" +
                  (grows ? "holds" : "does not hold") + "**.");
    results["inhand_rotation_falls_with_size"] = falls;
    results["inhand_translation_grows_with_size"] = grows;
    return;
  }
  doc.paragraph(
      "Not every object could be simulated to the end on this hand (see the notes), "
      "so Table III's trend is not checked here. On the built-in hand the thumb (pointing "
      "along the fingers) never faces index and middle, so no tripod grasp exists; "
      "examples/hands/tripod_thumb.yaml turns it into palmar abduction and grasps the 65 and "
      "75 mm spheres (`foldhand inhand --hand examples/hands/tripod_thumb.yaml`, "
      "model/inhand/README.md). Where the grasp holds depends on geometry the paper does not "
      "publish: examples/sweeps/inhand_fan_radius.yaml moves the finger bases towards the "
      "fan axis, and only once the sphere sits near that axis does the tripod hold over the "
      "whole travel.");
}

class InHand : public Section {
 public:
  std::string name() const override { return "inhand"; }
  std::string not_applicable(const StudyContext& ctx) const override {
    return model::inhand::inhand_not_applicable(ctx.in.hand);
  }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    Step s;
    s.cache_name = "inhand";
    s.label = "in-hand rotation";
    s.key = ctx.key({"inhand", "10"});
    s.files_present = [&ctx](const Json& j) { return !any_simulated(j) || ctx.has_file(kPng); };
    s.compute = [&ctx] { return simulate(ctx); };
    return {s};
  }
  void render_not_applicable(const StudyContext&, const std::string& why, ReportDocument& doc,
                             Json& results) const override {
    doc.heading(2, kHeading);
    doc.paragraph("Not applicable to this hand: " + why + ".");
    results["inhand"] = {{"applicable", false}, {"reason", why}};
  }
  void render(const StudyContext&, const std::vector<Json>& r, ReportDocument& doc,
              Json& results) const override {
    const Json& j = r[0];
    doc.heading(2, kHeading);
    doc.paragraph(
        "Ω = (1,2,3) holding a sphere while the palm steps from adducted to abducted in 10 steps; "
        "thumb force by the PD loop through the sensor model, index and middle position-"
        "controlled (their servos fixed, their joints complying as underactuated fingers) on "
        "their compliant bases (model/inhand/README.md). Paper: Table III.");
    std::vector<std::vector<std::string>> rows;
    for (const auto& row : j) {
      const bool ok = row["simulated"].get<bool>();
      rows.push_back({row["object"].get<std::string>(),
                      io::fmt("%.0f mm, %.0f g", row["diameter_mm"].get<double>(),
                              row["mass_g"].get<double>()),
                      ok ? io::fmt("%.1f", row["rotation_deg"].get<double>()) : "–",
                      io::fmt("%.1f", row["paper_rotation_deg"].get<double>()),
                      ok ? io::fmt("%.2f", row["translation_mm"].get<double>()) : "–",
                      io::fmt("%.2f", row["paper_translation_mm"].get<double>()),
                      row["note"].get<std::string>()});
    }
    doc.table({"object", "size", "rotation [°]", "paper", "translation [mm]", "paper", "note"},
              rows);
    render_trend(j, doc, results);
    if (any_simulated(j))
      doc.image(kPng,
                "In-hand rotation per palm step: rotation, translation, contact normal forces "
                "and compliant base angles of the simulated spheres");
    results["inhand"] = j;
  }
};

}  // namespace

std::unique_ptr<Section> inhand_section() {
  return std::make_unique<InHand>();
}

}  // namespace foldhand::studies::sections
