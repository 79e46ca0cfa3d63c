#include "studies/table1/table1.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>

#include "model/grasp/grasp_configuration.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/util/parallel_for.hpp"

namespace foldhand::studies {
namespace {

using model::grasp::PalmMode;
using Json = nlohmann::ordered_json;

// The paper's finger numbers (Sec. III.A: S = {1 thumb, 2 index, 3 middle, 4 ring, 5 little}).
const char* const kPaperFingerNames[] = {"thumb", "index", "middle", "ring", "little"};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string config_label(const Json& cell) {
  std::string s = "(";
  const Json& names = cell["fingers"];
  for (size_t k = 0; k < names.size(); ++k) s += (k ? "," : "") + names[k].get<std::string>();
  return s + ")";
}

// One comparison "a should exceed b" between two computed cells.
enum class Outcome { kAgrees, kContradicts, kUndecided };

struct Stat {
  double value, se;
  uint64_t n;
};

Outcome compare(const Stat& a, const Stat& b, uint64_t min_n) {
  if (a.n < min_n || b.n < min_n) return Outcome::kUndecided;
  const double diff = a.value - b.value, se = std::sqrt(a.se * a.se + b.se * b.se);
  if (diff > 2 * se) return Outcome::kAgrees;
  if (diff < -2 * se) return Outcome::kContradicts;
  return Outcome::kUndecided;
}

// Folds a list of comparisons into a trend: which comparisons went against the claim, which cells
// had too few instances to count, and which differences stayed within the noise.
struct Judge {
  uint64_t min_n = 0;
  int agrees = 0, contradicts = 0, undecided = 0;
  std::vector<std::string> contra, noise, small;
  void add(const Stat& a, const Stat& b, const std::string& la, const std::string& lb) {
    const Outcome o = compare(a, b, min_n);
    const std::string what = la + " vs " + lb;
    if (o == Outcome::kAgrees) ++agrees;
    if (o == Outcome::kContradicts) {
      ++contradicts;
      contra.push_back(what);
    }
    if (o != Outcome::kUndecided) return;
    ++undecided;
    bool too_small = false;
    for (const auto& [s, l] : {std::pair{a, la}, std::pair{b, lb}})
      if (s.n < min_n) {
        too_small = true;
        const std::string e = l + " n = " + std::to_string(s.n);
        if (std::find(small.begin(), small.end(), e) == small.end()) small.push_back(e);
      }
    if (!too_small) noise.push_back(what);
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "; " : "") + v[i];
    return s;
  }
  Trend trend(const std::string& claim, const std::string& none_reason) const {
    Trend t;
    t.claim = claim;
    if (agrees + contradicts + undecided == 0) {
      t.verdict = Verdict::kNotApplicable;
      t.detail = none_reason;
      return t;
    }
    const int total = agrees + contradicts + undecided;
    t.detail = std::to_string(agrees) + " of " + std::to_string(total) + " comparison" +
               (total == 1 ? "" : "s") + " agree beyond two standard errors";
    if (contradicts > 0) {
      t.verdict = Verdict::kDoesNotHold;
      t.detail += "; against: " + join(contra);
    } else if (undecided > 0) {
      t.verdict = Verdict::kUndetermined;
    } else {
      t.verdict = Verdict::kHolds;
    }
    if (!small.empty())
      t.detail += "; too few instances (< " + std::to_string(min_n) + "): " + join(small);
    if (!noise.empty()) t.detail += "; within the noise: " + join(noise);
    return t;
  }
};

std::string names_text(const std::vector<std::string>& n) {
  std::string s = "(";
  for (size_t i = 0; i < n.size(); ++i) s += (i ? "," : "") + n[i];
  return s + ")";
}

}  // namespace

const char* verdict_text(Verdict v) {
  switch (v) {
    case Verdict::kHolds:
      return "holds";
    case Verdict::kDoesNotHold:
      return "does not hold";
    case Verdict::kUndetermined:
      return "undetermined";
    case Verdict::kNotApplicable:
      break;
  }
  return "n/a";
}

