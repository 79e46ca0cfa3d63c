// `foldhand grasp`: grasping workspace, η and MSSV/MVM of one configuration Ω (Sec. III.A–B).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/grasp_json.hpp"
#include "cli/hand_input.hpp"

namespace {

using namespace foldhand;

struct GraspCli {
  std::string hand, config = "1,2,3", palm = "adducted", sampler = "sobol", estimator = "plain";
  model::grasp::GraspOptions options;
  bool json = false;
};

void run(const GraspCli& o) {
  const cli::HandInput in = cli::load_hand_input(o.hand);
  model::grasp::GraspConfiguration cfg;
  cfg.fingers = model::grasp::parse_finger_list(o.config, in.hand, "--config");
  cfg.palm = model::grasp::parse_palm_mode(o.palm);
  model::grasp::GraspOptions opt = o.options;
  opt.sampler = model::parse_sampler_kind(o.sampler);
  opt.estimator = model::grasp::parse_grasp_estimator(o.estimator);
  const auto r = model::grasp::grasp_analysis(in.hand, cfg, opt);
  if (o.json) {
    auto j = cli::grasp_result_json(r);
    j["hand_file"] = in.source;
    j["hand_sha256"] = in.sha256;
    cli::emit(j.dump(2) + "\n");
    return;
  }
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "Grasp configuration (%s), palm %s, %llu postures (%s, seed %llu)\n"
      "  instances  %llu (%.1f %%)\n  eta        %.4f ± %.4f   (hull; voxel %.4f)\n"
      "  V_P / V_r  %.2f / %.2f cm^3\n  MSSV       %.5f   (p10 %.5f, p50 %.5f, p90 %.5f)\n"
      "  MVM        %.6f  (p10 %.6f, p50 %.6f, p90 %.6f)\n",
      o.config.c_str(), o.palm.c_str(), static_cast<unsigned long long>(r.samples),
      o.sampler.c_str(), static_cast<unsigned long long>(opt.seed),
      static_cast<unsigned long long>(r.instances),
      r.samples ? 100.0 * r.instances / r.samples : 0.0, r.eta, r.eta_se, r.eta_voxel,
      r.grasp_hull_m3 * 1e6, r.reach_hull_m3 * 1e6, r.quality.ssv.mean, r.quality.ssv.p10,
      r.quality.ssv.p50, r.quality.ssv.p90, r.quality.vm.mean, r.quality.vm.p10, r.quality.vm.p50,
      r.quality.vm.p90);
  std::string text(buf);
  if (opt.estimator == model::grasp::GraspEstimator::kRefined) {
    std::snprintf(buf, sizeof buf,
                  "  refined    %llu more postures tested near P's hull, %llu more grasps in P\n",
                  static_cast<unsigned long long>(r.tested - r.samples),
                  static_cast<unsigned long long>(r.refined_instances));
    text += buf;
  }
  cli::emit(text + "  (G in metres; ± one standard error over replicates)\n");
}

cli::Command reg("grasp", 50, [](CLI::App& app) {
  auto o = std::make_shared<GraspCli>();
  auto* c = app.add_subcommand("grasp", "Grasping workspace, eta, MSSV and MVM of a configuration");
  c->add_option(
       "--config", o->config,
       "Fingers of the configuration: names (thumb,index,middle) or 1-based numbers (1,2,3)")
      ->capture_default_str();
  c->add_option("--palm", o->palm, "Palm state: adducted (U) or folding (F)")
      ->check(CLI::IsMember({"adducted", "folding"}))
      ->capture_default_str();
  c->add_option("--hand", o->hand, "Hand file (YAML); the built-in default when omitted");
  c->add_option("--samples", o->options.samples, "Hand postures sampled")->capture_default_str();
  c->add_option("--seed", o->options.seed, "Seed")->capture_default_str();
  c->add_option("--sampler", o->sampler)->check(CLI::IsMember({"sobol", "random"}));
  c->add_option("--replicates", o->options.replicates)->check(CLI::Range(1, 64));
  c->add_option("--estimator", o->estimator,
                "plain: every posture uniform; refined: the same, then more postures near the "
                "grasping workspace's hull for eta (MSSV and MVM from the uniform ones); "
                "adaptive: importance sampling")
      ->check(CLI::IsMember({"plain", "refined", "adaptive"}))
      ->capture_default_str();
  c->add_option("--tendon-tension-n", o->options.tendon_tension_n, "Nominal flexor tension")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--mu", o->options.friction_mu, "Friction coefficient (default: the hand's)");
  c->add_flag("--epsilon", o->options.compute_epsilon, "Also Ferrari-Canny epsilon per instance");
  c->add_option("--threads", o->options.threads)->check(CLI::Range(0, 256));
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] { run(*o); });
});

}  // namespace
