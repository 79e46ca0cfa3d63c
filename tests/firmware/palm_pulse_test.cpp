// Issue 14, item 4: one servo mapping. `foldhand palm --json` and hand_params.h give the same palm
// pulses row for row (within 1 µs) for palm-servo direction +1 and −1, and the wound (adducted)
// row sits at the end the hand file's rule names (direction +1: a longer pulse winds). Also the
// palm paths on hands that do not fold (a fixed palm) and on three- and six-finger hands.
#include <nlohmann/json.hpp>
#include <regex>

#include "firmware_fixture.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/palm/servo_map.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/palm_variant_hands.hpp"

namespace foldhand::firmware::testing {
namespace {

using foldhand::testing::kPi;
using foldhand::testing::run_cli;

long long macro(const std::string& text, const std::string& name) {
  std::smatch m;
  const std::regex re("#define " + name + " \\(?(-?[0-9]+)\\)?");
  if (!std::regex_search(text, m, re)) throw std::runtime_error("macro " + name + " not found");
  return std::stoll(m[1]);
}

// HAND_PALM_ROW_rr_PULSE_US in row order.
std::vector<long long> header_palm_pulses(const std::string& text) {
  std::vector<long long> out;
  for (int r = 0;; ++r) {
    const std::string name =
        std::string("HAND_PALM_ROW_") + (r < 10 ? "0" : "") + std::to_string(r) + "_PULSE_US";
    if (text.find("#define " + name + " ") == std::string::npos) break;
    out.push_back(macro(text, name));
  }
  return out;
}

std::string write_hand(const model::Hand& h, const std::string& tag) {
  const std::string dir = scratch_dir(tag);
  const std::string path = dir + "/hand.yaml";
  write_text(path, model::hand_to_yaml(h));
  return path;
}

nlohmann::json palm_json(const std::string& hand_path, int rows) {
  const auto r = run_cli("palm --hand '" + hand_path + "' --json --rows " + std::to_string(rows),
                         /*merge_stderr=*/false);
  EXPECT_EQ(r.status, 0) << r.out;
  return nlohmann::json::parse(r.out);
}

// The hand file's rule, stated here on its own (model/hand/hand.hpp: "+1: longer pulse winds the
// tendon"): the palm's wound end is the longer pulse for +1, the shorter for −1, and a release
// angle a from it moves the pulse by a / travel of the span towards the other end.
double rule_pulse(const model::Servo& s, double release_rad) {
  const double wound = s.direction > 0 ? s.pulse_max_us : s.pulse_min_us;
  return wound - s.direction * release_rad / s.travel_rad * (s.pulse_max_us - s.pulse_min_us);
}

void expect_cli_and_header_agree(const model::Hand& hand, const std::string& tag) {
  SCOPED_TRACE(hand.name);
  const int rows = HeaderOptions{}.palm_rows;
  const std::string text = generate_hand_params_header(make_inputs(hand), HeaderOptions{}).text;
  const std::vector<long long> hp = header_palm_pulses(text);
  const nlohmann::json j = palm_json(write_hand(hand, tag), rows);
  ASSERT_EQ(hp.size(), static_cast<size_t>(rows));
  ASSERT_EQ(j["rows"].size(), static_cast<size_t>(rows));
  const model::Servo& s = hand.servos[static_cast<size_t>(hand.servo_index(hand.palm.servo))];
  for (int r = 0; r < rows; ++r) {
    const auto& row = j["rows"][static_cast<size_t>(r)];
    const double cli = row["pulse_us"].get<double>();
    EXPECT_NEAR(cli, static_cast<double>(hp[static_cast<size_t>(r)]), 1.0) << "row " << r;
    EXPECT_NEAR(cli, rule_pulse(s, row["servo_angle_deg"].get<double>() * kPi / 180), 1e-6)
        << "row " << r;
  }
  // Row 0 is the wound, adducted palm: no release, every moving frame on its compression stop...
  const auto& first = j["rows"][0];
  EXPECT_EQ(first["tendon_release_mm"].get<double>(), 0.0);
  for (const auto& f : hand.palm.frames)
    EXPECT_NEAR(first["frame_angles_deg"][f.name].get<double>(), f.abduction_min_rad * 180 / kPi,
                1e-3)
        << f.name;
  // ... at the winding end by the rule: the longer pulse for +1, the shorter for −1, and the
  // table runs from it towards the other end.
  const double longer = std::max(s.pulse_min_us, s.pulse_max_us);
  const double shorter = std::min(s.pulse_min_us, s.pulse_max_us);
  EXPECT_DOUBLE_EQ(first["pulse_us"].get<double>(), s.direction > 0 ? longer : shorter);
  EXPECT_EQ(hp.front(), std::llround(s.direction > 0 ? longer : shorter));
  EXPECT_EQ(j["wound_pulse_us"].get<double>(), s.direction > 0 ? longer : shorter);
  for (size_t r = 1; r < hp.size(); ++r)
    EXPECT_LT((hp[r] - hp[r - 1]) * s.direction, 0)
        << "row " << r << " moves towards the wound end";
}

TEST(PalmPulses, CliAndHeaderAgreeForDirectionPlusOne) {
  const model::Hand h = model::default_hand();
  ASSERT_EQ(h.servos[static_cast<size_t>(h.servo_index(h.palm.servo))].direction, 1);
  expect_cli_and_header_agree(h, "pulse-plus");
}

TEST(PalmPulses, CliAndHeaderAgreeForDirectionMinusOne) {
  expect_cli_and_header_agree(foldhand::testing::reversed_palm_servo_hand(), "pulse-minus");
}

TEST(PalmPulses, CliAndHeaderAgreeOnThreeAndSixFingerHands) {
  expect_cli_and_header_agree(foldhand::testing::three_finger_hand(), "pulse-three");
  expect_cli_and_header_agree(foldhand::testing::six_finger_hand(), "pulse-six");
}

// The map itself against the hand file's rule and the header's HAND_SERVO_* ends.
TEST(ServoMap, EndsAndInverseFollowTheHandFileRule) {
  for (int dir : {1, -1}) {
    model::Servo s;
    s.name = "s";
    s.pulse_min_us = 600;
    s.pulse_max_us = 2400;
    s.travel_rad = kPi;
    s.direction = dir;
    const model::ServoMap m(s);
    // Winding from the released end: +1 starts at the short pulse and winds with longer ones.
    EXPECT_DOUBLE_EQ(m.pulse_at_winding_us(0.0), dir > 0 ? 600.0 : 2400.0);
    EXPECT_DOUBLE_EQ(m.pulse_at_winding_us(kPi), dir > 0 ? 2400.0 : 600.0);
    EXPECT_DOUBLE_EQ(m.pulse_at_winding_us(kPi / 4), dir > 0 ? 1050.0 : 1950.0);
    EXPECT_DOUBLE_EQ(m.pulse_at_release_us(0.0), m.wound_pulse_us());
    EXPECT_DOUBLE_EQ(m.pulse_at_release_us(kPi / 4), rule_pulse(s, kPi / 4));
    for (double p : {600.0, 1234.5, 2400.0}) {
      EXPECT_NEAR(m.pulse_at_winding_us(m.winding_at_pulse_rad(p)), p, 1e-9);
      EXPECT_NEAR(m.pulse_at_release_us(m.release_at_pulse_rad(p)), p, 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(model::pulley_tendon_m(0.5, 0.008), 0.004);
  EXPECT_DOUBLE_EQ(model::pulley_angle_rad(0.004, 0.008), 0.5);
  model::Servo bad;
  bad.pulse_min_us = 2000;
  bad.pulse_max_us = 1000;
  bad.travel_rad = 1;
  EXPECT_THROW(model::ServoMap{bad}, std::invalid_argument);
}

// ---------------------------------------------------------------- a fixed palm

TEST(FixedPalm, FoldTableRefusesAndEquilibriumIsTheOnePosture) {
  const model::Hand h = foldhand::testing::fixed_palm_hand();
  EXPECT_FALSE(model::palm_folds(h));
  EXPECT_TRUE(model::palm_folds(model::default_hand()));
  try {
    model::palm_fold_table(h, 11);
    ADD_FAILURE() << "palm_fold_table accepted a palm without a servo";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fold (no palm servo)"), std::string::npos)
        << e.what();
  }
  const model::PalmGeometry g = model::make_palm_geometry(h);
  const model::PalmEquilibrium eq = model::solve_palm_equilibrium(g, 0.0);
  ASSERT_EQ(eq.state.frame_angles.size(), 1u);
  EXPECT_EQ(eq.state.frame_angles[0], 0.0);
  EXPECT_EQ(eq.servo_torque_nm, 0.0);
}

TEST(FixedPalm, HeaderSaysThePalmDoesNotFoldAndCompiles) {
  const model::Hand h = foldhand::testing::fixed_palm_hand();
  // Even a palm table handed in by mistake is not used: the palm has no servo to index it by.
  FirmwareInputs in = make_inputs(h, /*with_palm=*/false);
  in.palm = model::palm_fold_table(model::default_hand(), 11);
  const GeneratedHeader g = generate_hand_params_header(in, HeaderOptions{});
  EXPECT_FALSE(g.has_palm);
  EXPECT_EQ(macro(g.text, "HAND_PALM_FOLDS"), 0);
  EXPECT_EQ(macro(g.text, "HAND_PALM_AVAILABLE"), 0);
  EXPECT_NE(g.text.find("does not fold (no palm servo)"), std::string::npos);
  EXPECT_EQ(g.text.find("HAND_PALM_ROWS"), std::string::npos);
  EXPECT_EQ(macro(g.text, "HAND_SERVO_COUNT"), 5);
  const std::string use = R"(#include "hand_params.h"
int use(void);
int use(void) {
  int32_t acc = 0;
  uint8_t i;
  for (i = 0; i < HAND_FINGER_COUNT; ++i)
    acc += hand_finger_tendon_um_to_pulse_us(i, hand_finger_pulse_to_tendon_um(i, 1500));
#if HAND_PALM_FOLDS || HAND_PALM_AVAILABLE
#error "a fixed palm has no palm table"
#endif
  return acc;
}
)";
  std::string log;
  EXPECT_EQ(compile_against(g.text, "gcc -std=c99 " + kStrict, use, &log, "fixed"), 0) << log;
  EXPECT_EQ(compile_against(g.text, "g++ -x c++ -std=c++11 " + kStrict, use, &log, "fixed"), 0)
      << log;
  EXPECT_EQ(compile_against(g.text, kArmCc + " -O2", use, &log, "fixed"), 0) << log;
  // A folding palm says HAND_PALM_FOLDS 1, with or without its table.
  const std::string d = generate_hand_params_header(make_inputs(model::default_hand()), {}).text;
  EXPECT_EQ(macro(d, "HAND_PALM_FOLDS"), 1);
  const std::string n =
      generate_hand_params_header(make_inputs(model::default_hand(), false), {}).text;
  EXPECT_EQ(macro(n, "HAND_PALM_FOLDS"), 1);
  EXPECT_EQ(macro(n, "HAND_PALM_AVAILABLE"), 0);
}

// Through the CLI, on the struct above and on the shipped example: `palm` prints the one posture
// and the reason (exit 0: the hand is valid), refuses a plot it cannot draw (exit 2, nothing
// written); `firmware` writes a header without a palm table that compiles.
TEST(FixedPalm, CliPalmAndFirmware) {
  const std::string dir = scratch_dir("fixed-cli");
  write_text(dir + "/struct.yaml", model::hand_to_yaml(foldhand::testing::fixed_palm_hand()));
  for (const std::string& hand :
       {dir + "/struct.yaml",
        std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/fixed_palm_three_fingers.yaml"}) {
    SCOPED_TRACE(hand);
    auto r = run_cli("palm --hand '" + hand + "'");
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("does not fold (no palm servo)"), std::string::npos) << r.out;
    r = run_cli("palm --hand '" + hand + "' --json", false);
    ASSERT_EQ(r.status, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_FALSE(j["folds"].get<bool>());
    ASSERT_EQ(j["rows"].size(), 1u);
    EXPECT_FALSE(j["rows"][0].contains("pulse_us"));
    EXPECT_EQ(j["rows"][0]["frame_angles_deg"]["middle"].get<double>(), 0.0);
    r = run_cli("palm --hand '" + hand + "' --plot '" + dir + "/palm.png'");
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("foldhand: error:"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/palm.png"));

    const model::Hand h = model::load_hand_file(hand);
    write_text(dir + "/calib.json", calibrate::calibration_to_json(make_calibration(h)));
    std::string log;
    ASSERT_EQ(run(std::string("'") + FOLDHAND_CLI + "' firmware --hand '" + hand + "' --calib '" +
                      dir + "/calib.json' --out '" + dir + "/hand_params.h'",
                  &log),
              0)
        << log;
    const std::string text = read_text(dir + "/hand_params.h");
    EXPECT_EQ(macro(text, "HAND_PALM_FOLDS"), 0);
    EXPECT_EQ(macro(text, "HAND_PALM_AVAILABLE"), 0);
    EXPECT_EQ(macro(text, "HAND_FINGER_COUNT"), static_cast<long long>(h.fingers.size()));
    EXPECT_EQ(compile_against(text, "gcc -std=c99 " + kStrict,
                              "#include \"hand_params.h\"\nint x(void);\nint x(void) { return "
                              "HAND_PALM_FOLDS + HAND_FINGER_COUNT; }\n",
                              &log, "fixed-cli"),
              0)
        << log;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace foldhand::firmware::testing
