// `foldhand hand export --format urdf|mjcf [FILE] [--density-kg-m3 R] [--out PATH]`: the hand as
// a URDF (ROS: RViz, MoveIt, Gazebo) or an MJCF (MuJoCo) model (model/export/). A subcommand of
// `hand` (cli/hand.cpp), in its own file.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/export/hand_description.hpp"
#include "model/export/mjcf_writer.hpp"
#include "model/export/palm_coupling.hpp"
#include "model/export/urdf_writer.hpp"
#include "model/io/input_error.hpp"
#include "model/io/version.hpp"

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
  if (!(o.density_kg_m3 > 0)) throw InputError("", 0, "--density-kg-m3", "must be a number > 0");
  const cli::HandInput in = cli::load_hand_input(o.file);
  ex::DescriptionOptions dopt;
  dopt.density_kg_m3 = o.density_kg_m3;
  const ex::HandDescription d = ex::describe_hand(in.hand, dopt);
  const std::string provenance =
      std::string("foldhand ") + kVersion + ", hand " + in.source + ", sha256 " + in.sha256;
  if (o.format == "urdf") {
    cli::emit(ex::write_urdf(d, provenance), o.out);
    return;
  }
  // MJCF: the palm's one servo through the fold table (≈ 0.5 s of palm equilibria); a palm
  // without equilibria gets one actuator per frame instead, and says so.
  std::optional<ex::PalmCoupling> palm;
  try {
    palm = ex::fit_palm_coupling(in.hand);
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "foldhand hand export: no palm fold table (%s); each frame gets its own "
                 "actuator\n",
                 e.what());
  }
  cli::emit(ex::write_mjcf(d, provenance, palm ? &*palm : nullptr), o.out);
}

cli::Command reg(21, [](CLI::App& app) {
  CLI::App* hand = app.get_subcommand("hand");  // registered by cli/hand.cpp (order 20)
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
