// In-hand rotation, Sec. III.C and Table III: the three spheres simulated through the palm's travel
// (model/inhand/), beside the paper's rotation and translation, and its trend with object size.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "model/inhand/inhand_applicability.hpp"
#include "model/inhand/inhand_plot.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/inhand/rotation_centre.hpp"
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
          {model::inhand::inhand_series_label(r.object, r.completed, r.lost_past_palm_fraction),
           r.steps, r.path});
  if (!series.empty())
    model::inhand::plot_inhand(series, ctx.file(kPng),
                               "In-hand rotation of the Table III spheres, " + hand.name);
  for (const auto& r : table3) {
    // Where the last equilibrium's turn is centred (rotation_centre.hpp): the mechanism's figure.
    Json centre = nullptr;
    if (r.simulated && r.steps.size() >= 2) {
      const auto& a = r.steps.front();
      const auto& b = r.steps.back();
      const model::inhand::PlanarRotationCentre c = model::inhand::planar_rotation_centre(
          a.center_m, b.center_m, b.rotation_rad - a.rotation_rad);
      if (c.defined)
        centre = {{"point_mm", {c.point_m.x() * 1e3, c.point_m.y() * 1e3}},
                  {"from_object_mm", c.from_object_m * 1e3},
                  {"from_fan_axis_mm", c.from_fan_axis_m * 1e3},
                  {"object_from_fan_axis_mm", a.center_m.head<2>().norm() * 1e3}};
    }
    // Every palm sub-step the grasp held, for the trend at a common point: a grasp lost between
    // recorded steps still has figures there (on the built-in hand the 65 mm sphere is held to
    // 9.8 % of the travel, short of the first step at 10 %).
    Json path = Json::array();
    for (const auto& pt : r.path)
      path.push_back({{"palm_fraction", pt.palm_fraction},
                      {"rotation_deg", pt.rotation_rad * kRadToDeg},
                      {"translation_mm", pt.translation_norm_m * 1e3}});
    j.push_back(
        {{"object", r.name},
         {"diameter_mm", r.object.diameter_m * 1e3},
         {"mass_g", r.object.mass_kg * 1e3},
         {"simulated", r.simulated},
         {"completed", r.completed},
         {"steps_held", r.steps.empty() ? 0 : static_cast<int>(r.steps.size()) - 1},
         {"rotation_deg", r.rotation_rad * kRadToDeg},
         {"translation_mm", r.translation_m * 1e3},
         {"max_residual_n", r.max_residual_n},
         {"paper_rotation_deg", r.paper_rotation_rad * kRadToDeg},
         {"paper_translation_mm", r.paper_translation_m * 1e3},
         {"rotation_centre", centre},
         {"path", path},
         {"paper_rotation_radius_mm",
          model::inhand::rotation_radius_m(r.paper_rotation_rad, r.paper_translation_m) * 1e3},
         {"note", r.note}});
  }
  return j;
}

// What the simulated turns are centred on, beside what the paper's figures imply: a rigid turn by
// α that moves the centre by t is a turn about a point t / (2 sin(α/2)) from it.
void render_mechanism(const Json& j, ReportDocument& doc) {
  std::vector<std::vector<std::string>> rows;
  int centred = 0, near_axis = 0;
  for (const auto& row : j) {
    const Json c = row.value("rotation_centre", Json());
    if (!c.is_null()) {
      ++centred;
      if (c["from_fan_axis_mm"].get<double>() < c["from_object_mm"].get<double>()) ++near_axis;
    }
    rows.push_back(
        {row["object"].get<std::string>(),
         c.is_null() ? "–" : io::fmt("%.1f", c["from_object_mm"].get<double>()),
         io::fmt("%.1f", row["paper_rotation_radius_mm"].get<double>()),
         c.is_null() ? "–" : io::fmt("%.1f", c["from_fan_axis_mm"].get<double>()),
         c.is_null() ? "–" : io::fmt("%.1f", c["object_from_fan_axis_mm"].get<double>())});
  }
  if (centred == 0) return;  // no simulated turn to centre
  std::string text =
      "Where each turn is centred (model/inhand/rotation_centre.hpp), from the lift-off to the "
      "last equilibrium: in the palm plane a turn by α that moves the object's centre by t is a "
      "turn about one point, t / (2 sin(α/2)) from the centre. The paper's figures put that "
      "point close to the 65 mm object (a turn about the object itself) and further out for the "
      "larger ones.";
  if (near_axis == centred)
    text +=
        " Here every simulated turn is centred nearer the fan's axis than the object: the "
        "sticking pads of the thumb and index, whose frames the fan turns about that axis, carry "
        "the sphere with them, and the middle finger on the fixed frame follows only on its "
        "compliant base.";
  doc.paragraph(text);
  doc.table({"object", "turn centre from the object [mm]", "paper's figures imply [mm]",
             "turn centre from the fan axis [mm]", "object from the fan axis [mm]"},
            rows);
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
    render_mechanism(j, doc);
    return;
  }
  // Not every run reached the end: the trend among the grasped objects at the furthest palm
  // sub-step all of them held, which is as far as their figures are comparable.
  std::vector<const Json*> held;
  for (const auto& r : j)
    if (r["simulated"].get<bool>() && r.contains("path") && r["path"].size() >= 2)
      held.push_back(&r);
  std::string text =
      "Not every object could be simulated to the end on this hand (see the notes), so Table "
      "III's trend (rotation falls and translation grows with size) is not checked over the "
      "whole travel.";
  if (held.size() >= 2) {
    size_t common = SIZE_MAX;
    for (const Json* r : held) common = std::min(common, (*r)["path"].size() - 1);
    bool falls = true, grows = true;
    std::string figures;
    for (size_t i = 0; i < held.size(); ++i) {
      const Json& at = (*held[i])["path"][common];
      if (i > 0) {
        const Json& prev = (*held[i - 1])["path"][common];
        falls = falls && std::abs(at["rotation_deg"].get<double>()) <
                             std::abs(prev["rotation_deg"].get<double>());
        grows = grows && at["translation_mm"].get<double>() > prev["translation_mm"].get<double>();
        figures += "; ";
      }
      figures +=
          io::fmt("%.0f mm: %.1f° / %.2f mm", (*held[i])["diameter_mm"].get<double>(),
                  std::abs(at["rotation_deg"].get<double>()), at["translation_mm"].get<double>());
    }
    const double fraction = (*held[0])["path"][common]["palm_fraction"].get<double>();
    text += io::fmt(
        " Among the %d grasped objects, at palm fraction %.3f (the furthest palm sub-step all of "
        "them held): ",
        static_cast<int>(held.size()), fraction);
    text += figures + ". Rotation falls with size — **" + (falls ? "holds" : "does not hold") +
            "**; translation grows — **" + (grows ? "holds" : "does not hold") + "** (" +
            std::to_string(j.size() - held.size()) + " of " + std::to_string(j.size()) +
            " objects not compared).";
    results["inhand_partial_trend"] = {{"palm_fraction", fraction},
                                       {"objects", held.size()},
                                       {"rotation_falls_with_size", falls},
                                       {"translation_grows_with_size", grows}};
  }
  doc.paragraph(text);
  render_mechanism(j, doc);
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
    s.key = ctx.key({"inhand", "10", "substep-path"});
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
      // A grasp lost within the first palm step has no figure to set beside the paper's (its
      // 0° / 0 mm would read as a measured turn); the note says where it was lost.
      const bool ok = row["simulated"].get<bool>() && row["steps_held"].get<int>() >= 1;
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
