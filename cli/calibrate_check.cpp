// `foldhand calibrate check calib.json [--hand F] [--max-age-days N]`: which sensors of the hand
// the calibration covers, which are missing, stale, undated or fitted on another front end; exit
// 2 when `foldhand firmware` would refuse it (the same function decides: calibrate/coverage.hpp).
#include <iostream>
#include <memory>

#include "calibrate/coverage.hpp"
#include "calibrate/dates.hpp"
#include "cli/command.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"

namespace {

using namespace foldhand;

struct CheckCli {
  std::string file, hand_file, today;
  int max_age_days = -1;
  bool json = false;
};

void run_check(const CheckCli& o) {
  const calibrate::CalibrationSet set = calibrate::read_calibration_json(o.file);
  const model::Hand hand =
      o.hand_file.empty() ? model::default_hand() : model::load_hand_file(o.hand_file);
  calibrate::CoverageOptions opt;
  opt.max_age_days = o.max_age_days;
  if (o.today.empty()) {
    opt.today_days = calibrate::today_days_utc();
  } else {
    const auto d = calibrate::parse_date_days(o.today);
    if (!d) throw InputError("", 0, "--today", "expected YYYY-MM-DD, got '" + o.today + "'");
    opt.today_days = *d;
  }
  const calibrate::CoverageReport rep = calibrate::check_coverage(
      hand, o.hand_file.empty() ? "<default hand>" : o.hand_file, set, opt);
  if (o.json)
    std::cout << rep.json();
  else
    std::cout << rep.text(o.file);
  // Refused: the same InputError firmware would raise → "foldhand: error: …", exit 2.
  calibrate::require_coverage(rep, o.file);
}

cli::Command reg("calibrate check", 2, [](CLI::App& parent) {
  auto* calibrate = &parent;
  auto o = std::make_shared<CheckCli>();
  auto* c = calibrate->add_subcommand(
      "check",
      "Which of the hand's sensors a calibration covers; exit 2 if foldhand firmware would "
      "refuse it");
  c->add_option("CALIB", o->file, "Calibration JSON")->required();
  c->add_option("--hand", o->hand_file, "Hand file (YAML); default: the paper's Folding Hand");
  c->add_option("--max-age-days", o->max_age_days,
                "Refuse calibrations dated more than N days before today (and undated ones)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--today", o->today, "Today's date YYYY-MM-DD (default: the system clock, UTC)");
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] { run_check(*o); });
});

}  // namespace
