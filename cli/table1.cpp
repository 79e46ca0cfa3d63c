// `foldhand table1`: the paper's Table I (five configurations, U and F) on a hand, beside the
// published values, with each trend the paper states checked.
#include <cstdio>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/command.hpp"
#include "cli/grasp_json.hpp"
#include "cli/hand_input.hpp"
#include "model/grasp/paper_table1.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/palm/palm_table.hpp"

namespace {

using namespace foldhand;
using model::grasp::GraspResult;

struct Table1Cli {
  std::string hand, out;
  model::grasp::GraspOptions options;
  bool json = false;
};

std::string config_text(const std::vector<int>& c) {
  std::string s = "(";
  for (size_t i = 0; i < c.size(); ++i) s += (i ? "," : "") + std::to_string(c[i]);
  return s + ")";
}

void run(const Table1Cli& o) {
  const cli::HandInput in = cli::load_hand_input(o.hand);
  if (in.hand.fingers.size() < 5)
    throw foldhand::InputError(in.source, 0, "fingers", "Table I needs a hand with five fingers");
  // One palm fold table (65 Ipopt solves, ~1 s) serves every folding cell. Only the F cells need
  // it, so it is solved on its own thread while the U cells run, and the F cells follow; each cell
  // is deterministic, so the order changes no result.
  std::future<model::PalmTable> table_future = std::async(std::launch::async, [&] {
    return model::palm_fold_table(in.hand, o.options.palm_table_rows);
  });
  const auto& paper = model::grasp::paper_table1();
  std::vector<GraspResult> u, f;
  std::optional<model::PalmTable> table;
  for (auto mode : {model::grasp::PalmMode::kAdducted, model::grasp::PalmMode::kFolding}) {
    if (mode == model::grasp::PalmMode::kFolding) table = table_future.get();
    for (const auto& row : paper) {
      model::grasp::GraspConfiguration cfg;
      for (int n : row.config) cfg.fingers.push_back(n - 1);
      cfg.palm = mode;
      std::cerr << "foldhand table1: " << config_text(row.config) << " "
                << model::grasp::palm_mode_name(mode) << " ..." << std::endl;
      (mode == model::grasp::PalmMode::kAdducted ? u : f)
          .push_back(
              model::grasp::grasp_analysis(in.hand, cfg, o.options, table ? &*table : nullptr));
    }
  }
  // Trends the paper states (Sec. III.B): folding raises η in every configuration; more fingers
  // give higher MSSV and MVM (5 > 4 > 3 > 2 fingers, both palm states).
  nlohmann::ordered_json trends = nlohmann::ordered_json::array();
  bool eta_all = true;
  for (size_t i = 0; i < paper.size(); ++i) eta_all = eta_all && f[i].eta > u[i].eta;
  trends.push_back({{"claim", "folding raises eta in every configuration"}, {"holds", eta_all}});
  auto more_fingers = [&](const std::vector<GraspResult>& r, bool vm) {
    auto m = [&](size_t i) { return vm ? r[i].quality.vm.mean : r[i].quality.ssv.mean; };
    // rows: 0 five, 1 four, 2 and 3 three, 4 two fingers
    return m(0) > m(1) && m(1) > std::max(m(2), m(3)) && std::min(m(2), m(3)) > m(4);
  };
  for (bool vm : {false, true})
    for (int s = 0; s < 2; ++s)
      trends.push_back({{"claim", std::string("more fingers give higher ") + (vm ? "MVM" : "MSSV") +
                                      (s ? " (F)" : " (U)")},
                        {"holds", more_fingers(s ? f : u, vm)}});

  nlohmann::ordered_json j;
  j["version"] = kVersion;
  j["hand_file"] = in.source;
  j["hand_sha256"] = in.sha256;
  j["samples"] = o.options.samples;
  j["seed"] = o.options.seed;
  j["tendon_tension_n"] = o.options.tendon_tension_n;
  j["units"] = "grasp matrix in metres";
  j["rows"] = nlohmann::ordered_json::array();
  std::string md =
      "| Ω | palm | MSSV | MVM | η ± se | paper MSSV | paper MVM | paper η "
      "|\n|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < paper.size(); ++i) {
    for (int s = 0; s < 2; ++s) {
      const GraspResult& r = s ? f[i] : u[i];
      const double pm = s ? paper[i].mssv_f : paper[i].mssv_u;
      const double pv = s ? paper[i].mvm_f : paper[i].mvm_u;
      const double pe = s ? paper[i].eta_f : paper[i].eta_u;
      nlohmann::ordered_json row;
      row["config"] = paper[i].config;
      row["palm"] = s ? "folding" : "adducted";
      row["eta"] = r.eta;
      row["eta_se"] = r.eta_se;
      row["mssv"] = r.quality.ssv.mean;
      row["mvm"] = r.quality.vm.mean;
      row["instances"] = r.instances;
      row["paper"] = {{"mssv", pm}, {"mvm", pv}, {"eta", pe}};
      j["rows"].push_back(row);
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "| %s | %s | %.4f | %.4f | %.4f ± %.4f | %.4f | %.4f | %.4f |\n",
                    config_text(paper[i].config).c_str(), s ? "F" : "U", r.quality.ssv.mean,
                    r.quality.vm.mean, r.eta, r.eta_se, pm, pv, pe);
      md += buf;
    }
  }
  j["trends"] = trends;
  md += "\n";
  for (const auto& t : trends)
    md += "- " + t["claim"].get<std::string>() + ": **" +
          (t["holds"].get<bool>() ? "holds" : "does not hold") + "**\n";
  if (!o.out.empty()) {
    io::make_directories(o.out);
    io::write_file_atomic(o.out + "/table1.json", j.dump(2) + "\n");
    io::write_file_atomic(o.out + "/table1.md", md);
  }
  cli::emit(o.json ? j.dump(2) + "\n" : md);
}

cli::Command reg(51, [](CLI::App& app) {
  auto o = std::make_shared<Table1Cli>();
  auto* c =
      app.add_subcommand("table1", "The paper's Table I on a hand, beside the published values");
  c->add_option("--hand", o->hand, "Hand file (YAML); the built-in default when omitted");
  c->add_option("--samples", o->options.samples, "Postures per cell")->capture_default_str();
  c->add_option("--seed", o->options.seed)->capture_default_str();
  c->add_option("--tendon-tension-n", o->options.tendon_tension_n)->check(CLI::PositiveNumber);
  c->add_option("--threads", o->options.threads)->check(CLI::Range(0, 256));
  c->add_option("--out", o->out, "Also write table1.json and table1.md here");
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] { run(*o); });
});

}  // namespace
