// `foldhand study merge DIR... --out DIR`: combine the folders of sweep shards into one table,
// plots and report (studies/sweep/sweep_run.hpp).
#include "cli/command.hpp"
#include "studies/sweep/sweep_run.hpp"

namespace {

using namespace foldhand;

struct MergeCli {
  std::vector<std::string> dirs;
  std::string out;
};

cli::Command reg("study merge", 2, [](CLI::App& parent) {
  auto o = std::make_shared<MergeCli>();
  auto* study = &parent;
  auto* c = study->add_subcommand(
      "merge",
      "Combine sweep shard folders: results.csv/json, plots, report; refuses mismatched, "
      "duplicated or missing points");
  c->add_option("DIR", o->dirs, "Shard folders written by `foldhand study sweep --shard`")
      ->required();
  c->add_option("--out", o->out, "Output folder")->required();
  c->callback(
      [o] { cli::emit("report: " + studies::sweep::merge_sweeps(o->dirs, o->out) + "\n"); });
});

}  // namespace
