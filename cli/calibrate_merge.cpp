// `foldhand calibrate merge A.json B.json … --out calib.json [--prefer FILE|newest] [--hand F]`:
// per-sensor calibrations from several fits combined into one file (calibrate/merge.hpp).
#include <iostream>
#include <memory>

#include "calibrate/merge.hpp"
#include "cli/command.hpp"
#include "cli/flag_errors.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"

namespace {

using namespace foldhand;

struct MergeCli {
  std::vector<std::string> files, prefer;
  std::string out, hand_file;
};

void run_merge(const MergeCli& o) {
  std::vector<calibrate::MergeInput> inputs;
  for (const auto& f : o.files) {
    const std::string text = io::read_file(f);
    inputs.push_back({f, io::sha256_hex(text), calibrate::parse_calibration_json(text, f)});
  }
  calibrate::MergeOptions opt;
  std::string options = "merge";
  for (const auto& f : o.files) options += " " + f;
  for (const auto& p : o.prefer) {
    options += " --prefer " + p;
    if (p == "newest")
      opt.prefer_newest = true;
    else
      opt.prefer.push_back(p);
  }
  model::Hand hand;
  if (!o.hand_file.empty()) {
    hand = model::load_hand_file(o.hand_file);
    opt.hand = &hand;
    opt.hand_source = o.hand_file;
    options += " --hand " + o.hand_file;
  }
  opt.options_text = options;
  const calibrate::MergeResult r =
      cli::with_flag_names({{"inputs", "CALIB"}, {"prefer", "--prefer"}},
                           [&] { return calibrate::merge_calibrations(inputs, opt); });
  io::write_file_atomic(o.out, calibrate::calibration_to_json(r.set));
  std::cerr << "foldhand calibrate merge: wrote " << o.out << " (" << r.set.sensors.size()
            << " sensors:";
  for (const auto& s : r.set.sensors) std::cerr << " " << s.sensor;
  std::cerr << ")\n";
  for (const auto& n : r.notes) std::cerr << "  " << n << "\n";
}

cli::Command reg("calibrate merge", 1, [](CLI::App& parent) {
  auto* calibrate = &parent;
  auto o = std::make_shared<MergeCli>();
  auto* c = calibrate->add_subcommand(
      "merge",
      "Combine calibration files of different sensors (fitted on different days) into one");
  c->add_option("CALIB", o->files, "Calibration JSON files")->required()->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "Merged calibration JSON to write (atomically)")->required();
  c->add_option("--prefer", o->prefer,
                "Which copy of a sensor in several files wins: FILE (as listed; repeatable, "
                "first wins) or 'newest' (latest date)");
  c->add_option("--hand", o->hand_file,
                "Hand file: check each sensor's front end against its own (else all must share "
                "one) and order sensors as the hand does")
      ->check(CLI::ExistingFile);
  c->callback([o] { run_merge(*o); });
});

}  // namespace