std::vector<Table1Row> table1_rows(const model::Hand& hand,
                                   const std::vector<std::vector<int>>& extra_configs) {
  std::vector<Table1Row> rows;
  const bool folds = model::palm_folds(hand);
  const auto finish = [&](Table1Row& r) {
    r.u.palm = PalmMode::kAdducted;
    r.f.palm = PalmMode::kFolding;
    if (!r.not_applicable.empty()) {
      r.u.not_applicable = r.f.not_applicable = r.not_applicable;
    } else if (!folds) {
      r.f.not_applicable = model::palm_fold_refusal(hand);
    }
  };
  for (const auto& p : model::grasp::paper_table1()) {
    Table1Row r;
    r.paper_config = p.config;
    std::vector<std::string> missing;
    for (int n : p.config) {
      const std::string name = kPaperFingerNames[n - 1];
      r.names.push_back(name);
      const int idx = hand.finger_index(name);
      if (idx < 0)
        missing.push_back(name);
      else
        r.fingers.push_back(idx);
    }
    if (!missing.empty()) {
      r.fingers.clear();
      std::string m;
      for (size_t i = 0; i < missing.size(); ++i) m += (i ? ", " : "") + missing[i];
      r.not_applicable = "the hand has no finger named " + m;
    }
    std::sort(r.fingers.begin(), r.fingers.end());
    r.u.paper_mssv = p.mssv_u;
    r.u.paper_mvm = p.mvm_u;
    r.u.paper_eta = p.eta_u;
    r.f.paper_mssv = p.mssv_f;
    r.f.paper_mvm = p.mvm_f;
    r.f.paper_eta = p.eta_f;
    finish(r);
    rows.push_back(r);
  }
  for (const auto& cfg : extra_configs) {
    Table1Row r;
    r.fingers = cfg;
    std::sort(r.fingers.begin(), r.fingers.end());
    const bool dup = std::any_of(rows.begin(), rows.end(),
                                 [&](const Table1Row& o) { return o.fingers == r.fingers; });
    if (dup) continue;  // already a row (a paper configuration listed again)
    for (int i : r.fingers) r.names.push_back(hand.fingers[static_cast<size_t>(i)].name);
    finish(r);
    rows.push_back(r);
  }
  return rows;
}

std::vector<Trend> table1_trends(const std::vector<Table1Row>& rows, uint64_t min_n) {
  std::vector<Trend> out;
  const auto stat = [](const Table1Cell& c, const char* m) {
    const auto& r = c.result;
    // Importance-weighted instances (the adaptive estimator) count as their effective number;
    // plain instances have unit weights, so this is r.instances there (the refined estimator's
    // means are the plain ones).
    const uint64_t n = r.options.estimator != model::grasp::GraspEstimator::kAdaptive
                           ? r.instances
                           : static_cast<uint64_t>(r.quality.effective_instances);
    if (std::string(m) == "eta") return Stat{r.eta, r.eta_se, n};
    if (std::string(m) == "mssv") return Stat{r.quality.ssv.mean, r.quality.ssv.mean_se, n};
    return Stat{r.quality.vm.mean, r.quality.vm.mean_se, n};
  };
  {
    Judge j;
    j.min_n = min_n;
    for (const auto& r : rows) {
      if (!r.u.computed() || !r.f.computed()) continue;
      j.add(stat(r.f, "eta"), stat(r.u, "eta"), names_text(r.names) + " F",
            names_text(r.names) + " U");
    }
    out.push_back(j.trend("folding raises eta in every configuration",
                          "no configuration has both a U and an F cell on this hand"));
  }
  // More fingers give higher metrics (Sec. III.B; Table I's 5 > 4 > 3 > 2): every pair of computed
  // configurations of different sizes, larger against smaller.
  for (const char* m : {"mssv", "mvm"})
    for (bool folding : {false, true}) {
      Judge j;
      j.min_n = min_n;
      const char* mode = folding ? " F" : " U";
      for (const auto& a : rows)
        for (const auto& b : rows) {
          const Table1Cell& ca = folding ? a.f : a.u;
          const Table1Cell& cb = folding ? b.f : b.u;
          if (!ca.computed() || !cb.computed() || a.fingers.size() <= b.fingers.size()) continue;
          j.add(stat(ca, m), stat(cb, m), names_text(a.names) + mode, names_text(b.names) + mode);
        }
      const std::string mm = std::string(m) == "mssv" ? "MSSV" : "MVM";
      out.push_back(j.trend("more fingers give higher " + mm + (folding ? " (F)" : " (U)"),
                            "fewer than two computed configurations of different sizes"));
    }
  return out;
}

