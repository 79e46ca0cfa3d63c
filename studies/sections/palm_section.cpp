// Palm fold table (Sec. II.B, Eq. 9 geometry): an 11-row table of the frames' equilibrium, n/a on
// a palm that does not fold.
#include "model/io/text_format.hpp"
#include "studies/sections/section.hpp"

namespace foldhand::studies::sections {
namespace {

constexpr int kRows = 11;
const char* const kHeading = "Palm fold table (Sec. II.B, Eq. 9 geometry)";

Json palm_json(const model::Hand& hand, const model::PalmTable& t) {
  Json j;
  j["full_release_mm"] = t.full_release_m * 1e3;
  j["rows"] = Json::array();
  for (const auto& r : t.rows) {
    Json row;
    row["servo_angle_deg"] = r.servo_angle_rad * kRadToDeg;
    row["tendon_release_mm"] = r.tendon_release_m * 1e3;
    for (size_t k = 0; k < hand.palm.frames.size(); ++k)
      row["frame_angles_deg"][hand.palm.frames[k].name] = r.frame_angles_rad[k] * kRadToDeg;
    for (size_t k = 0; k < hand.palm.tendons.size(); ++k)
      row["tendon_tension_n"][hand.palm.tendons[k].name] = r.tendon_tension_n[k];
    row["servo_torque_nm"] = r.servo_torque_nm;
    j["rows"].push_back(row);
  }
  return j;
}

class PalmTableSection : public Section {
 public:
  std::string name() const override { return "palm"; }
  std::string not_applicable(const StudyContext& ctx) const override { return ctx.no_fold_reason; }
  std::vector<Step> steps(const StudyContext& ctx) const override {
    Step s;
    s.cache_name = "palm";
    s.label = "palm table";
    s.key = ctx.key({"palm", std::to_string(kRows)});
    s.compute = [&ctx] {
      return palm_json(ctx.in.hand, model::palm_fold_table(ctx.in.hand, kRows));
    };
    return {s};
  }
  void render_not_applicable(const StudyContext&, const std::string& why, ReportDocument& doc,
                             Json& results) const override {
    doc.heading(2, kHeading);
    doc.paragraph("Not applicable: " + why + ".");
    results["palm"] = {{"applicable", false}, {"reason", why}};
  }
  void render(const StudyContext& ctx, const std::vector<Json>& r, ReportDocument& doc,
              Json& results) const override {
    const Json& j = r[0];
    const model::Hand& hand = ctx.in.hand;
    doc.heading(2, kHeading);
    doc.paragraph(io::fmt(
        "Quasi-static equilibrium of the frames (torsion-spring energy minimised subject to both "
        "tendons' lengths and the stops, Ipopt with Jet derivatives). Full release %.2f mm of "
        "tendon. Angles are each frame's abduction from the adducted pose.",
        j["full_release_mm"].get<double>()));
    std::vector<std::string> header = {"servo [°]", "release [mm]"};
    for (const auto& f : hand.palm.frames)
      if (f.side != 0) header.push_back(f.name + " [°]");
    for (const auto& t : hand.palm.tendons) header.push_back("T " + t.name + " [N]");
    header.push_back("servo torque [N·m]");
    std::vector<std::vector<std::string>> rows;
    for (const auto& row_j : j["rows"]) {
      std::vector<std::string> row = {io::fmt("%.1f", row_j["servo_angle_deg"].get<double>()),
                                      io::fmt("%.2f", row_j["tendon_release_mm"].get<double>())};
      for (const auto& f : hand.palm.frames)
        if (f.side != 0)
          row.push_back(io::fmt("%.1f", row_j["frame_angles_deg"][f.name].get<double>()));
      for (const auto& t : hand.palm.tendons)
        row.push_back(io::fmt("%.2f", row_j["tendon_tension_n"][t.name].get<double>()));
      row.push_back(io::fmt("%.4f", row_j["servo_torque_nm"].get<double>()));
      rows.push_back(row);
    }
    doc.table(header, rows);
    results["palm"] = j;
  }
};

}  // namespace

std::unique_ptr<Section> palm_table_section() {
  return std::make_unique<PalmTableSection>();
}

}  // namespace foldhand::studies::sections
