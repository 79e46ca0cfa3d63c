// `foldhand firmware`: generates the STM32F103 parameter header (hand_params.h) from a hand file
// and a sensor calibration. The header is written only when every check passed (atomic rename).
#include <iostream>

#include "calibrate/calibration.hpp"
#include "calibrate/coverage.hpp"
#include "calibrate/dates.hpp"
#include "cli/command.hpp"
#include "cli/flag_errors.hpp"
#include "firmware_params/header_generator.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/palm_table.hpp"

namespace {

struct Options {
  std::string hand_file;
  std::string calib_file;
  std::string out_file;
  bool json = false;
  bool no_palm = false;
  int max_age_days = -1;
  std::string today;
  foldhand::firmware::HeaderOptions header;
};

void run(const Options& o) {
  using namespace foldhand;
  firmware::FirmwareInputs in;
  if (o.hand_file.empty()) {
    in.hand = model::default_hand();
    in.hand_source = "<default hand>";
  } else {
    in.hand = model::load_hand_file(o.hand_file);
    in.hand_source = o.hand_file;
  }
  in.calibration = calibrate::read_calibration_json(o.calib_file);
  in.calibration_source = o.calib_file;
  // The same verdict and reasons as `foldhand calibrate check` (calibrate/coverage.hpp).
  calibrate::CoverageOptions cov;
  cov.max_age_days = o.max_age_days;
  if (o.today.empty()) {
    cov.today_days = calibrate::today_days_utc();
  } else {
    const auto d = calibrate::parse_date_days(o.today);
    if (!d) throw InputError("", 0, "--today", "expected YYYY-MM-DD, got '" + o.today + "'");
    cov.today_days = *d;
  }
  const calibrate::CoverageReport coverage =
      calibrate::check_coverage(in.hand, in.hand_source, in.calibration, cov);
  calibrate::require_coverage(coverage, o.calib_file);
  for (const auto& e : coverage.extra)
    std::cerr << "foldhand firmware: note: calibration of '" << e
              << "' ignored (not a sensor of the hand)\n";
  if (o.no_palm) {
    in.palm_note = "generated with --no-palm";
  } else if (!model::palm_folds(in.hand)) {
    in.palm_note = model::palm_fold_refusal(in.hand);  // a fixed palm: HAND_PALM_FOLDS 0
  } else {
    try {
      in.palm = model::palm_fold_table(in.hand, o.header.palm_rows);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(in.hand_source, 0, "palm",
                       std::string("the palm equilibrium failed (") + e.what() +
                           "); fix the palm or generate with --no-palm");
    }
  }
  const firmware::GeneratedHeader h =
      cli::with_flag_names({{"table_points", "--table-points"}, {"palm_rows", "--palm-rows"}},
                           [&] { return firmware::generate_hand_params_header(in, o.header); });
  io::write_file_atomic(o.out_file, h.text);
  if (o.json)
    std::cout << h.summary_json(o.out_file);
  else
    std::cerr << "foldhand firmware: wrote " << o.out_file << " (source hash "
              << h.source_hash.substr(0, 16) << "…)\n";
}

foldhand::cli::Command reg("firmware", 500, [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand("firmware",
                               "Generate the STM32 parameter header (hand_params.h) from a hand "
                               "file and a sensor calibration");
  c->add_option("--hand", o->hand_file, "Hand file (YAML); default: the paper's Folding Hand")
      ->check(CLI::ExistingFile);
  c->add_option("--calib", o->calib_file, "Calibration JSON from `foldhand calibrate fit`")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out_file, "Header to write (e.g. hand_params.h)")->required();
  c->add_flag("--json", o->json, "Print a JSON summary (hash, table errors) on stdout");
  c->add_option("--table-points", o->header.table_points,
                "ADC->force table nodes per sensor (17 or 33)")
      ->check(CLI::IsMember({17, 33}));
  c->add_option("--palm-rows", o->header.palm_rows, "Rows of the palm fold table")
      ->check(CLI::Range(2, 256));
  c->add_option("--max-table-error", o->header.max_table_error_percent_fs,
                "Refuse a force table less accurate than this (% of full scale)")
      ->check(CLI::PositiveNumber);
  c->add_flag("--no-palm", o->no_palm, "Leave the palm fold table out of the header");
  c->add_option("--max-age-days", o->max_age_days,
                "Refuse sensor calibrations dated more than N days before today (and undated "
                "ones), as calibrate check does")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--today", o->today, "Today's date YYYY-MM-DD (default: the system clock, UTC)");
  c->callback([o] { run(*o); });
});

}  // namespace