Table1 compute_table1(const model::Hand& hand, const Table1Options& o,
                      const model::PalmTable* fold_table) {
  Table1 t;
  t.options = o.grasp;
  t.min_instances = o.min_instances;
  t.rows = table1_rows(hand, o.extra_configs);
  struct Job {
    const Table1Row* row;
    Table1Cell* cell;
  };
  std::vector<Job> jobs;
  bool folding = false;
  for (auto& r : t.rows)
    for (Table1Cell* c : {&r.u, &r.f})
      if (c->computed()) {
        jobs.push_back({&r, c});
        folding = folding || c->palm == PalmMode::kFolding;
      }
  std::optional<model::PalmTable> own;
  if (folding && !fold_table) {
    own = model::palm_fold_table(hand, o.grasp.palm_table_rows);
    fold_table = &*own;
  }
  // The cells run side by side, one thread each, when there are more cells than threads: a
  // cell's reduction (its hulls) is serial, so running cells one after the other on all threads
  // left a core idle for a fifth of the time. A cell's result does not depend on its thread
  // count (grasp_workspace.hpp), so the table is the same either way.
  const int threads = model::resolve_threads(o.grasp.threads);
  const bool side_by_side = threads > 1 && static_cast<int>(jobs.size()) > threads;
  model::grasp::GraspOptions per_cell = o.grasp;
  if (side_by_side) per_cell.threads = 1;
  // Table I reads the hull η only: no voxel keys (about 9 % of a cell).
  per_cell.voxel_estimate = false;
  std::vector<std::exception_ptr> failed(jobs.size());
  std::mutex progress_mutex;
  auto run = [&](int i) {
    const Job& job = jobs[static_cast<size_t>(i)];
    try {
      if (o.progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        o.progress(names_text(job.row->names) + " " + model::grasp::palm_mode_name(job.cell->palm));
      }
      model::grasp::GraspConfiguration cfg;
      cfg.fingers = job.row->fingers;
      cfg.palm = job.cell->palm;
      job.cell->result = model::grasp::grasp_analysis(hand, cfg, per_cell, fold_table);
      job.cell->result.options.threads = o.grasp.threads;  // what was asked for the table
    } catch (...) {
      failed[static_cast<size_t>(i)] = std::current_exception();
    }
  };
  model::parallel_for(static_cast<int>(jobs.size()), side_by_side ? threads : 1, run);
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  t.trends = table1_trends(t.rows, o.min_instances);
  return t;
}

