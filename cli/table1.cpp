// `foldhand table1`: the paper's Table I (its five configurations, U and F) on any hand, beside the
// published values, plus any configurations `--config` lists, with each trend the paper states
// judged against the sampling error (studies/table1/table1.hpp). Rows the hand cannot have (a
// finger it lacks, F on a fixed palm) are n/a with the reason.
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/grasp/grasp_configuration.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/version.hpp"
#include "studies/table1/table1.hpp"

namespace {

using namespace foldhand;

struct Table1Cli {
  std::string hand, out;
  std::vector<std::string> configs;
  studies::Table1Options options;
  std::string estimator = "plain";
  bool json = false;
};

void run(const Table1Cli& o) {
  const cli::HandInput in = cli::load_hand_input(o.hand);
  studies::Table1Options opt = o.options;
  opt.grasp.estimator = model::grasp::parse_grasp_estimator(o.estimator);
  for (const auto& c : o.configs)
    opt.extra_configs.push_back(model::grasp::parse_finger_list(c, in.hand, "--config"));
  opt.progress = [](const std::string& cell) {
    std::cerr << "foldhand table1: " << cell << " ..." << std::endl;
  };
  // compute_table1 solves one palm fold table for every folding cell (none on a fixed palm).
  const studies::Table1 t = studies::compute_table1(in.hand, opt);

  nlohmann::ordered_json j;
  j["version"] = kVersion;
  j["hand_file"] = in.source;
  j["hand_sha256"] = in.sha256;
  j["samples"] = opt.grasp.samples;
  j["seed"] = opt.grasp.seed;
  j["tendon_tension_n"] = opt.grasp.tendon_tension_n;
  if (opt.grasp.estimator != model::grasp::GraspEstimator::kPlain)
    j["estimator"] = model::grasp::grasp_estimator_name(opt.grasp.estimator);
  j["units"] = "grasp matrix in metres";
  const auto body = studies::table1_json(t);
  for (const auto& [k, v] : body.items()) j[k] = v;
  const std::string md = studies::table1_markdown(j);
  if (!o.out.empty()) {
    io::make_directories(o.out);
    io::write_file_atomic(o.out + "/table1.json", j.dump(2) + "\n");
    io::write_file_atomic(o.out + "/table1.md", md);
  }
  cli::emit(o.json ? j.dump(2) + "\n" : md);
}

cli::Command reg("table1", 51, [](CLI::App& app) {
  auto o = std::make_shared<Table1Cli>();
  auto* c = app.add_subcommand(
      "table1", "The paper's Table I on a hand, beside the published values, trends judged");
  c->add_option("--hand", o->hand, "Hand file (YAML); the built-in default when omitted");
  c->add_option("--config", o->configs,
                "Extra configuration, finger names or 1-based numbers (thumb,index,middle or "
                "1,2,3); repeat for more rows")
      ->take_all();
  c->add_option("--samples", o->options.grasp.samples, "Postures per cell")->capture_default_str();
  c->add_option("--seed", o->options.grasp.seed)->capture_default_str();
  c->add_option("--tendon-tension-n", o->options.grasp.tendon_tension_n)
      ->check(CLI::PositiveNumber);
  c->add_option("--min-instances", o->options.min_instances,
                "Grasp instances a cell needs before its trend comparisons count")
      ->capture_default_str();
  c->add_option("--estimator", o->estimator,
                "eta's estimator: plain, or refined (more postures near the grasping "
                "workspace's hull; MSSV and MVM unchanged); see `grasp --help`")
      ->check(CLI::IsMember({"plain", "refined", "adaptive"}))
      ->capture_default_str();
  c->add_option("--threads", o->options.grasp.threads)->check(CLI::Range(0, 256));
  c->add_option("--out", o->out, "Also write table1.json and table1.md here");
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] { run(*o); });
});

}  // namespace
