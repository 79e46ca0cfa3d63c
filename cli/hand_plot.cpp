// `foldhand hand plot [FILE] --out P.png [--flexion-frac F] [--palm-frac F] [--base-frac F]`: a
// picture of the hand (model/plot/hand_figure.hpp): palm frames, fingers in the reference and a
// chosen posture, fan axis, mounts and compliant-base axes, in three orthographic views and one
// perspective. A subcommand of `hand` (cli/hand.cpp), in its own file.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "cli/hand_input.hpp"
#include "model/io/input_error.hpp"
#include "model/plot/hand_figure.hpp"

namespace {

using namespace foldhand;
namespace plot = foldhand::model::plot;

struct PlotOptions {
  std::string file;
  std::string out;
  double flexion_frac = 0.5;
  double palm_frac = 0.5;
  double base_frac = 0.5;
  int width = 1600, height = 1200;
};

void check_frac(double v, const char* key) {
  if (!std::isfinite(v) || v < 0 || v > 1)
    throw InputError("", 0, key, "must be a number in [0, 1] (a fraction of the range)");
}

// Refuse an output the plot cannot be renamed into before any work (the plot itself is written
// atomically, so a refusal later would leave nothing behind either, but would exit 1, not 2).
void check_out(const std::string& out) {
  namespace fs = std::filesystem;
  if (out.empty()) throw InputError("", 0, "--out", "a PNG path is required");
  const fs::path p(out);
  std::error_code ec;
  if (fs::is_directory(p, ec))
    throw InputError("", 0, "--out", "'" + out + "' is a directory; expected a PNG file path");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw InputError("", 0, "--out",
                     "cannot write '" + out + "': folder '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError("", 0, "--out",
                     "cannot write '" + out + "': folder '" + dir.string() + "' is not writable");
}

void run(const PlotOptions& o) {
  check_frac(o.flexion_frac, "--flexion-frac");
  check_frac(o.palm_frac, "--palm-frac");
  check_frac(o.base_frac, "--base-frac");
  if (o.width < 400 || o.width > 8000 || o.height < 300 || o.height > 8000)
    throw InputError("", 0, "--width/--height", "expected 400..8000 × 300..8000 pixels");
  check_out(o.out);
  const cli::HandInput in = cli::load_hand_input(o.file);
  plot::HandFigureOptions f;
  f.flexion_frac = o.flexion_frac;
  f.palm_frac = o.palm_frac;
  f.base_frac = o.base_frac;
  f.width = o.width;
  f.height = o.height;
  plot::plot_hand(in.hand, o.out, f);
}

cli::Command reg("hand plot", 2, [](CLI::App& parent) {
  CLI::App* hand = &parent;
  auto opts = std::make_shared<PlotOptions>();
  auto* c = hand->add_subcommand(
      "plot",
      "Draw the hand (the built-in hand if no FILE) as a PNG: palm frames, fingers in the "
      "reference posture (dashed) and a chosen posture (solid), fan axis, mounts, compliant-base "
      "axes; palmar, front, side and perspective views");
  c->add_option("FILE", opts->file, "Hand file (YAML)");
  // Checked in run() (not ->required()) so that a missing --out is refused like every input error.
  c->add_option("--out", opts->out, "PNG to write (atomically; required)");
  c->add_option("--flexion-frac", opts->flexion_frac,
                "Posed flexion joints at this fraction of their range (0 extended, 1 at the limit)")
      ->capture_default_str();
  c->add_option("--palm-frac", opts->palm_frac,
                "Posed palm at this fraction of its fold travel (0 adducted; a fixed palm stays)")
      ->capture_default_str();
  c->add_option("--base-frac", opts->base_frac,
                "Posed compliant bases at this fraction of their range (0.5: the middle)")
      ->capture_default_str();
  c->add_option("--width", opts->width, "Image width in pixels")->capture_default_str();
  c->add_option("--height", opts->height, "Image height in pixels")->capture_default_str();
  c->callback([opts] { run(*opts); });
});

}  // namespace