Json table1_json(const Table1& t) {
  Json j;
  j["min_instances"] = t.min_instances;
  j["rows"] = Json::array();
  for (const auto& r : t.rows)
    for (const Table1Cell* c : {&r.u, &r.f}) {
      Json cell;
      std::vector<int> numbers;
      for (int i : r.fingers) numbers.push_back(i + 1);
      cell["config"] = numbers;
      cell["fingers"] = r.names;
      if (r.paper_config) cell["paper_config"] = *r.paper_config;
      cell["palm"] = model::grasp::palm_mode_name(c->palm);
      cell["applicable"] = c->computed();
      if (!c->computed()) {
        cell["reason"] = c->not_applicable;
      } else {
        const auto& g = c->result;
        cell["samples"] = g.samples;
        cell["instances"] = g.instances;
        cell["eta"] = g.eta;
        cell["eta_se"] = g.eta_se;
        cell["mssv"] = g.quality.ssv.mean;
        cell["mssv_se"] = g.quality.ssv.mean_se;
        cell["mvm"] = g.quality.vm.mean;
        cell["mvm_se"] = g.quality.vm.mean_se;
        if (g.options.estimator != model::grasp::GraspEstimator::kPlain) {
          cell["estimator"] = model::grasp::grasp_estimator_name(g.options.estimator);
          cell["tested"] = g.tested;
          if (g.options.estimator == model::grasp::GraspEstimator::kRefined)
            cell["refined_instances"] = g.refined_instances;
          else
            cell["effective_instances"] = g.quality.effective_instances;
        }
      }
      if (r.paper_config)
        cell["paper"] = {{"mssv", c->paper_mssv}, {"mvm", c->paper_mvm}, {"eta", c->paper_eta}};
      j["rows"].push_back(cell);
    }
  j["trends"] = Json::array();
  for (const auto& tr : t.trends)
    j["trends"].push_back(
        {{"claim", tr.claim}, {"verdict", verdict_text(tr.verdict)}, {"detail", tr.detail}});
  return j;
}

const std::vector<std::string>& table1_table_header() {
  static const std::vector<std::string> h = {"Ω",     "palm", "MSSV",  "paper",    "MVM",
                                             "paper", "η",    "paper", "instances"};
  return h;
}

std::vector<std::vector<std::string>> table1_table_rows(const Json& j) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : j["rows"]) {
    const bool f = c["palm"] == "folding";
    const bool paper = c.contains("paper");
    auto pv = [&](const char* m, const char* fm) {
      return paper ? fmt(fm, c["paper"][m].get<double>()) : std::string("–");
    };
    if (!c["applicable"].get<bool>()) {
      rows.push_back({config_label(c), f ? "F" : "U", "n/a", pv("mssv", "%.4f"), "n/a",
                      pv("mvm", "%.4f"), "n/a", pv("eta", "%.4f"),
                      "n/a: " + c["reason"].get<std::string>()});
      continue;
    }
    rows.push_back(
        {config_label(c), f ? "F" : "U",
         fmt("%.4f", c["mssv"].get<double>()) + " ± " + fmt("%.4f", c["mssv_se"].get<double>()),
         pv("mssv", "%.4f"),
         fmt("%.4f", c["mvm"].get<double>()) + " ± " + fmt("%.4f", c["mvm_se"].get<double>()),
         pv("mvm", "%.4f"),
         fmt("%.3f", c["eta"].get<double>()) + " ± " + fmt("%.3f", c["eta_se"].get<double>()),
         pv("eta", "%.4f"), std::to_string(c["instances"].get<uint64_t>())});
  }
  return rows;
}

std::string table1_trends_markdown(const Json& j) {
  std::string md;
  for (const auto& t : j["trends"]) {
    const std::string v = t["verdict"].get<std::string>();
    md += "- Paper's trend: " + t["claim"].get<std::string>() + " — **" + v + "**";
    const std::string d = t["detail"].get<std::string>();
    if (!d.empty()) md += " (" + d + ")";
    md += "\n";
  }
  return md;
}

std::string table1_markdown(const Json& j) {
  const auto& h = table1_table_header();
  std::string md = "|";
  for (const auto& c : h) md += " " + c + " |";
  md += "\n|";
  for (size_t i = 0; i < h.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& r : table1_table_rows(j)) {
    md += "|";
    for (const auto& c : r) md += " " + c + " |";
    md += "\n";
  }
  return md + "\n" + table1_trends_markdown(j);
}

}  // namespace foldhand::studies
