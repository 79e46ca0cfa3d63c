// `foldhand study paper`: the paper study on a hand (studies/paper_study.hpp).
#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/io/output_lock.hpp"
#include "studies/paper_study.hpp"

namespace {

using namespace foldhand;

struct StudyCli {
  std::string hand;
  studies::PaperStudyOptions paper;
};

cli::Command reg("study", 10, [](CLI::App& app) {
  auto o = std::make_shared<StudyCli>();
  auto* study = app.add_subcommand("study", "Studies: the paper's analyses on a hand");
  study->require_subcommand(1);
  auto* paper = study->add_subcommand(
      "paper", "Everything the paper computes, beside the paper's figures, in one report folder");
  paper->add_option("--hand", o->hand, "Hand file (YAML); the built-in default when omitted");
  paper->add_option("--out", o->paper.out_dir, "Output folder")->capture_default_str();
  paper->add_flag("--quick", o->paper.quick, "Smoke run with small sample counts");
  paper->add_option("--seed", o->paper.seed, "Seed of every random draw")->capture_default_str();
  paper->add_option("--samples", o->paper.workspace_samples,
                    "Workspace samples per finger (default 2^18, quick 2^12)");
  paper->add_option("--grasp-samples", o->paper.grasp_samples,
                    "Postures per Table I cell (default 2^19, quick 2^17)");
  paper->callback([o] {
    const cli::HandInput in = cli::load_hand_input(o->hand);
    const io::OutputLock lock(o->paper.out_dir);  // one writer per report folder
    const std::string md = studies::run_paper_study({in.hand, in.source, in.sha256}, o->paper);
    cli::emit("report: " + md + "\n");
  });
});

}  // namespace
