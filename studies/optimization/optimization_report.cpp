// Writing the optimisation's outputs (see optimization_report.hpp).
#include "studies/optimization/optimization_report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "model/hand/hand_parameter.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/gnuplot.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"
#include "optimize/springs/tuner.hpp"
#include "studies/report_document.hpp"

namespace foldhand::studies {
namespace {

using optimize::OptimizationResult;
using optimize::OptimizationSpec;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The finger of a `fingers[NAME].base.spring.rate_nmm_per_rad` path, or -1.
int base_spring_finger(const model::Hand& h, const std::string& path) {
  const std::string head = "fingers[";
  const std::string tail = "].base.spring.rate_nmm_per_rad";
  if (path.rfind(head, 0) != 0 || !ends_with(path, tail)) return -1;
  const std::string id = path.substr(head.size(), path.size() - head.size() - tail.size());
  const int by_name = h.finger_index(id);
  if (by_name >= 0) return by_name;
  size_t i = 0;  // from_chars: an index past size_t is no finger, not an exception
  const auto [end, ec] = std::from_chars(id.data(), id.data() + id.size(), i);
  if (!id.empty() && ec == std::errc() && end == id.data() + id.size() && i < h.fingers.size())
    return static_cast<int>(i);
  return -1;
}

std::string fmt_g(double v) {
  return io::fmt("%.5g", v);
}

// "+0.123 ± 0.045": a gain and its standard error; mean_pm without the sign.
std::string pm(double v, double se) {
  return io::fmt("%+.4g ± %.2g", v, se);
}

std::string mean_pm(double v, double se) {
  return io::fmt("%.4g ± %.2g", v, se);
}

std::string percent(double after, double before) {
  return before != 0 ? io::fmt("%+.1f %%", 100 * (after / before - 1)) : "–";
}

}  // namespace

double seconds_per_evaluation(const OptimizationResult& r) {
  double s = 0;
  int n = 0;
  for (const auto& e : r.history)
    if (e.metrics_evaluated) s += e.seconds, ++n;
  return n > 0 ? s / n : 0;
}

std::string holdout_summary_text(const OptimizationSpec& spec, const OptimizationResult& r) {
  const auto& h = r.holdout;
  std::string out = io::fmt(
      "optimize: %llu postures per evaluation, %.3f s per evaluation (mean of the journalled "
      "evaluations)\n",
      static_cast<unsigned long long>(optimize::postures_per_evaluation(spec)),
      seconds_per_evaluation(r));
  if (!h.error.empty()) return out + "optimize: hold-out re-evaluation failed: " + h.error + "\n";
  out += io::fmt(
      "optimize: gain in sample (seed %llu): objective %+.4g (one-set sd %.2g); out of sample "
      "(%zu independent sets x %llu postures, seeds %llu+0..%zu): %s (combined SE; paired %.2g): "
      "%s\n",
      static_cast<unsigned long long>(spec.sampling.seed), h.objective.in_sample_gain,
      h.objective.one_set_sd, h.seeds.size(), static_cast<unsigned long long>(h.samples_per_set),
      static_cast<unsigned long long>(h.seed), h.seeds.size() - 1,
      pm(h.objective.gain, h.objective.gain_se).c_str(), h.objective.gain_se_paired,
      h.holds ? "holds (> 2 SE)" : "does NOT hold out of sample (≤ 2 SE)");
  for (size_t k = 0; k < h.metrics.size() && k < spec.objective.size(); ++k) {
    const auto& t = h.metrics[k];
    out += io::fmt("optimize:   %s: in sample %+.4g (%s), out of sample %s (%s)\n",
                   optimize::metric_label(spec.objective[k].metric).c_str(), t.in_sample_gain,
                   percent(r.best.metrics[k], r.start.metrics[k]).c_str(),
                   pm(t.gain, t.gain_se).c_str(), percent(t.best_mean, t.start_mean).c_str());
  }
  return out;
}

std::optional<SizingOutcome> size_optimized_hand(const OptimizationSpec& spec,
                                                 const OptimizationResult& r,
                                                 const optimize::MetricFunction& metrics) {
  if (!spec.sizing.enabled) return std::nullopt;
  SizingOutcome out;
  try {
    optimize::sizing::SizingOptions so;
    so.fingertip_force_target_n = spec.sizing.fingertip_force_n;
    so.closing_margin = spec.sizing.closing_margin;
    for (int i : optimize::objective_fingers(spec))
      so.fingers.push_back(r.best_hand.fingers[static_cast<size_t>(i)].name);
    out.result = optimize::sizing::size_springs_and_tendons(r.best_hand, so);
    out.metrics = metrics(out.result.sized_hand, spec.sampling.seed);
    for (size_t k = 0; k < spec.objective.size(); ++k)
      out.objective += spec.objective[k].weight * out.metrics[k] / r.reference[k];
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

std::vector<SpringSuggestion> suggest_springs(const model::Hand& start,
                                              const OptimizationSpec& spec,
                                              const OptimizationResult& result) {
  std::vector<SpringSuggestion> out;
  if (!spec.propose_springs) return out;
  for (size_t i = 0; i < spec.variables.size(); ++i) {
    const std::string& path = spec.variables[i].path;
    const int f = base_spring_finger(start, path);
    if (f < 0) continue;
    SpringSuggestion s;
    s.path = path;
    s.rate = result.x_best[i];
    const model::Finger& fin = start.fingers[static_cast<size_t>(f)];
    optimize::springs::TorsionSpace space;
    // The space the start's spring occupies (its outer diameter, twice its coils); a start given
    // by rate gets the paper's base-spring size, 5 mm OD, up to 6 coils.
    const auto& g = fin.base.spring.geometry;
    space.max_outer_diameter_m = g ? g->outer_diameter_m : 5e-3;
    space.max_coils = g ? 2 * g->total_coils : 6;
    space.material = g ? g->material : model::WireMaterial::kMusicWire;
    space.working_deflection_rad =
        std::max(std::fabs(fin.base.min_rad - fin.base.spring.unloaded_angle_rad),
                 std::fabs(fin.base.max_rad - fin.base.spring.unloaded_angle_rad));
    const auto best = optimize::springs::best_torsion_spring(s.rate * 1e-3, space);
    if (best) {
      s.spring = io::fmt("d %.2f mm × OD %.1f mm × %.2f coils, %s",
                         best->design.wire_diameter_m * 1e3, best->design.outer_diameter_m * 1e3,
                         best->design.body_coils, model::wire_material_name(best->design.material));
      s.rate_error = best->rate_error;
      s.stress_margin = best->analysis.stress_margin;
    } else {
      s.note = io::fmt("no standard spring within OD %.1f mm and %.1f coils at %.1f° wind-up",
                       space.max_outer_diameter_m * 1e3, space.max_coils,
                       space.working_deflection_rad * 180 / M_PI);
    }
    out.push_back(s);
  }
  return out;
}

namespace {

// Convergence: every feasible design's objective, and the best so far (convergence.png in
// `dir`). Returns the note that stands in the report when gnuplot could not draw it.
std::string plot_convergence(const std::string& dir, const OptimizationResult& r,
                             OptimizationOutputs& o) {
  std::ostringstream all, best, infeasible;
  double b = -1e300;
  for (const auto& e : r.history) {
    if (e.phase != "start" && e.phase != "global" && e.phase != "local") continue;
    if (e.feasible && e.metrics_evaluated) {
      all << e.index << " " << e.objective << " " << (e.phase == "local" ? 1 : 0) << "\n";
      b = std::max(b, e.objective);
    } else {
      infeasible << e.index << " " << r.start.objective << "\n";
    }
    if (b > -1e300) best << e.index << " " << b << "\n";
  }
  o.convergence_png = dir + "/convergence.png";
  std::string script =
      "set xlabel 'evaluation'\nset ylabel 'objective (normalised: the start scores the sum of the "
      "weights)'\nset grid\nset key bottom "
      "right\n";
  std::vector<io::GnuplotData> data = {{"all.dat", all.str()}, {"best.dat", best.str()}};
  script +=
      "plot 'all.dat' using 1:($3==0?$2:1/0) with points pt 7 ps 0.6 lc rgb '#4477aa' title "
      "'global (feasible)', 'all.dat' using 1:($3==1?$2:1/0) with points pt 7 ps 0.6 lc rgb "
      "'#228833' title 'local (feasible)', 'best.dat' with steps lw 2 lc rgb '#cc3311' title "
      "'best so far'";
  if (!infeasible.str().empty()) {
    data.push_back({"infeasible.dat", infeasible.str()});
    script +=
        ", 'infeasible.dat' with points pt 2 ps 0.6 lc rgb '#999999' title 'infeasible (at start "
        "level)'";
  }
  script += "\n";
  std::string plot_note;
  try {
    io::render_png(o.convergence_png, script, data, 900, 560);
  } catch (const std::exception& e) {
    plot_note = std::string("(convergence plot not drawn: ") + e.what() + ")";
    o.convergence_png.clear();
  }

  return plot_note;
}

// The parameters' ranges, start and optimum; the metrics with their sampling sd.
void report_parameters_and_metrics(ReportDocument& d, const OptimizationSpec& spec,
                                   const OptimizationResult& r) {
  std::vector<std::vector<std::string>> rows;
  d.heading(2, "Parameters");
  for (size_t i = 0; i < spec.variables.size(); ++i)
    rows.push_back({"`" + spec.variables[i].path + "`", fmt_g(spec.variables[i].min),
                    fmt_g(spec.variables[i].max), fmt_g(r.x_start[i]), fmt_g(r.x_best[i])});
  d.table({"parameter (unit in its key)", "min", "max", "start", "optimised"}, rows);
  d.heading(2, "Metrics");
  rows.clear();
  for (size_t k = 0; k < spec.objective.size(); ++k) {
    std::string sd_s = "–", sd_b = "–";
    if (k < r.best_replicates.metric_sd.size() && spec.sampling.replicates > 0) {
      sd_s = fmt_g(r.start_replicates.metric_sd[k]);
      sd_b = fmt_g(r.best_replicates.metric_sd[k]);
    }
    rows.push_back({optimize::metric_label(spec.objective[k].metric),
                    fmt_g(spec.objective[k].weight), fmt_g(r.start.metrics[k]), sd_s,
                    fmt_g(r.best.metrics[k]), sd_b,
                    io::fmt("%+.1f %%", 100 * (r.best.metrics[k] / r.start.metrics[k] - 1))});
  }
  rows.push_back({"**objective**", "", fmt_g(r.start.objective), fmt_g(r.start_replicates.sd),
                  fmt_g(r.best.objective), fmt_g(r.best_replicates.sd),
                  io::fmt("%+.1f %%", 100 * (r.best.objective / r.start.objective - 1))});
  d.table({"metric", "weight", "start", "sd (seeds)", "optimised", "sd (seeds)", "change"}, rows);
  d.paragraph(io::fmt(
      "Sampling error: the objective at %d further seeds (%llu…%llu) besides the fixed one; "
      "'sd' is their standard deviation, the error of one evaluation. Gain %.4g against an sd of "
      "%.3g at the optimum. Replicate means: start %.4g, optimised %.4g.",
      spec.sampling.replicates, static_cast<unsigned long long>(spec.sampling.seed + 1),
      static_cast<unsigned long long>(spec.sampling.seed + spec.sampling.replicates),
      r.best.objective - r.start.objective, r.best_replicates.sd, r.start_replicates.mean,
      r.best_replicates.mean));
}

// Out of sample (issue 18 aim 5): the same difference on point sets the search never saw.
void report_holdout(ReportDocument& d, const OptimizationSpec& spec, const OptimizationResult& r) {
  std::vector<std::vector<std::string>> rows;
  const auto& h = r.holdout;
  d.heading(2, "Out of sample");
  if (!h.error.empty()) {
    d.paragraph("The hold-out re-evaluation failed: " + h.error);
  } else {
    d.paragraph(io::fmt(
        "The start and the optimum re-evaluated on %zu independent point sets of %llu "
        "postures each (%llu in all, %.3g× the search's), seeds %llu + 0…%zu (derived from "
        "seed %llu, disjoint from the run's). Each set is the search's estimator on other "
        "postures; 'SE' is the sd over the sets / √%zu, the gain's SE combines the two "
        "(√(SE² + SE²), ignoring the sets' pairing, so it overstates the error; the paired SE "
        "is beside it). 'one-set sd' is the spread of a gain measured on one set: the error the "
        "in-sample gain carries.",
        h.seeds.size(), static_cast<unsigned long long>(h.samples_per_set),
        static_cast<unsigned long long>(h.samples),
        static_cast<double>(h.samples) / static_cast<double>(spec.sampling.samples),
        static_cast<unsigned long long>(h.seed), h.seeds.size() - 1,
        static_cast<unsigned long long>(spec.sampling.seed), h.seeds.size()));
    auto row = [&](const std::string& name, double s_in, double b_in,
                   const optimize::HoldoutTerm& t) {
      rows.push_back({name, io::fmt("%+.4g", t.in_sample_gain), percent(b_in, s_in),
                      mean_pm(t.start_mean, t.start_se), mean_pm(t.best_mean, t.best_se),
                      pm(t.gain, t.gain_se), io::fmt("%.2g", t.gain_se_paired),
                      percent(t.best_mean, t.start_mean), io::fmt("%.2g", t.one_set_sd)});
    };
    for (size_t k = 0; k < h.metrics.size() && k < spec.objective.size(); ++k)
      row(optimize::metric_label(spec.objective[k].metric), r.start.metrics[k], r.best.metrics[k],
          h.metrics[k]);
    row("**objective**", r.start.objective, r.best.objective, h.objective);
    d.table({"metric", "gain in sample", "change", "hold-out start", "hold-out optimum",
             "hold-out gain ± SE", "paired SE", "change", "one-set sd"},
            rows);
    d.paragraph(
        io::fmt("Verdict: the gain %s out of sample — %+.4g against 2 SE = %.3g (in sample %+.4g, "
                "one-set sd %.3g).",
                h.holds ? "holds" : "does **not** hold", h.objective.gain, 2 * h.objective.gain_se,
                h.objective.in_sample_gain, h.objective.one_set_sd));
  }
  d.paragraph(
      io::fmt("Cost: %llu postures per evaluation, %.3g s per evaluation (mean over the "
              "evaluations that sampled metrics).",
              static_cast<unsigned long long>(optimize::postures_per_evaluation(spec)),
              seconds_per_evaluation(r)));
}

// The constraints at the optimum, and the one-at-a-time sensitivities there.
void report_constraints_and_sensitivities(ReportDocument& d, const OptimizationSpec& spec,
                                          const OptimizationResult& r) {
  std::vector<std::vector<std::string>> rows;
  d.heading(2, "Constraints at the optimum");
  for (const auto& c : r.best.constraints)
    rows.push_back({c.name, fmt_g(c.value), fmt_g(c.limit), c.unit, io::fmt("%.3g", c.g),
                    c.g > -0.01 ? "active" : ""});
  d.table({"constraint", "value", "limit", "unit", "g (≤ 0)", ""}, rows);
  const auto unchecked = optimize::unchecked_springs(r.best_hand, spec.constraints);
  if (!unchecked.empty()) {
    std::string u;
    for (const auto& s : unchecked) u += (u.empty() ? "" : ", ") + ("`" + s + "`");
    d.paragraph("Given by rate, so no stress check here (see the springs below): " + u + ".");
  }
  if (!r.sensitivities.empty()) {
    d.heading(2, "Sensitivities at the optimum (one at a time)");
    rows.clear();
    for (const auto& s : r.sensitivities)
      rows.push_back({"`" + s.path + "`", fmt_g(s.x), fmt_g(s.f_minus), fmt_g(s.f_plus),
                      fmt_g(s.derivative), io::fmt("%.3g", s.elasticity),
                      (s.feasible_minus ? "" : "− infeasible ") +
                          std::string(s.feasible_plus ? "" : "+ infeasible")});
    d.table({"parameter", "x*", "f(x* − h)", "f(x* + h)", "df/dx", "elasticity", "note"}, rows);
    d.paragraph(
        io::fmt("h = %.3g of each range (one-sided at a bound). Differences smaller than "
                "the sampling sd above are not resolved.",
                spec.sensitivity.step_fraction));
  }
}

// Catalogue springs for the optimised rates (optimize/springs).
void report_springs(ReportDocument& d, const std::vector<SpringSuggestion>& springs) {
  std::vector<std::vector<std::string>> rows;
  if (!springs.empty()) {
    d.heading(2, "Real springs for the optimised rates");
    rows.clear();
    for (const auto& s : springs)
      rows.push_back({"`" + s.path + "`", fmt_g(s.rate), s.spring.empty() ? s.note : s.spring,
                      s.spring.empty() ? "" : io::fmt("%+.2f %%", 100 * s.rate_error),
                      s.spring.empty() ? "" : io::fmt("%.2f", s.stress_margin)});
    d.table({"spring", "rate", "proposal (optimize/springs)", "rate error", "stress margin"}, rows);
  }
}

// The Ipopt sizing of dorsal springs and pulleys, when the spec asks for it.
void report_sizing(ReportDocument& d, const OptimizationSpec& spec, const OptimizationResult& r,
                   const std::optional<SizingOutcome>& sizing) {
  std::vector<std::vector<std::string>> rows;
  if (sizing) {
    d.heading(2, "Spring and tendon sizing (Ipopt)");
    if (!sizing->error.empty()) {
      d.paragraph("The sizing failed: " + sizing->error);
    } else {
      d.paragraph(io::fmt(
          "Dorsal spring rates and pulley radii of the optimised hand sized so that each finger "
          "closes proximal-first (margin %.0f %%) and reaches %.3g N at the fingertip with the "
          "least servo torque (optimize/sizing/README.md). Status: %s. Written as "
          "`optimized_sized_hand.yaml`; on the same point set its objective is %.5g (the "
          "optimised hand: %.5g) — the search itself ran at the start's rates and radii.",
          100 * spec.sizing.closing_margin, spec.sizing.fingertip_force_n,
          sizing->result.status.c_str(), sizing->objective, r.best.objective));
      rows.clear();
      for (const auto& f : sizing->result.fingers) {
        std::string before, after;
        for (double k : f.dorsal_rate_before_n_per_m)
          before += (before.empty() ? "" : ", ") + fmt_g(k * 1e-3);
        for (double k : f.dorsal_rate_n_per_m)
          after += (after.empty() ? "" : ", ") + fmt_g(k * 1e-3);
        rows.push_back(
            {f.finger, before + " → " + after,
             io::fmt("%.2f → %.2f", f.pulley_radius_before_m * 1e3, f.pulley_radius_m * 1e3),
             io::fmt("%.2f → %.2f", f.tendon_tension_before_n, f.tendon_tension_n),
             io::fmt("%.3f → %.3f", f.servo_torque_before_nm, f.servo_torque_nm), f.status});
      }
      d.table({"finger", "dorsal rates (N/mm)", "pulley radius (mm)", "tension (N)",
               "servo torque (N·m)", "status"},
              rows);
    }
  }
}

}  // namespace

OptimizationOutputs write_optimization_outputs(const std::string& dir, const OptimizationSpec& spec,
                                               const model::Hand& start,
                                               const std::string& hand_source,
                                               const std::string& hand_sha256,
                                               const OptimizationResult& r,
                                               const std::optional<SizingOutcome>& sizing) {
  OptimizationOutputs o;
  io::make_directories(dir);
  const auto springs = suggest_springs(start, spec, r);
  o.hand_yaml = dir + "/optimized_hand.yaml";
  io::write_file_atomic(o.hand_yaml, model::hand_to_yaml(r.best_hand));
  if (sizing && sizing->error.empty()) {
    o.sized_hand_yaml = dir + "/optimized_sized_hand.yaml";
    io::write_file_atomic(o.sized_hand_yaml, model::hand_to_yaml(sizing->result.sized_hand));
  }
  o.result_json = dir + "/result.json";
  io::write_file_atomic(
      o.result_json, optimization_result_json(spec, hand_source, hand_sha256, r, springs, sizing));

  const std::string plot_note = plot_convergence(dir, r, o);

  ReportDocument d;
  d.heading(1, "Design optimisation");
  d.paragraph(
      io::fmt("Spec `%s` (sha256 %.12s…), start hand %s (sha256 %.12s…), foldhand %s. "
              "Optimised hand: `optimized_hand.yaml` (sha256 %.12s…).",
              spec.source.c_str(), spec.text_sha256.c_str(), hand_source.c_str(),
              hand_sha256.c_str(), kVersion, model::canonical_hand_sha256(r.best_hand).c_str()));
  d.paragraph(
      io::fmt("%s then %s; %d evaluations (%d from the journal), best at evaluation %d; %.1f s; "
              "stopped by: %s. Objective: fixed scrambled-Sobol point set of %llu postures per "
              "configuration, seed %llu (common random numbers).",
              spec.algorithm.global.c_str(), spec.algorithm.local.c_str(), r.evaluations,
              r.replayed, r.best.index, r.wall_s, r.stop_reason.c_str(),
              static_cast<unsigned long long>(spec.sampling.samples),
              static_cast<unsigned long long>(spec.sampling.seed)));
  report_parameters_and_metrics(d, spec, r);
  report_holdout(d, spec, r);
  if (!o.convergence_png.empty())
    d.image("convergence.png", "Objective per evaluation and best so far");
  else
    d.paragraph(plot_note);
  report_constraints_and_sensitivities(d, spec, r);
  report_springs(d, springs);
  report_sizing(d, spec, r, sizing);
  o.report_md = dir + "/report.md";
  o.report_html = dir + "/report.html";
  io::write_file_atomic(o.report_md, d.markdown());
  io::write_file_atomic(o.report_html, d.html("foldhand optimisation"));
  return o;
}

}  // namespace foldhand::studies
