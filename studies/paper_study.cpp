#include "studies/paper_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "model/export/export_hand.hpp"
#include "model/grasp/grasp_configuration.hpp"
#include "model/grasp/grasp_workspace.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/inhand/inhand_applicability.hpp"
#include "model/inhand/inhand_plot.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/gnuplot.hpp"
#include "model/io/sha256.hpp"
#include "model/io/version.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/palm_table.hpp"
#include "model/plot/hand_figure.hpp"
#include "model/workspace/workspace_export.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"
#include "studies/report_document.hpp"
#include "studies/staged_folder.hpp"
#include "studies/table1/table1.hpp"

namespace foldhand::studies {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr double kRadToDeg = 180.0 / M_PI;

// A finished section's result, stored under a key that changes with anything it depends on.
class SectionCache {
 public:
  explicit SectionCache(std::string dir) : dir_(std::move(dir)) { io::make_directories(dir_); }
  bool load(const std::string& name, const std::string& key, Json& out) const {
    const std::string p = path(name);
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
  void store(const std::string& name, const std::string& key, const Json& result) const {
    Json j;
    j["key"] = key;
    j["result"] = result;
    io::write_file_atomic(path(name), j.dump());
  }

 private:
  std::string path(const std::string& name) const { return dir_ + "/" + name + ".json"; }
  std::string dir_;
};

void progress(const std::string& msg) {
  std::cerr << "foldhand study paper: " << msg << std::endl;
}

std::string cm3(double m3, double se) {
  return format("%.1f ± %.1f", m3 * 1e6, se * 1e6);
}

}  // namespace

std::string run_paper_study(const StudyInput& in, const PaperStudyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything is written into DIR.partial and swapped into DIR at the end: a failed or killed
  // run leaves no half-written DIR, and the next run resumes from DIR.partial's cache.
  StagedFolder folder(options.out_dir);
  PaperStudyOptions opt = options;
  opt.out_dir = folder.path();
  const SectionCache cache(opt.out_dir + "/cache");
  const bool folds = model::palm_folds(in.hand);
  const std::string no_fold_reason = model::palm_fold_refusal(in.hand);
  const uint64_t samples =
      opt.workspace_samples ? opt.workspace_samples : (opt.quick ? (1u << 12) : (1u << 18));
  const std::string base_key = std::string(kVersion) + "|" + in.hand_sha256;
  Json results;
  results["version"] = kVersion;
  results["hand_file"] = in.hand_source;
  results["hand_sha256"] = in.hand_sha256;

  // One 65-row fold table for every folding computation of the study (workspace, Table I,
  // Fig. 3e), solved only when a section is not cached.
  std::optional<model::PalmTable> fold_table;
  const auto table = [&]() -> const model::PalmTable& {
    if (!fold_table) {
      progress("palm fold table (65 rows) ...");
      fold_table = model::palm_fold_table(in.hand, 65);
    }
    return *fold_table;
  };

  ReportDocument doc;
  doc.heading(1, "Folding Hand: paper study");
  doc.paragraph("Hand **" + in.hand.name + "** (`" + in.hand_source + "`, canonical sha256 `" +
                in.hand_sha256 + "`), foldhand " + kVersion +
                ". Units: lengths in mm, volumes in cm³, angles in degrees (computed in SI).");

  // ---- The hand itself, first: what every number below is about (model/plot/) ----
  {
    const std::string key = base_key + "|hand_figure";
    const std::string png = "hand.png";
    Json j;
    if (cache.load("hand_figure", key, j) && fs::exists(opt.out_dir + "/" + png)) {
      progress("hand figure: cached");
    } else {
      progress("hand figure ...");
      model::plot::HandFigureOptions ho;
      if (folds) ho.palm_table = &table();
      model::plot::plot_hand(in.hand, opt.out_dir + "/" + png, ho);
      j = {{"png", png}};
      cache.store("hand_figure", key, j);
    }
    doc.image(png,
              "The hand studied: palm frames, fingers extended with the palm adducted (dashed) and "
              "at half of every joint's range, half the base range and half the fold travel "
              "(solid), mounts, fan axis and compliant-base axes, in three orthographic views and "
              "one perspective");
  }

  // ---- Reachable workspace, Fig. 3b–d ----
  doc.heading(2, "Reachable workspace (Fig. 3b–d)");
  doc.paragraph(format(
      "Monte Carlo over every finger's joints (flexion, compliant base, palm-servo angle as the "
      "state allows), %llu scrambled-Sobol' samples per finger in %d independent replicates, seed "
      "%llu. Fingertip positions; the hand's set is the union of the fingers'. Volumes by "
      "Quickhull (convex hull, the paper's estimator) and by 2 mm voxel occupancy; ± is one "
      "standard error over the replicates.",
      static_cast<unsigned long long>(samples), opt.replicates,
      static_cast<unsigned long long>(opt.seed)));
  std::vector<std::vector<std::string>> vol_rows;
  Json ws_json = Json::object();
  std::vector<double> hull_by_state;
  std::vector<double> se_by_state;
  std::vector<const char*> states = {"fixed", "compliant"};
  if (folds) states.push_back("folding");
  for (const char* state : states) {
    const std::string key =
        base_key + format("|ws|%s|%llu|%llu|%d", state, static_cast<unsigned long long>(samples),
                          static_cast<unsigned long long>(opt.seed), opt.replicates);
    const std::string png = std::string("workspace_") + state + ".png";
    Json j;
    if (cache.load(std::string("workspace_") + state, key, j) &&
        fs::exists(opt.out_dir + "/" + png)) {
      progress(std::string("workspace ") + state + ": cached");
    } else {
      progress(std::string("workspace ") + state + " ...");
      model::WorkspaceOptions w;
      w.state = model::parse_hand_state(state);
      w.samples = samples;
      w.seed = opt.seed;
      w.replicates = opt.replicates;
      w.keep_points = true;
      const auto r = model::reachable_workspace(
          in.hand, w, w.state == model::HandState::kFolding ? &table() : nullptr);
      model::plot_workspace(&in.hand, r, opt.out_dir + "/" + png,
                            std::string("Reachable workspace, ") + state);
      j = model::workspace_to_json(r, {in.hand_source, in.hand_sha256});
      cache.store(std::string("workspace_") + state, key, j);
    }
    ws_json[state] = j;
    hull_by_state.push_back(j["hull_volume_m3"].get<double>());
    se_by_state.push_back(j["hull_volume_se_m3"].get<double>());
    vol_rows.push_back({state, cm3(j["hull_volume_m3"], j["hull_volume_se_m3"]),
                        cm3(j["voxel_volume_m3"], j["voxel_volume_se_m3"])});
  }
  if (!folds) vol_rows.push_back({"folding", "n/a: " + no_fold_reason, "n/a"});
  doc.table({"state", "hull volume [cm³]", "voxel volume [cm³]"}, vol_rows);
  // Each step decided against two standard errors of both states; a smaller step within the
  // noise leaves the claim undetermined rather than refuted.
  bool up = true, down = false;
  for (size_t k = 0; k + 1 < hull_by_state.size(); ++k) {
    const double lo = hull_by_state[k], hi = hull_by_state[k + 1];
    const double m = 2 * (se_by_state[k] + se_by_state[k + 1]);
    up = up && hi - lo > m;
    down = down || lo - hi > m;
  }
  const char* grows_verdict = up ? "holds" : (down ? "does not hold" : "undetermined");
  doc.paragraph(std::string("Paper's claim (Fig. 3): the reachable volume grows from fixed palm → "
                            "compliant base") +
                (folds ? " → folding palm with compliant base" : "") + ". **" + grows_verdict +
                "** here (each step larger than two standard errors of both states" +
                (folds ? "" : "; the folding state is n/a: " + no_fold_reason) + ").");
  for (const char* state : states)
    doc.image(std::string("workspace_") + state + ".png",
              std::string("Reachable workspace, ") + state);
  results["workspace"] = ws_json;
  results["workspace_grows_fixed_compliant_folding"] = grows_verdict;

  // ---- Palm fold table ----
  doc.heading(2, "Palm fold table (Sec. II.B, Eq. 9 geometry)");
  if (!folds) {
    doc.paragraph("Not applicable: " + no_fold_reason + ".");
    results["palm"] = {{"applicable", false}, {"reason", no_fold_reason}};
  } else {
    const int rows = 11;
    const std::string key = base_key + format("|palm|%d", rows);
    Json j;
    if (cache.load("palm", key, j)) {
      progress("palm table: cached");
    } else {
      progress("palm table ...");
      const model::PalmTable t = model::palm_fold_table(in.hand, rows);
      j["full_release_mm"] = t.full_release_m * 1e3;
      j["rows"] = Json::array();
      for (const auto& r : t.rows) {
        Json row;
        row["servo_angle_deg"] = r.servo_angle_rad * kRadToDeg;
        row["tendon_release_mm"] = r.tendon_release_m * 1e3;
        for (size_t k = 0; k < in.hand.palm.frames.size(); ++k)
          row["frame_angles_deg"][in.hand.palm.frames[k].name] = r.frame_angles_rad[k] * kRadToDeg;
        for (size_t k = 0; k < in.hand.palm.tendons.size(); ++k)
          row["tendon_tension_n"][in.hand.palm.tendons[k].name] = r.tendon_tension_n[k];
        row["servo_torque_nm"] = r.servo_torque_nm;
        j["rows"].push_back(row);
      }
      cache.store("palm", key, j);
    }
    doc.paragraph(format(
        "Quasi-static equilibrium of the frames (torsion-spring energy minimised subject to both "
        "tendons' lengths and the stops, Ipopt with Jet derivatives). Full release %.2f mm of "
        "tendon. Angles are each frame's abduction from the adducted pose.",
        j["full_release_mm"].get<double>()));
    std::vector<std::string> header = {"servo [°]", "release [mm]"};
    for (const auto& f : in.hand.palm.frames)
      if (f.side != 0) header.push_back(f.name + " [°]");
    for (const auto& t : in.hand.palm.tendons) header.push_back("T " + t.name + " [N]");
    header.push_back("servo torque [N·m]");
    std::vector<std::vector<std::string>> rows_txt;
    for (const auto& r : j["rows"]) {
      std::vector<std::string> row = {format("%.1f", r["servo_angle_deg"].get<double>()),
                                      format("%.2f", r["tendon_release_mm"].get<double>())};
      for (const auto& f : in.hand.palm.frames)
        if (f.side != 0) row.push_back(format("%.1f", r["frame_angles_deg"][f.name].get<double>()));
      for (const auto& t : in.hand.palm.tendons)
        row.push_back(format("%.2f", r["tendon_tension_n"][t.name].get<double>()));
      row.push_back(format("%.4f", r["servo_torque_nm"].get<double>()));
      rows_txt.push_back(row);
    }
    doc.table(header, rows_txt);
    results["palm"] = j;
  }

  // ---- Table I: grasp metrics per configuration, U and F (studies/table1/) ----
  // Only 0.02–0.25 % of sampled postures are grasp instances (fewest in the five-finger U cell),
  // so quick takes 2^17 postures per cell: on the default hand every cell then has its 20
  // instances and each trend comparison is decided (measured: all five trends decided). The
  // default 2^19 halves the standard errors.
  const uint64_t grasp_samples =
      opt.grasp_samples ? opt.grasp_samples : (opt.quick ? (1u << 17) : (1u << 19));
  doc.heading(2, "Grasp capability: Table I");
  {
    Table1Options t1;
    t1.grasp.samples = grasp_samples;
    t1.grasp.seed = opt.seed;
    const std::string key =
        base_key + format("|table1|%llu|%llu|%llu", static_cast<unsigned long long>(grasp_samples),
                          static_cast<unsigned long long>(opt.seed),
                          static_cast<unsigned long long>(t1.min_instances));
    Json j;
    if (cache.load("table1", key, j)) {
      progress("Table I: cached");
    } else {
      t1.progress = [](const std::string& cell) { progress("Table I " + cell + " ..."); };
      j = table1_json(compute_table1(in.hand, t1, folds ? &table() : nullptr));
      cache.store("table1", key, j);
    }
    doc.paragraph(format(
        "%llu postures per cell (seed %llu), nominal tendon tension 5 N, μ = %.2f; an instance is "
        "a posture where every finger of Ω touches and the wrench balance is achievable in the "
        "friction cones. G in metres. ± is one standard error (η: over %d replicates; MSSV, MVM: "
        "of the mean over the instances). The paper's configurations are matched by finger name "
        "(1 thumb, 2 index, 3 middle, 4 ring, 5 little); rows this hand cannot have are n/a. A "
        "trend comparison counts only between cells with at least %llu instances whose "
        "difference exceeds two standard errors; otherwise the trend is undetermined. Paper "
        "values from Table I.",
        static_cast<unsigned long long>(grasp_samples), static_cast<unsigned long long>(opt.seed),
        in.hand.contact.friction_mu, t1.grasp.replicates,
        static_cast<unsigned long long>(j["min_instances"].get<uint64_t>())));
    doc.table(table1_table_header(), table1_table_rows(j));
    doc.paragraph(table1_trends_markdown(j));
    results["table1"] = j["rows"];
    results["table1_trends"] = j["trends"];
  }

  // ---- Grasping workspace, Fig. 3e ----
  doc.heading(2, "Grasping workspace (Fig. 3e)");
  {
    const std::string key =
        base_key + format("|fig3e|%llu|%llu", static_cast<unsigned long long>(grasp_samples),
                          static_cast<unsigned long long>(opt.seed));
    const std::string png = "grasping_workspace.png";
    Json j;
    if (cache.load("fig3e", key, j) &&
        (j["points"].get<uint64_t>() == 0 || fs::exists(opt.out_dir + "/" + png))) {
      progress("Fig. 3e: cached");
    } else {
      progress("Fig. 3e grasping workspace ...");
      model::grasp::GraspConfiguration cfg;
      for (size_t i = 0; i < in.hand.fingers.size(); ++i)
        cfg.fingers.push_back(static_cast<int>(i));
      cfg.palm = folds ? model::grasp::PalmMode::kFolding : model::grasp::PalmMode::kAdducted;
      model::grasp::GraspOptions go;
      go.samples = grasp_samples;
      go.seed = opt.seed;
      go.keep_points = true;
      const auto r = model::grasp::grasp_analysis(in.hand, cfg, go, folds ? &table() : nullptr);
      // No instance, no figure (nothing to draw): the paragraph says so.
      if (r.grasp_points.empty())
        fs::remove(opt.out_dir + "/" + png);
      else
        model::plot::plot_grasp_workspace(
            in.hand, r.grasp_points, opt.out_dir + "/" + png,
            format("Grasping workspace P (Eq. 2), all fingers, %s palm: %llu instances, hull %.1f "
                   "cm^3, eta = %.3f",
                   folds ? "folding" : "fixed", static_cast<unsigned long long>(r.instances),
                   r.grasp_hull_m3 * 1e6, r.eta));
      j = {{"config", cfg.fingers.size()},
           {"instances", r.instances},
           {"points", r.grasp_points.size()},
           {"grasp_hull_m3", r.grasp_hull_m3},
           {"reach_hull_m3", r.reach_hull_m3},
           {"eta", r.eta},
           {"eta_se", r.eta_se}};
      cache.store("fig3e", key, j);
    }
    doc.paragraph(format(
        "Every finger, %s and compliant bases, %llu postures (seed %llu): the contact "
        "points of the %llu grasp instances, %.1f cm³ by Quickhull against %.1f cm³ for all "
        "contact candidates (η = %.3f ± %.3f).",
        folds ? "folding palm" : "fixed palm", static_cast<unsigned long long>(grasp_samples),
        static_cast<unsigned long long>(opt.seed),
        static_cast<unsigned long long>(j["instances"].get<uint64_t>()),
        j["grasp_hull_m3"].get<double>() * 1e6, j["reach_hull_m3"].get<double>() * 1e6,
        j["eta"].get<double>(), j["eta_se"].get<double>()));
    if (j["points"].get<uint64_t>() > 0)
      doc.image(png, "Grasping workspace of the all-finger configuration (Fig. 3e style)");
    else
      doc.paragraph(
          "No posture of the sample is a grasp instance, so there is nothing to plot; "
          "more postures (--grasp-samples) may find some.");
    results["grasping_workspace"] = j;
  }

  // ---- Grasp benchmark, Sec. IV.A and Table II, simulated in MuJoCo (studies/benchmark/) ----
  doc.heading(2, "Grasp benchmark: Table II (MuJoCo)");
  {
    namespace bm = benchmark;
    bm::GraspBenchmarkOptions bo;
    // Quick: the short protocol (1 s windows) and one run a cell; default: the paper's 2 s
    // windows, three perturbed repeats, and every run's plot, trace and scene in table2/.
    if (opt.quick) {
      bo.protocol = bm::GraspProtocol::quick();
      bo.repeats = 1;
    }
    bo.seed = opt.seed;
    bo.keep_traces = !opt.quick;
    const std::string key = base_key + format("|table2|%d|%d|%llu", opt.quick ? 1 : 0, bo.repeats,
                                              static_cast<unsigned long long>(bo.seed));
    Json j;
    if (cache.load("table2", key, j) &&
        (opt.quick || fs::exists(opt.out_dir + "/table2/table2.json"))) {
      progress("Table II benchmark: cached");
    } else {
      progress("Table II benchmark (MuJoCo) ...");
      bo.progress = [](const std::string& cell) { progress("Table II " + cell + " ..."); };
      const bm::GraspBenchmarkResult r = bm::run_grasp_benchmark(in.hand, bo);
      if (!opt.quick)
        bm::write_benchmark(r, opt.out_dir + "/table2",
                            {{"version", kVersion},
                             {"hand_file", in.hand_source},
                             {"hand_sha256", in.hand_sha256}});
      j = bm::score_table_json(r);
      cache.store("table2", key, j);
    }
    doc.paragraph(format(
        "Each configuration grasps each object, lifts it, then the wrist shakes it about x and "
        "about y (Sec. IV.A after Jamone et al.); 2 points a stage held still, 0 dropped or "
        "shaken violently, 1 in between; mean of %d run%s with perturbed start poses (seed "
        "%llu)%s. Cells `simulated (paper)`; the protocol, its thresholds and the contact "
        "parameters are estimates stated in studies/benchmark/README.md%s.",
        bo.repeats, bo.repeats == 1 ? "" : "s", static_cast<unsigned long long>(bo.seed),
        opt.quick ? ", short protocol (1 s windows instead of 2 s)" : "",
        opt.quick ? "" : "; every run's plot, trace and MuJoCo scene are in `table2/`"));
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
            c["paper"].is_null() ? "/" : format("%.0f", c["paper"].get<double>());
        if (c["score"].is_null()) {
          row.push_back("n/a (" + paper + ")");
          const std::string why = c.value("not_applicable", "");
          if (!why.empty() && std::find(reasons.begin(), reasons.end(), why) == reasons.end())
            reasons.push_back(why);
          continue;
        }
        row.push_back(format("%.2g (%s)", c["score"].get<double>(), paper.c_str()));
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
    std::string note = format(
        "%d of %d cells with a published score are within 1 point of it. The paper's claim that "
        "palm extension raises the score: F above U in %d (configuration, object) pairs, below "
        "in %d, equal in the rest.",
        within1, compared, f_above, f_below);
    for (const auto& why : reasons) note += " n/a: " + why + ".";
    doc.paragraph(note);
    results["table2"] = j;
  }

  // ---- In-hand rotation, Sec. III.C and Table III ----
  doc.heading(2, "In-hand rotation (Sec. III.C, Table III)");
  if (const std::string why = model::inhand::inhand_not_applicable(in.hand); !why.empty()) {
    doc.paragraph("Not applicable to this hand: " + why + ".");
    results["inhand"] = {{"applicable", false}, {"reason", why}};
  } else {
    const std::string key = base_key + "|inhand|10";
    const std::string png = "inhand.png";
    Json j;
    auto any_simulated = [](const Json& rows) {
      for (const auto& r : rows)
        if (r["simulated"].get<bool>()) return true;
      return false;
    };
    if (cache.load("inhand", key, j) &&
        (!any_simulated(j) || fs::exists(opt.out_dir + "/" + png))) {
      progress("in-hand rotation: cached");
    } else {
      progress("in-hand rotation (Table III objects) ...");
      model::inhand::InHandOptions io;  // 10 palm steps, the hand's control gains
      j = Json::array();
      const auto table3 = model::inhand::inhand_table3(in.hand, io);
      std::vector<model::inhand::InHandPlotSeries> series;
      for (const auto& r : table3)
        if (r.simulated)
          series.push_back(
              {model::inhand::inhand_series_label(r.object, r.steps, r.completed), r.steps});
      if (!series.empty())
        model::inhand::plot_inhand(series, opt.out_dir + "/" + png,
                                   "In-hand rotation of the Table III spheres, " + in.hand.name);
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
      cache.store("inhand", key, j);
    }
    doc.paragraph(
        "Ω = (1,2,3) holding a sphere while the palm steps from adducted to abducted in 10 steps; "
        "thumb force by the PD loop through the sensor model, index and middle position-"
        "controlled (their servos fixed, their joints complying as underactuated fingers) on "
        "their compliant bases (model/inhand/README.md). Paper: Table III.");
    std::vector<std::vector<std::string>> rows;
    bool all = true;
    for (const auto& r : j) {
      const bool ok = r["simulated"].get<bool>();
      all = all && ok && r["completed"].get<bool>();
      rows.push_back(
          {r["object"].get<std::string>(),
           format("%.0f mm, %.0f g", r["diameter_mm"].get<double>(), r["mass_g"].get<double>()),
           ok ? format("%.1f", r["rotation_deg"].get<double>()) : "–",
           format("%.1f", r["paper_rotation_deg"].get<double>()),
           ok ? format("%.2f", r["translation_mm"].get<double>()) : "–",
           format("%.2f", r["paper_translation_mm"].get<double>()), r["note"].get<std::string>()});
    }
    doc.table({"object", "size", "rotation [°]", "paper", "translation [mm]", "paper", "note"},
              rows);
    if (all && j.size() == 3) {
      const bool falls = j[0]["rotation_deg"] > j[1]["rotation_deg"] &&
                         j[1]["rotation_deg"] > j[2]["rotation_deg"];
      const bool grows = j[0]["translation_mm"] < j[1]["translation_mm"] &&
                         j[1]["translation_mm"] < j[2]["translation_mm"];
      doc.paragraph(std::string("Paper's trend: rotation falls with object size — **") +
                    (falls ? "holds" : "does not hold") + "**; translation grows — **" +
                    (grows ? "holds" : "does not hold") + "**.");
      results["inhand_rotation_falls_with_size"] = falls;
      results["inhand_translation_grows_with_size"] = grows;
    } else {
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
    if (any_simulated(j))
      doc.image(png,
                "In-hand rotation per palm step: rotation, translation, contact normal forces "
                "and compliant base angles of the simulated spheres");
    results["inhand"] = j;
  }

  // ---- The hand itself, for the tools a lab already has (model/export/) ----
  doc.heading(2, "Model files");
  {
    namespace ex = model::exporting;
    const std::string key = base_key + "|model_files";
    Json j;
    const bool have = fs::exists(opt.out_dir + "/hand.yaml") &&
                      fs::exists(opt.out_dir + "/hand.urdf") &&
                      fs::exists(opt.out_dir + "/hand.mjcf.xml");
    if (have && cache.load("model_files", key, j)) {
      progress("model files: cached");
    } else {
      auto file = [&](ex::ExportFormat f) {
        return ex::export_hand(in.hand, f, in.hand_source, in.hand_sha256, {},
                               folds ? &table() : nullptr);
      };
      const ex::ExportedHand mjcf = file(ex::ExportFormat::kMjcf);
      io::write_file_atomic(opt.out_dir + "/hand.yaml", model::hand_to_yaml(in.hand));
      io::write_file_atomic(opt.out_dir + "/hand.urdf", file(ex::ExportFormat::kUrdf).text);
      io::write_file_atomic(opt.out_dir + "/hand.mjcf.xml", mjcf.text);
      j = {{"mjcf_warning", mjcf.warning}};
      cache.store("model_files", key, j);
    }
    const std::string warning = j["mjcf_warning"].get<std::string>();
    doc.paragraph(
        "The hand this report is about: `hand.yaml` (canonical, its sha256 the one below), "
        "`hand.urdf` (ROS: RViz, MoveIt, Gazebo) and `hand.mjcf.xml` (MuJoCo: springs, tendons, "
        "servos" +
        (warning.empty() ? std::string(", the palm folding with its one servo") : "; " + warning) +
        "), as `foldhand hand export` writes them (model/export/README.md).");
  }

  // ---- Provenance ----
  // No clock reading goes into the report: the same inputs give the same bytes whether the study
  // ran at once or was stopped and resumed (the wall time is on stderr).
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  doc.heading(2, "Provenance");
  doc.table({"item", "value"}, {{"foldhand version", kVersion},
                                {"hand", in.hand_source},
                                {"hand sha256 (canonical YAML)", in.hand_sha256},
                                {"seed", std::to_string(opt.seed)},
                                {"workspace samples per finger", std::to_string(samples)},
                                {"replicates", std::to_string(opt.replicates)},
                                {"grasp postures per Table I cell", std::to_string(grasp_samples)},
                                {"mode", opt.quick ? "quick" : "default"}});
  results["seed"] = opt.seed;
  results["workspace_samples"] = samples;
  results["replicates"] = opt.replicates;

  io::write_file_atomic(opt.out_dir + "/report.md", doc.markdown());
  io::write_file_atomic(opt.out_dir + "/report.html", doc.html("Folding Hand: paper study"));
  io::write_file_atomic(opt.out_dir + "/results.json", results.dump(2) + "\n");
  folder.commit();
  const std::string md = folder.final_path() + "/report.md";
  progress(format("done in %.1f s: %s", secs, md.c_str()));
  return md;
}

}  // namespace foldhand::studies
