// `foldhand study sweep SPEC --out DIR [--shard K/N]`: a design sweep over hand parameters
// (studies/sweep/sweep_run.hpp). Registered by path under `study` (cli/command.hpp).
#include "cli/command.hpp"
#include "cli/flag_errors.hpp"
#include "cli/hand_input.hpp"
#include "model/io/output_lock.hpp"
#include "studies/sweep/sweep_run.hpp"

namespace {

using namespace foldhand;

struct SweepCli {
  std::string spec, hand, out = "out/sweep", shard = "1/1";
  int threads = 0;
  bool retry_failed = false, dry_run = false;
};

cli::Command reg("study sweep", 1, [](CLI::App& parent) {
  auto o = std::make_shared<SweepCli>();
  auto* study = &parent;
  auto* c = study->add_subcommand(
      "sweep",
      "Grid or Sobol' design over hand parameters, each point evaluated for the spec's "
      "metrics; shardable, resumable (studies/README.md)");
  c->add_option("SPEC", o->spec, "Sweep spec (YAML)")->required();
  c->add_option("--out", o->out, "Output folder (a shard's folder when sharded)")
      ->capture_default_str();
  c->add_option("--shard", o->shard,
                "K/N: evaluate only the points i with i mod N = K-1 (merge the N folders with "
                "`foldhand study merge`)")
      ->capture_default_str();
  c->add_option("--hand", o->hand, "Hand file; overrides the spec's `hand:`");
  c->add_option("--threads", o->threads, "Threads inside each point (0: all cores)")
      ->capture_default_str();
  c->add_flag("--retry-failed", o->retry_failed,
              "Recompute points recorded as failed (otherwise they count as done on resume)");
  c->add_flag("--dry-run", o->dry_run,
              "Check the spec and print this shard's design points (CSV); evaluate and write "
              "nothing");
  c->callback([o] {
    const studies::sweep::Shard shard = cli::with_flag_names(
        {{"shard", "--shard"}}, [&] { return studies::sweep::parse_shard(o->shard); });
    const std::string hand_path =
        o->hand.empty() ? studies::sweep::read_spec_hand_path(o->spec) : o->hand;
    cli::HandInput hand = cli::load_hand_input(hand_path);
    studies::sweep::SweepInput in;
    in.spec = studies::sweep::load_sweep_spec(o->spec, hand.hand);
    in.hand = std::move(hand.hand);
    in.hand_source = hand.source;
    in.hand_sha256 = hand.sha256;
    if (o->dry_run) {
      uint64_t owned = 0;
      for (uint64_t i = 0; i < in.spec.points; ++i) owned += studies::sweep::shard_owns(shard, i);
      cli::emit(std::to_string(in.spec.points) + " design points, " + std::to_string(owned) +
                " in shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n) +
                " (dry run: nothing evaluated or written)\n" +
                studies::sweep::design_csv(in.spec, shard));
      return;
    }
    const io::OutputLock lock(o->out);  // shards into one folder would interleave points
    studies::sweep::SweepRunOptions opt;
    opt.out_dir = o->out;
    opt.shard = shard;
    opt.threads = o->threads;
    opt.retry_failed = o->retry_failed;
    const auto sum = studies::sweep::run_sweep(in, opt);
    if (!sum.report.empty()) cli::emit("report: " + sum.report + "\n");
  });
});

}  // namespace
