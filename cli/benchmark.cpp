// `foldhand benchmark grasp`: the paper's Table II (Sec. IV.A, after Jamone et al.) simulated in
// MuJoCo on any hand: grasp, shake about x, shake about y, 0–2 points a stage, the mean of
// repeats from perturbed start poses, beside the published scores (studies/benchmark/).
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/flag_errors.hpp"
#include "cli/hand_input.hpp"
#include "model/grasp/grasp_configuration.hpp"
#include "model/io/input_error.hpp"
#include "model/io/version.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"

namespace {

using namespace foldhand;
namespace bm = foldhand::studies::benchmark;

struct BenchmarkCli {
  std::string hand, objects, out;
  std::vector<std::string> configs;
  int repeats = 3;
  uint64_t seed = 1;
  double palm_release = 0.5;
  int threads = 0;
  bool quick = false, no_files = false;
};

void run(const BenchmarkCli& o) {
  if (o.repeats < 1 || o.repeats > 100)
    throw InputError("", 0, "--repeats", "expected 1 to 100 repeats");
  if (!(o.palm_release >= 0 && o.palm_release <= 1))
    throw InputError("", 0, "--palm-release", "expected a fraction of the palm travel in [0, 1]");
  const cli::HandInput in = cli::load_hand_input(o.hand);
  bm::GraspBenchmarkOptions opt;
  if (!o.objects.empty()) opt.objects = bm::read_objects_file(o.objects);
  for (const auto& c : o.configs)
    opt.configs.push_back(model::grasp::parse_finger_list(c, in.hand, "--configs"));
  opt.repeats = o.repeats;
  opt.seed = o.seed;
  opt.palm_release_fraction = o.palm_release;
  if (o.quick) opt.protocol = bm::GraspProtocol::quick();
  opt.keep_traces = !o.no_files;
  if (o.threads < 0) throw InputError("", 0, "--threads", "expected 0 (all cores) or more");
  opt.threads = o.threads;
  opt.progress = [](const std::string& cell) {
    std::cerr << "foldhand benchmark grasp: " << cell << " ..." << std::endl;
  };
  const bm::GraspBenchmarkResult r =
      cli::with_flag_names({{"repeats", "--repeats"},
                            {"palm_release_fraction", "--palm-release"},
                            {"configs", "--configs"},
                            {"objects", "--objects"}},
                           [&] { return bm::run_grasp_benchmark(in.hand, opt); });
  nlohmann::ordered_json prov;
  prov["version"] = kVersion;
  prov["hand_file"] = in.source;
  prov["hand_sha256"] = in.sha256;
  prov["objects_file"] = o.objects.empty() ? "<paper>" : o.objects;
  prov["quick_protocol"] = o.quick;
  bm::write_benchmark(r, o.out, prov);
  std::cerr << "foldhand benchmark grasp: " << r.cells.size() << " cells in " << r.wall_s
            << " s; wrote " << o.out << "/table2.md" << std::endl;
  cli::emit(bm::benchmark_markdown(r));
}

cli::Command reg("benchmark", 56, [](CLI::App& app) {
  auto o = std::make_shared<BenchmarkCli>();
  auto* b = app.add_subcommand("benchmark", "Simulated benchmarks (MuJoCo)");
  b->require_subcommand(1);
  auto* c = b->add_subcommand(
      "grasp",
      "The paper's Table II in MuJoCo: grasp, shake about x, shake about y (Sec. IV.A); scores "
      "U/F beside the paper's, per-stage JSON, plots and scene files in --out");
  c->add_option("--hand", o->hand, "Hand file (YAML); the built-in default when omitted");
  c->add_option("--objects", o->objects,
                "Objects file (YAML, examples/objects/paper_objects.yaml); the paper's four when "
                "omitted");
  c->add_option("--configs", o->configs,
                "Configurations, each finger names or 1-based numbers (1,5 thumb,index,ring ...); "
                "default the paper's (1,5) (1,2,4) (1,2,3,4) (1,2,3,4,5)")
      ->take_all();
  c->add_option("--repeats", o->repeats, "Runs per cell (perturbed start poses)")
      ->capture_default_str();
  c->add_option("--seed", o->seed, "Seed of the start-pose perturbations")->capture_default_str();
  c->add_option("--palm-release", o->palm_release,
                "F: the palm servo's release as a fraction of its travel [E]")
      ->capture_default_str();
  c->add_flag("--quick", o->quick,
              "Short protocol (1 s stage windows instead of the paper's 2 s): a smoke run");
  c->add_option("--threads", o->threads,
                "Objects simulated side by side, one thread each (0: all cores); the results do "
                "not depend on it")
      ->capture_default_str();
  c->add_flag("--no-run-files", o->no_files, "Write the tables only (no plots, traces, scenes)");
  c->add_option("--out", o->out, "Output folder")->required();
  c->callback([o] { run(*o); });
});

}  // namespace
