// `foldhand workspace`: reachable workspace of a hand state (Fig. 3b–d) by Monte Carlo, volumes
// by Quickhull and voxel occupancy with replicate standard errors.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/io/version.hpp"
#include "model/workspace/workspace_export.hpp"

namespace {

using namespace foldhand;

struct WorkspaceCli {
  std::string hand, state = "folding", sampler = "sobol", ply, plot;
  uint64_t samples = 1u << 18, seed = 1;
  int replicates = 4, threads = 0;
  double voxel_mm = 2.0;
  bool json = false;
};

void run(const WorkspaceCli& o) {
  const cli::HandInput in = cli::load_hand_input(o.hand);
  model::WorkspaceOptions w;
  w.state = model::parse_hand_state(o.state);
  w.sampler = model::parse_sampler_kind(o.sampler);
  w.samples = o.samples;
  w.seed = o.seed;
  w.replicates = o.replicates;
  w.threads = o.threads;
  w.voxel_size_m = o.voxel_mm * 1e-3;
  w.keep_points = !o.ply.empty() || !o.plot.empty();
  const auto t0 = std::chrono::steady_clock::now();
  if (w.sampler == model::SamplerKind::kSobol) {
    const uint64_t per = w.samples / static_cast<uint64_t>(w.replicates);
    if (per & (per - 1))
      std::cerr << "foldhand workspace: note: " << per
                << " samples per replicate is not a power of 2; Sobol' balance is best at 2^m\n";
  }
  // One line per finished block of samples (finger × replicate), so a run of 10^7 samples shows
  // that it is moving; the hulls and voxel unions after the last block take a fraction of it.
  w.progress = [&](int done, int total) {
    std::fprintf(stderr, "foldhand workspace: %d/%d sample blocks done (%.0f s)\n", done, total,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  const model::WorkspaceResult r = model::reachable_workspace(in.hand, w);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "foldhand workspace: %s, %llu samples per finger, %.4f s\n", o.state.c_str(),
               static_cast<unsigned long long>(o.samples), secs);
  if (!o.ply.empty()) cli::emit(model::workspace_to_ply(r), o.ply);
  if (!o.plot.empty())
    model::plot_workspace(&in.hand, r, o.plot, "Reachable workspace, " + o.state);
  if (o.json) {
    cli::emit(model::workspace_to_json(r, {in.source, in.sha256}).dump(2) + "\n");
    return;
  }
  char buf[256];
  std::string out = "Reachable workspace of " + in.hand.name + ", state " + o.state + " (" +
                    o.sampler + ", seed " + std::to_string(o.seed) + ", " +
                    std::to_string(o.samples) + " samples per finger in " +
                    std::to_string(o.replicates) + " replicates)\n";
  out += "              hull [cm^3]          voxel [cm^3] (h = " +
         std::to_string(o.voxel_mm).substr(0, 4) + " mm)\n";
  for (const auto& f : r.fingers) {
    std::snprintf(buf, sizeof buf, "%-10s %9.2f ± %-7.2f  %9.2f ± %.2f\n", f.name.c_str(),
                  f.volume.hull_m3 * 1e6, f.volume.hull_se_m3 * 1e6, f.volume.voxel_m3 * 1e6,
                  f.volume.voxel_se_m3 * 1e6);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "%-10s %9.2f ± %-7.2f  %9.2f ± %.2f\n", "hand",
                r.hand.hull_m3 * 1e6, r.hand.hull_se_m3 * 1e6, r.hand.voxel_m3 * 1e6,
                r.hand.voxel_se_m3 * 1e6);
  out += buf;
  out += "(± one standard error over the replicates; hand = union of the fingers' sets)\n";
  cli::emit(out);
}

cli::Command reg("workspace", 40, [](CLI::App& app) {
  auto o = std::make_shared<WorkspaceCli>();
  auto* c = app.add_subcommand("workspace",
                               "Reachable workspace (Fig. 3b-d): Monte Carlo, "
                               "Quickhull and voxel volumes");
  c->add_option("--hand", o->hand, "Hand file (YAML); the built-in default when omitted");
  c->add_option("--state", o->state, "Hand state")
      ->check(CLI::IsMember({"fixed", "compliant", "folding"}));
  c->add_option("--samples", o->samples, "Samples per finger (split over the replicates)")
      ->check(CLI::Range(uint64_t(16), uint64_t(1) << 32));
  c->add_option("--seed", o->seed, "Seed of the random draws (recorded in the output)");
  c->add_option("--sampler", o->sampler, "Point set")->check(CLI::IsMember({"sobol", "random"}));
  c->add_option("--replicates", o->replicates, "Independent replicates for the standard error")
      ->check(CLI::Range(1, 64));
  c->add_option("--voxel-mm", o->voxel_mm, "Voxel edge for the occupancy volume")
      ->check(CLI::PositiveNumber);
  c->add_option("--threads", o->threads, "Threads (0: all cores)")->check(CLI::Range(0, 256));
  c->add_option("--ply", o->ply, "Write the samples as a PLY point cloud");
  c->add_option("--plot", o->plot,
                "Write a PNG plot (Fig. 3 style: palmar, front, side and perspective views, the "
                "hand drawn in)");
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] { run(*o); });
});

}  // namespace
