// The benchmark's JSON, markdown and files (grasp_benchmark.hpp).
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <sstream>

#include "model/io/atomic_file.hpp"
#include "model/io/gnuplot.hpp"
#include "model/io/text_format.hpp"
#include "model/util/parallel_for.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"

namespace foldhand::studies::benchmark {
using io::fmt;
namespace {

using model::grasp::PalmMode;
using nlohmann::ordered_json;

// Four decimals are far below every threshold and keep the JSON readable.
double r4(double v) {
  return std::round(v * 1e4) / 1e4;
}

const char* palm_letter(PalmMode p) {
  return p == PalmMode::kAdducted ? "U" : "F";
}

// A file-name form of a cell's run: cube_1-2-4_U_r1.
std::string run_id(const BenchmarkCell& c, int repeat) {
  std::string cfg;
  for (char ch : c.config_label)
    if (std::isalnum(static_cast<unsigned char>(ch)))
      cfg += ch;
    else if (ch == ',')
      cfg += '-';
  return c.object + "_" + cfg + "_" + palm_letter(c.palm) + "_r" + std::to_string(repeat);
}

const BenchmarkCell* find_cell(const GraspBenchmarkResult& r, const std::string& object,
                               const std::string& label, PalmMode p) {
  for (const auto& c : r.cells)
    if (c.object == object && c.config_label == label && c.palm == p) return &c;
  return nullptr;
}

}  // namespace

ordered_json benchmark_json(const GraspBenchmarkResult& r) {
  const GraspBenchmarkOptions& o = r.options;
  ordered_json j;
  j["benchmark"] = "Table II (Sec. IV.A, after Jamone et al.) simulated in MuJoCo";
  j["mujoco_version"] = mj_version();
  j["hand"] = r.hand_name;
  j["seed"] = o.seed;
  j["repeats"] = o.repeats;
  const GraspProtocol& p = o.protocol;
  j["protocol"] = {{"timestep_s", p.timestep_s},
                   {"close_s", p.close_s},
                   {"settle_s", p.settle_s},
                   {"lift_mm", r4(p.lift_m * 1e3)},
                   {"lift_s", p.lift_s},
                   {"hold_s", p.hold_s},
                   {"shake_amplitude_deg", r4(p.shake_amplitude_rad * 180 / M_PI)},
                   {"shake_frequency_hz", p.shake_frequency_hz},
                   {"shake_s", p.shake_s},
                   {"rest_s", p.rest_s},
                   {"palm_release_fraction_F", o.palm_release_fraction},
                   {"perturb_mm", o.perturb_mm},
                   {"perturb_yaw_deg", o.perturb_yaw_deg}};
  const ScoreThresholds& t = o.thresholds;
  j["thresholds"] = {{"visible_mm", t.visible_mm}, {"visible_deg", t.visible_deg},
                     {"violent_mm", t.violent_mm}, {"violent_deg", t.violent_deg},
                     {"fall_mm", t.fall_mm},       {"contact_lost_s", t.contact_lost_s}};
  ordered_json objs = ordered_json::array();
  for (const auto& b : r.objects) {
    ordered_json x = {
        {"name", b.name}, {"shape", shape_name(b.shape)}, {"size_mm", r4(b.size_m * 1e3)}};
    if (b.shape == BenchmarkObject::Shape::kCylinder) x["length_mm"] = r4(b.length_m * 1e3);
    x["mass_g"] = r4(b.mass_kg * 1e3);
    if (!b.note.empty()) x["note"] = b.note;
    objs.push_back(x);
  }
  j["objects"] = objs;
  ordered_json cfgs = ordered_json::array();
  for (size_t c = 0; c < r.config_labels.size(); ++c)
    cfgs.push_back({{"label", r.config_labels[c]}, {"fingers", r.config_names[c]}});
  j["configurations"] = cfgs;
  ordered_json cells = ordered_json::array();
  for (const auto& c : r.cells) {
    ordered_json x = {
        {"object", c.object}, {"configuration", c.config_label}, {"palm", palm_letter(c.palm)}};
    x["paper_score"] = c.paper_score ? ordered_json(*c.paper_score) : ordered_json(nullptr);
    if (!c.not_applicable.empty()) {
      x["score"] = nullptr;
      x["not_applicable"] = c.not_applicable;
      cells.push_back(x);
      continue;
    }
    x["score"] = r4(c.mean_score);
    ordered_json runs = ordered_json::array();
    for (const auto& run : c.runs) {
      ordered_json y = {{"repeat", run.repeat},
                        {"hand_offset_mm", {r4(run.offset_x_mm), r4(run.offset_y_mm)}},
                        {"object_yaw_deg", r4(run.yaw_deg)},
                        {"object_start_in_hand_mm",
                         {r4(run.object_center_hand_mm[0]), r4(run.object_center_hand_mm[1]),
                          r4(run.object_center_hand_mm[2])}},
                        {"object_rise_stage1_mm", r4(run.object_rise_stage1_mm)},
                        {"total", run.total}};
      if (run.diverged) y["diverged"] = true;
      ordered_json st = ordered_json::array();
      for (const auto& s : run.stages)
        st.push_back({{"stage", s.name},
                      {"score", s.score},
                      {"max_displacement_mm", r4(s.max_displacement_mm)},
                      {"max_rotation_deg", r4(s.max_rotation_deg)},
                      {"fell", s.fell},
                      {"reason", s.reason}});
      y["stages"] = st;
      runs.push_back(y);
    }
    x["runs"] = runs;
    cells.push_back(x);
  }
  j["cells"] = cells;
  return j;
}

ordered_json score_table_json(const GraspBenchmarkResult& r) {
  ordered_json j;
  j["columns"] = r.config_labels;
  ordered_json rows = ordered_json::array();
  for (const auto& b : r.objects) {
    ordered_json row = {{"object", b.name}};
    ordered_json cells = ordered_json::array();
    for (const auto& label : r.config_labels)
      for (PalmMode p : {PalmMode::kAdducted, PalmMode::kFolding}) {
        const BenchmarkCell* c = find_cell(r, b.name, label, p);
        ordered_json x = {{"configuration", label}, {"palm", palm_letter(p)}};
        x["score"] = c && c->not_applicable.empty() ? ordered_json(r4(c->mean_score))
                                                    : ordered_json(nullptr);
        x["paper"] = c && c->paper_score ? ordered_json(*c->paper_score) : ordered_json(nullptr);
        if (c && !c->not_applicable.empty()) x["not_applicable"] = c->not_applicable;
        cells.push_back(x);
      }
    row["cells"] = cells;
    rows.push_back(row);
  }
  j["rows"] = rows;
  return j;
}

std::string benchmark_markdown(const GraspBenchmarkResult& r) {
  const GraspBenchmarkOptions& o = r.options;
  const GraspProtocol& p = o.protocol;
  const ScoreThresholds& t = o.thresholds;
  std::ostringstream s;
  s << "# Table II in MuJoCo: grasp scores, without (U) and with (F) the folding palm\n\n"
    << "Hand: " << r.hand_name << ". Mean of " << o.repeats << " run(s) per cell, seed " << o.seed
    << "; each cell `simulated (paper)`, 0–6 points (three stages × 2). Paper `/`: not tested "
       "there; `n/a`: this hand cannot have the cell.\n\n";
  s << "| object |";
  for (const auto& l : r.config_labels) s << " " << l << " U | " << l << " F |";
  s << "\n|---|";
  for (size_t k = 0; k < r.config_labels.size(); ++k) s << "---|---|";
  s << "\n";
  int compared = 0, within1 = 0;
  std::map<std::string, std::string> reasons;
  for (const auto& b : r.objects) {
    s << "| " << b.name << " (" << (b.shape == BenchmarkObject::Shape::kCylinder ? "⌀" : "")
      << fmt("%.0f", b.size_m * 1e3)
      << (b.shape == BenchmarkObject::Shape::kCylinder ? " × " + fmt("%.0f", b.length_m * 1e3) : "")
      << " mm, " << fmt("%.0f", b.mass_kg * 1e3) << " g) |";
    for (const auto& label : r.config_labels)
      for (PalmMode pm : {PalmMode::kAdducted, PalmMode::kFolding}) {
        const BenchmarkCell* c = find_cell(r, b.name, label, pm);
        const std::string paper = c && c->paper_score ? fmt("%.0f", *c->paper_score) : "/";
        if (!c || !c->not_applicable.empty()) {
          s << " n/a (" << paper << ") |";
          if (c) reasons[label + " " + palm_letter(pm)] = c->not_applicable;
          continue;
        }
        s << " " << fmt("%.2g", c->mean_score) << " (" << paper << ") |";
        if (c->paper_score) {
          ++compared;
          within1 += std::abs(c->mean_score - *c->paper_score) <= 1.0;
        }
      }
    s << "\n";
  }
  s << "\nCells with a published score: " << compared << "; within 1 point of it: " << within1
    << ".\n";
  for (const auto& [cell, why] : reasons) s << "- n/a " << cell << ": " << why << "\n";
  s << "\n## Protocol (Sec. IV.A after Jamone et al.; [E] where the paper gives no number)\n\n"
    << "- Scene: the hand's MJCF (`foldhand hand export --format mjcf`: tendon servos, the palm "
       "servo and its quartic joint equalities), palm down on a kinematic arm, gravity 9.81 "
       "m/s², timestep "
    << fmt("%g", p.timestep_s * 1e3)
    << " ms, elliptic friction cones (impratio 10), the hand's μ on the object (condim 4, "
       "torsional 0.005 m), the object's contacts stiffer than MuJoCo's default (solref "
    << fmt("%g", p.contact_timeconst_s * 1e3)
    << " ms, 1; solimp 0.95 0.99 0.001; the default 20 ms lets held objects sink and creep) [E]. "
       "The object rests on a table only it touches (the fingers pass through it: the "
       "object placed between the open fingers); a cylinder lies with its axis across the "
       "fingers.\n"
    << "- Placement: in the palm plane at the centroid of the configuration's pads with their "
       "joints at mid-range, ±"
    << fmt("%g", o.perturb_mm) << " mm and yaw ±" << fmt("%g", o.perturb_yaw_deg)
    << "° per repeat (seeded); along the palm normal as close to the palm as the open hand "
       "allows (+1 mm).\n"
    << "- Close: the configuration's flexor servos ramp to the closed end of their tendon range "
       "in "
    << fmt("%g", p.close_s)
    << " s (force saturating at stall), the others stay open; U: palm "
       "servo at the adducted end; F: it releases to "
    << fmt("%g", 100 * o.palm_release_fraction)
    << " % of its travel while the fingers close. Settle " << fmt("%g", p.settle_s) << " s.\n"
    << "- Stage 1 (grasp): lift " << fmt("%g", p.lift_m * 1e3) << " mm in " << fmt("%g", p.lift_s)
    << " s, hold " << fmt("%g", p.hold_s)
    << " s. Stages 2, 3: the wrist (the hand's base "
       "origin) turns ±"
    << fmt("%g", p.shake_amplitude_rad * 180 / M_PI) << "° at " << fmt("%g", p.shake_frequency_hz)
    << " Hz about world x, then y, for " << fmt("%g", p.shake_s) << " s each, then rests "
    << fmt("%g", p.rest_s) << " s [E].\n"
    << "- Score per stage, the object's pose in the hand frame against its pose at the stage's "
       "start: 2 held, moved ≤ "
    << fmt("%g", t.visible_mm) << " mm and ≤ " << fmt("%g", t.visible_deg)
    << "°; 1 held but visibly moved (our middle case, ≤ " << fmt("%g", t.violent_mm) << " mm, ≤ "
    << fmt("%g", t.violent_deg)
    << "°); 0 shaken violently (more) or dropped: no hand contact "
       "for "
    << fmt("%g", t.contact_lost_s) << " s, > " << fmt("%g", t.fall_mm)
    << " mm from its place at the lift, or back on the table [E].\n";
  return s.str();
}

std::string timing_markdown(const GraspBenchmarkResult& r) {
  std::ostringstream s;
  s << "# Grasp benchmark wall time\n\nMuJoCo, each object and configuration a task (tasks side by "
       "side on the threads), "
    << r.options.repeats << " run(s) a cell; total " << fmt("%.1f", r.wall_s)
    << " s (including the hand's export).\n\n"
    << "| object | configuration | palm | runs | wall s | s per run |\n|---|---|---|---|---|---|\n";
  for (const auto& c : r.cells) {
    if (!c.not_applicable.empty()) continue;
    s << "| " << c.object << " | " << c.config_label << " | " << palm_letter(c.palm) << " | "
      << c.runs.size() << " | " << fmt("%.2f", c.wall_s) << " | "
      << fmt("%.2f", c.wall_s / std::max<size_t>(1, c.runs.size())) << " |\n";
  }
  return s.str();
}

// One run's scene and trace; its displacement plot is returned, to be drawn with others.
std::optional<io::PngJob> write_run_files(const BenchmarkCell& c, const RunResult& run,
                                          const std::string& dir, double fall_mm) {
  const std::string id = run_id(c, run.repeat);
  if (!run.scene_xml.empty()) io::write_file_atomic(dir + "/scenes/" + id + ".xml", run.scene_xml);
  if (run.trace.empty()) return std::nullopt;
  std::string dat =
      "# t_s displacement_mm rotation_deg (object in the hand frame, from its "
      "pose at the lift)\n";
  for (const auto& tp : run.trace)
    dat += fmt("%.3f", tp.t_s) + " " + fmt("%.4f", tp.displacement_mm) + " " +
           fmt("%.4f", tp.rotation_deg) + "\n";
  io::write_file_atomic(dir + "/traces/" + id + ".dat", dat);
  std::string script =
      "set title " +
      io::gnuplot_quote(c.object + " " + c.config_label + " " + palm_letter(c.palm) + ", repeat " +
                        std::to_string(run.repeat) + ": " + std::to_string(run.total) + " points") +
      "\nset xlabel 'time (s)'\nset ylabel 'object displacement in the "
      "hand (mm)'\nset y2label 'object rotation in the hand (deg)'\n"
      "set ytics nomirror\nset y2tics\nset key top left\nset grid\n";
  const char* names[3] = {"grasp", "shake x", "shake y"};
  for (int k = 0; k < 3; ++k) {
    const double ts = run.stage_start_s[static_cast<size_t>(k)];
    script += "set arrow from " + fmt("%.3f", ts) + ", graph 0 to " + fmt("%.3f", ts) +
              ", graph 1 nohead dt 2 lc rgb 'gray40'\nset label " +
              io::gnuplot_quote(std::string(names[k]) + ": " +
                                std::to_string(run.stages[static_cast<size_t>(k)].score)) +
              " at " + fmt("%.3f", ts + 0.05) + ", graph 0.95\n";
  }
  script +=
      "plot 'trace.dat' using 1:2 with lines lw 2 title 'displacement (mm)', "
      "'trace.dat' using 1:3 axes x1y2 with lines lw 1 title 'rotation (deg)', " +
      fmt("%g", fall_mm) + " with lines dt 3 lc rgb 'red' title 'dropped beyond'\n";
  return io::PngJob{dir + "/plots/" + id + ".png", script, {{"trace.dat", dat}}, 900, 560};
}

void write_benchmark(const GraspBenchmarkResult& r, const std::string& dir,
                     const ordered_json& provenance) {
  io::make_directories(dir);
  auto with_provenance = [&](const ordered_json& body) {
    ordered_json j = provenance;
    for (const auto& [k, v] : body.items()) j[k] = v;
    return j.dump(2) + "\n";
  };
  // Plots first: a failing gnuplot stops the command before the tables claim a complete run.
  // The runs are split into one contiguous share per thread, each share's plots drawn by one
  // gnuplot process (io::render_pngs: a process a plot paid gnuplot's start-up 96 times in
  // `study paper`, ≈ 5 s of CPU), side by side; every run writes its own files, and the first
  // failure in run order is the one reported.
  std::vector<std::pair<const BenchmarkCell*, const RunResult*>> runs;
  for (const auto& c : r.cells)
    for (const auto& run : c.runs) runs.emplace_back(&c, &run);
  bool scenes = false, traces = false;  // the folders only when something goes in them
  for (const auto& [c, run] : runs)
    scenes = scenes || !run->scene_xml.empty(), traces = traces || !run->trace.empty();
  if (scenes) io::make_directories(dir + "/scenes");
  if (traces) io::make_directories(dir + "/traces");
  if (traces) io::make_directories(dir + "/plots");
  const int threads = std::max(
      1, std::min(model::resolve_threads(r.options.threads), static_cast<int>(runs.size())));
  std::vector<std::exception_ptr> failed(static_cast<size_t>(threads));
  model::parallel_for(threads, threads, [&](int t) {
    try {
      std::vector<io::PngJob> plots;
      const size_t begin = runs.size() * static_cast<size_t>(t) / static_cast<size_t>(threads);
      const size_t end = runs.size() * static_cast<size_t>(t + 1) / static_cast<size_t>(threads);
      for (size_t i = begin; i < end; ++i) {
        std::optional<io::PngJob> plot =
            write_run_files(*runs[i].first, *runs[i].second, dir, r.options.thresholds.fall_mm);
        if (plot) plots.push_back(std::move(*plot));
      }
      io::render_pngs(plots);
    } catch (...) {
      failed[static_cast<size_t>(t)] = std::current_exception();
    }
  });
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  io::write_file_atomic(dir + "/benchmark.json", with_provenance(benchmark_json(r)));
  io::write_file_atomic(dir + "/table2.json", with_provenance(score_table_json(r)));
  io::write_file_atomic(dir + "/table2.md", benchmark_markdown(r));
  io::write_file_atomic(dir + "/timing.md", timing_markdown(r));
}

}  // namespace foldhand::studies::benchmark
