// `foldhand hand export --format urdf|mjcf [FILE] [--density-kg-m3 R] [--out PATH]`: the hand as
// a URDF (ROS: RViz, MoveIt, Gazebo) or an MJCF (MuJoCo) model (model/export/). A subcommand of
// `hand` (cli/hand.cpp), in its own file.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/export/export_hand.hpp"
#include "model/io/input_error.hpp"

namespace {

using namespace foldhand;
namespace ex = foldhand::model::exporting;

struct ExportOptions {
  std::string file;
  std::string format;
  double density_kg_m3 = ex::DescriptionOptions{}.density_kg_m3;
  std::string out;
};

void run(const ExportOptions& o) {
  if (o.format != "urdf" && o.format != "mjcf")
    throw InputError("", 0, "--format",
                     "'" + o.format + "' is not a format; expected urdf or mjcf");
  if (!(o.density_kg_m3 > 0) || !std::isfinite(o.density_kg_m3))
    throw InputError("", 0, "--density-kg-m3", "must be a finite number > 0");
  const cli::HandInput in = cli::load_hand_input(o.file);
  ex::DescriptionOptions dopt;
  dopt.density_kg_m3 = o.density_kg_m3;
  const ex::ExportedHand e = ex::export_hand(
      in.hand, o.format == "urdf" ? ex::ExportFormat::kUrdf : ex::ExportFormat::kMjcf, in.source,
      in.sha256, dopt);
  if (!e.warning.empty()) std::fprintf(stderr, "foldhand hand export: %s\n", e.warning.c_str());
  cli::emit(e.text, o.out);
}

cli::Command reg("hand export", 1, [](CLI::App& parent) {
  CLI::App* hand = &parent;
  auto opts = std::make_shared<ExportOptions>();
  auto* c = hand->add_subcommand(
      "export",
      "Write the hand as a URDF (ROS) or MJCF (MuJoCo) model (the built-in hand if no "
      "FILE)");
  c->add_option("FILE", opts->file, "Hand file (YAML)");
  c->add_option("--format", opts->format, "urdf or mjcf")->required();
  c->add_option("--density-kg-m3", opts->density_kg_m3,
                "Density of the links' solid boxes, for masses and inertias [estimate: PLA]");
  c->add_option("--out", opts->out, "Output file (written atomically; default stdout)");
  c->callback([opts] { run(*opts); });
});

}  // namespace
