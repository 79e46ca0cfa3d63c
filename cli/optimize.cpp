// `foldhand optimize SPEC.yaml [--hand FILE] --out DIR [--resume] [--json]`: design optimisation
// of a hand variant (optimize/search/design_optimizer.hpp; the spec: optimize/README.md).
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/output_lock.hpp"
#include "model/io/text_format.hpp"
#include "optimize/search/design_optimizer.hpp"
#include "optimize/spec/optimization_spec.hpp"
#include "studies/optimization/optimization_report.hpp"
#include "studies/report_document.hpp"

namespace {

using namespace foldhand;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

// Ctrl-C / SIGTERM stop the optimiser at the next evaluation boundary, where the journal holds
// every finished evaluation. One evaluation can take seconds (large `samples`), so a run that has
// not stopped 0.5 s after the signal is ended here: the journal is appended and flushed line by
// line and --resume drops a torn last line (the kill tests), so only the evaluation in progress
// is lost, and Ctrl-C is honoured within a second (tests/reliability/limits_test.cpp).
void start_stop_watchdog() {
  std::thread([] {
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    static const char msg[] =
        "optimize: interrupted during an evaluation; the finished ones are in the journal. Run "
        "again with --resume to continue.\n";
    [[maybe_unused]] const ssize_t n = ::write(2, msg, sizeof msg - 1);
    ::_exit(130);
  }).detach();
}

struct OptimizeCli {
  std::string spec, hand, out;
  bool resume = false, json = false;
  int threads = 0;
};

void run(const OptimizeCli& o) {
  const std::string text = io::read_file(o.spec);
  // The hand: --hand, else the spec's `hand:` (relative to the spec's folder), else the default.
  std::string hand_path = o.hand;
  if (hand_path.empty()) {
    const std::string rel = optimize::spec_hand_file(text, o.spec);
    if (!rel.empty()) {
      const std::filesystem::path p(rel);
      hand_path =
          p.is_absolute() ? rel : (std::filesystem::path(o.spec).parent_path() / p).string();
    }
  }
  const cli::HandInput in = cli::load_hand_input(hand_path);
  const optimize::OptimizationSpec spec = optimize::parse_optimization_spec(text, o.spec, in.hand);

  const io::OutputLock lock(o.out);  // two runs appending to one journal would interleave
  io::make_directories(o.out);
  optimize::OptimizeOptions opt;
  opt.journal_path = o.out + "/journal.jsonl";
  opt.resume = o.resume;
  opt.stop_flag = &g_stop;
  opt.hand_sha256 = in.sha256;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  start_stop_watchdog();
  const auto metrics = optimize::grasp_metric_function(in.hand, spec, o.threads);
  const optimize::OptimizationResult r = optimize::run_optimization(in.hand, spec, metrics, opt);
  if (r.stopped) {
    std::fprintf(stderr,
                 "optimize: stopped after %d evaluations; they are in %s. Run again with "
                 "--resume to continue.\n",
                 r.evaluations, opt.journal_path.c_str());
    std::exit(130);
  }
  const auto sizing = studies::size_optimized_hand(spec, r, metrics);
  const auto outs =
      studies::write_optimization_outputs(o.out, spec, in.hand, in.source, in.sha256, r, sizing);
  // The gains in and out of sample last on stderr, where a long run's progress ended.
  std::fputs(studies::holdout_summary_text(spec, r).c_str(), stderr);
  if (o.json) {
    cli::emit(io::read_file(outs.result_json));
  } else {
    cli::emit(io::fmt(
        "objective %.5g -> %.5g (%+.1f %%; sampling sd %.2g) in %d "
        "evaluations, %.1f s (%s)\nout of sample: gain %+.4g ± %.2g over %zu sets (in sample "
        "%+.4g): %s\nhand: %s\nreport: %s\n",
        r.start.objective, r.best.objective, 100 * (r.best.objective / r.start.objective - 1),
        r.best_replicates.sd, r.evaluations, r.wall_s, r.stop_reason.c_str(),
        r.holdout.objective.gain, r.holdout.objective.gain_se, r.holdout.seeds.size(),
        r.holdout.objective.in_sample_gain,
        !r.holdout.error.empty() ? "not evaluated"
        : r.holdout.holds        ? "holds"
                                 : "does not hold",
        outs.hand_yaml.c_str(), outs.report_md.c_str()));
  }
}

cli::Command reg("optimize", 60, [](CLI::App& app) {
  auto o = std::make_shared<OptimizeCli>();
  auto* c = app.add_subcommand(
      "optimize", "Optimise a hand variant's parameters for η/MSSV/MVM (NLopt), spec in YAML");
  c->add_option("spec", o->spec, "Optimisation spec (YAML; optimize/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--hand", o->hand, "Start hand file; else the spec's hand:, else the default");
  c->add_option("--out", o->out, "Output folder (journal, optimised hand, report)")->required();
  c->add_flag("--resume", o->resume, "Continue the run whose journal is in --out");
  c->add_flag("--json", o->json, "Print result.json on stdout");
  c->add_option("--threads", o->threads, "Threads per evaluation (0: all cores)")
      ->capture_default_str();
  c->callback([o] { run(*o); });
});

}  // namespace
