// Broken hand files, each refused with the right key and line (expected lines are found by
// locating the defect in the test's own text, expected keys are written out by hand), a hand built
// in code checked too, and every single-line mutation of a valid file handled.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/hand/spring_rate.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"

namespace fm = foldhand::model;
namespace fs = std::filesystem;

namespace {

// ---- broken files ----
// A small complete hand: a middle and an index frame, two fingers, three servos, one sensor.
const char* kSmallHand = R"(name: small test hand
palm:
  hole_radius_l1_mm: 20
  layer_offset_d_mm: 5
  plate_thickness_b_mm: 3
  pulley_radius_mm: 8
  servo: palm_servo
  frames:
    - name: middle
      side: 0
      layer: 0
      abduction_max_deg: 0
    - name: index
      side: 1
      layer: 1
      abduction_min_deg: 0
      abduction_max_deg: 37
      hole_angle_deg: 10
  springs:
    - inner: middle
      outer: index
      spring:
        wire_diameter_mm: 0.7
        outer_diameter_mm: 4
        total_coils: 3
        free_leg_angle_deg: 60
        material: music_wire
        unloaded_angle_deg: 60
  tendons:
    - name: index_side
      route: [middle, index]
fingers:
  - name: index
    frame: index
    mount:
      position_mm: [17, 86, 0]
      rpy_deg: [0, 0, 0]
    base:
      axis: [0, 0, 1]
      min_deg: -18
      max_deg: 18
      spring:
        wire_diameter_mm: 0.4
        outer_diameter_mm: 5
        total_coils: 3
        free_leg_angle_deg: 60
        unloaded_angle_deg: 0
    tendon_pulley_radius_mm: 8
    servo: index_servo
    sensor: index_tip
    phalanges:
      - length_mm: 46
        thickness_mm: 15
        width_mm: 16
        joint_max_deg: 116
        tendon_moment_arm_mm: 6
        dorsal_spring: {anchor_proximal_mm: 6, anchor_distal_mm: 6, bearing_radius_mm: 3, alpha0_deg: 100, rate_n_per_mm: 0.3, free_length_mm: 9}
      - length_mm: 42
        thickness_mm: 14
        width_mm: 15
        joint_max_deg: 104
        contact_at: 0.7
        tendon_moment_arm_mm: 5
        dorsal_spring: {anchor_proximal_mm: 6, anchor_distal_mm: 6, bearing_radius_mm: 3, alpha0_deg: 100, rate_n_per_mm: 0.3, free_length_mm: 9}
  - name: middle
    frame: middle
    mount: {position_mm: [0, 88, 0], rpy_deg: [0, 0, 0]}
    base:
      axis: [0, 0, 1]
      min_deg: -18
      max_deg: 18
      spring: {rate_nmm_per_rad: 6, unloaded_angle_deg: 0}
    tendon_pulley_radius_mm: 8
    servo: middle_servo
    phalanges:
      - length_mm: 48
        thickness_mm: 15
        width_mm: 16
        joint_max_deg: 116
        tendon_moment_arm_mm: 6
        dorsal_spring: {anchor_proximal_mm: 6, anchor_distal_mm: 6, bearing_radius_mm: 3, alpha0_deg: 100, rate_n_per_mm: 0.3, free_length_mm: 9}
servos:
  - name: index_servo
    model: HPS-0618SG
    channel: 0
    pulse_min_us: 500
    pulse_neutral_us: 1500
    pulse_max_us: 2500
    travel_deg: 180
    stall_torque_nmm: 180
  - {name: middle_servo, model: HPS-0618SG, channel: 1, pulse_min_us: 500, pulse_neutral_us: 1500, pulse_max_us: 2500, travel_deg: 180, stall_torque_nmm: 180}
  - {name: palm_servo, model: KST A13-610, channel: 2, pulse_min_us: 500, pulse_neutral_us: 1500, pulse_max_us: 2500, travel_deg: 180, stall_torque_nmm: 600}
sensors:
  - name: index_tip
    finger: index
    model: FlexiForce A101
    full_scale_n: 44.48
    front_end:
      v_ref_v: -1
      feedback_resistance_ohm: 10000
      adc_bits: 12
      adc_reference_v: 3.3
contact:
  friction_mu: 0.8
control:
  thumb_force_setpoint_n: 1.96133
  kp_deg_per_n: 1.5
  kd_deg_s_per_n: 0.05
  loop_period_ms: 10
  output_clamp_deg: 3
  max_fingertip_force_n: 20
  max_tendon_tension_n: 30
envelope:
  length_mm: 203
  width_mm: 72
  thickness_mm: 45
)";

// 1-based line of the `nth` occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle, int nth = 1) {
  size_t at = std::string::npos, from = 0;
  for (int i = 0; i < nth; ++i) {
    at = text.find(needle, from);
    if (at == std::string::npos) return -1;
    from = at + 1;
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Replaces the `nth` occurrence of `from` by `to`; returns the line where it happened.
int edit(std::string& text, const std::string& from, const std::string& to, int nth = 1) {
  const int line = line_of(text, from, nth);
  size_t at = 0;
  for (int i = 0; i < nth; ++i) at = text.find(from, i ? at + 1 : 0);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return line;
}

struct Refusal {
  std::string key;
  int line;
  std::string message;
};

Refusal refuse(const std::string& text) {
  try {
    fm::parse_hand_yaml(text, "broken.yaml");
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.file(), "broken.yaml");
    return {e.key(), e.line(), e.what()};
  }
  ADD_FAILURE() << "accepted a broken hand file";
  return {"", -1, ""};
}

TEST(HandYamlBroken, SmallHandIsValid) {
  fm::Hand h;
  ASSERT_NO_THROW(h = fm::parse_hand_yaml(kSmallHand, "small.yaml"));
  EXPECT_EQ(h.fingers.size(), 2u);
  EXPECT_DOUBLE_EQ(h.fingers[0].phalanges[0].contact_at, 0.5);  // documented default
  EXPECT_DOUBLE_EQ(h.servos[0].period_us, 20000);               // documented default
  EXPECT_EQ(h.fingers[1].sensor, "");
  EXPECT_FALSE(h.fingers[1].base.spring.geometry.has_value());
  EXPECT_DOUBLE_EQ(h.fingers[1].base.spring.rate_nm_per_rad, 6e-3);
}

TEST(HandYamlBroken, UnknownKeySuggestsTheNearest) {
  std::string t = kSmallHand;
  const int line = edit(t, "length_mm: 42", "lenght_mm: 42");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].phalanges[1].lenght_mm");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("did you mean 'length_mm'?"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("broken.yaml:" + std::to_string(line)), std::string::npos);
}

TEST(HandYamlBroken, UnknownTopLevelKey) {
  std::string t = kSmallHand;
  const int line = edit(t, "contact:\n", "contacts:\n");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "contacts");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("did you mean 'contact'?"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, WrongTypeSaysWhatWasExpected) {
  std::string t = kSmallHand;
  const int line = edit(t, "thickness_mm: 14", "thickness_mm: fourteen");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].phalanges[1].thickness_mm");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("expected a number in mm"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, QuotedNumberIsAString) {
  std::string t = kSmallHand;
  const int line = edit(t, "friction_mu: 0.8", "friction_mu: \"0.8\"");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "contact.friction_mu");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, SequenceExpected) {
  std::string t = kSmallHand;
  const int line = edit(t, "route: [middle, index]", "route: middle");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.tendons[0].route");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("expected a sequence"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, MissingRequiredKeyNamesItAndItsMapping) {
  std::string t = kSmallHand;
  edit(t, "        width_mm: 15\n", "");
  const int line = line_of(t, "- length_mm: 42");  // the phalanx mapping begins here
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].phalanges[1].width_mm");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("missing required key"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, MissingValue) {
  std::string t = kSmallHand;
  const int line = edit(t, "pulley_radius_mm: 8", "pulley_radius_mm:");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.pulley_radius_mm");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("missing value"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, NegativeLength) {
  std::string t = kSmallHand;
  const int line = edit(t, "length_mm: 48", "length_mm: -48");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[1].phalanges[0].length_mm");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("expected 1…500 mm, got -48"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, BaseRangeMinAboveMax) {
  std::string t = kSmallHand;
  edit(t, "min_deg: -18", "min_deg: 30");
  const int line = line_of(t, "max_deg: 18");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].base.max_deg");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("min_deg"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, JointMinAboveMax) {
  std::string t = kSmallHand;
  const int line = edit(t, "joint_max_deg: 104", "joint_max_deg: -10");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].phalanges[1].joint_max_deg");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, UnknownFrameInTendonRoute) {
  std::string t = kSmallHand;
  const int line = edit(t, "route: [middle, index]", "route: [middle, indx]");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.tendons[0].route[1]");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("did you mean 'index'?"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, TendonRouteMustStartAtTheMiddleFrame) {
  std::string t = kSmallHand;
  const int line = edit(t, "route: [middle, index]", "route: [index, middle]");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.tendons[0].route[0]");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, UnknownFrameOfAFinger) {
  std::string t = kSmallHand;
  const int line = edit(t, "frame: middle", "frame: midle");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[1].frame");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("did you mean 'middle'?"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, ServoPulsesOutOfOrder) {
  std::string t = kSmallHand;
  const int line = edit(t, "pulse_max_us: 2500", "pulse_max_us: 1400");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "servos[0].pulse_max_us");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, ServoPulseBeyondPeriod) {
  std::string t = kSmallHand;
  const int line = edit(t, "    travel_deg: 180\n", "    travel_deg: 180\n    period_us: 2000\n");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "servos[0].period_us");
  EXPECT_EQ(r.line, line + 1);
}

TEST(HandYamlBroken, ZeroAxis) {
  std::string t = kSmallHand;
  const int line = edit(t, "axis: [0, 0, 1]", "axis: [0, 0, 0]", 2);
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[1].base.axis");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("nonzero"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, AxisWithTwoComponents) {
  std::string t = kSmallHand;
  const int line = edit(t, "axis: [0, 0, 1]", "axis: [0, 1]");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].base.axis");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, SyntaxError) {
  std::string t = kSmallHand;
  const int line = edit(t, "layer_offset_d_mm: 5", "layer_offset_d_mm: 5: 6");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("YAML syntax error"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, EmptyFile) {
  for (const char* text : {"", "\n\n", "# only a comment\n"}) {
    const Refusal r = refuse(text);
    EXPECT_NE(r.message.find("empty hand file"), std::string::npos) << r.message;
  }
}

TEST(HandYamlBroken, TopLevelNotAMapping) {
  const Refusal r = refuse("- just\n- a list\n");
  EXPECT_EQ(r.line, 1);
  EXPECT_NE(r.message.find("expected a mapping"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, RateAndGeometryDisagree) {
  std::string t = kSmallHand;
  const int line = edit(t, "        unloaded_angle_deg: 0\n",
                        "        unloaded_angle_deg: 0\n        rate_nmm_per_rad: 9\n");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].base.spring.rate_nmm_per_rad");
  EXPECT_EQ(r.line, line + 1);
  EXPECT_NE(r.message.find("1 %"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, RateAndGeometryAgreeingWithinOnePercentIsAccepted) {
  std::string t = kSmallHand;
  edit(t, "        unloaded_angle_deg: 0\n",
       "        unloaded_angle_deg: 0\n        rate_nmm_per_rad: 6.03\n");
  fm::Hand h;
  ASSERT_NO_THROW(h = fm::parse_hand_yaml(t, "ok.yaml"));
  // The geometry wins: the resolved rate is the geometry's, and the file writes geometry back.
  EXPECT_DOUBLE_EQ(h.fingers[0].base.spring.rate_nm_per_rad,
                   fm::torsion_rate_nm_per_rad(*h.fingers[0].base.spring.geometry));
}

TEST(HandYamlBroken, SpringWithNeitherRateNorGeometry) {
  std::string t = kSmallHand;
  const int line = edit(t, "spring: {rate_nmm_per_rad: 6, unloaded_angle_deg: 0}",
                        "spring: {unloaded_angle_deg: 0}");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[1].base.spring");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, NonFiniteNumbers) {
  for (const char* bad : {".nan", ".inf", "-.inf", "NaN", "1e999"}) {
    SCOPED_TRACE(bad);
    std::string t = kSmallHand;
    const int line = edit(t, "width_mm: 72", std::string("width_mm: ") + bad);
    const Refusal r = refuse(t);
    EXPECT_EQ(r.key, "envelope.width_mm");
    EXPECT_EQ(r.line, line);
    EXPECT_NE(r.message.find("finite"), std::string::npos) << r.message;
  }
}

TEST(HandYamlBroken, DuplicateFingerName) {
  std::string t = kSmallHand;
  const int line = edit(t, "\n  - name: middle\n", "\n  - name: index\n") + 1;
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[1].name");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("duplicate finger name"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, DuplicateKey) {
  std::string t = kSmallHand;
  const int line =
      edit(t, "  kd_deg_s_per_n: 0.05\n", "  kd_deg_s_per_n: 0.05\n  kp_deg_per_n: 2\n");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "control.kp_deg_per_n");
  EXPECT_EQ(r.line, line + 1);
}

TEST(HandYamlBroken, ContactFractionOutOfRange) {
  std::string t = kSmallHand;
  const int line = edit(t, "contact_at: 0.7", "contact_at: 1.5");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "fingers[0].phalanges[1].contact_at");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, TwoFixedFrames) {
  std::string t = kSmallHand;
  const int line = edit(t, "side: 1", "side: 0");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.frames[1].side");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, SensorOnUnknownFinger) {
  std::string t = kSmallHand;
  const int line = edit(t, "finger: index", "finger: ring");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "sensors[0].finger");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, AdcBitsOutOfRange) {
  std::string t = kSmallHand;
  const int line = edit(t, "adc_bits: 12", "adc_bits: 20");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "sensors[0].front_end.adc_bits");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, IntegerExpected) {
  std::string t = kSmallHand;
  const int line = edit(t, "adc_bits: 12", "adc_bits: 12.5");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "sensors[0].front_end.adc_bits");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("expected an integer"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, UnknownMaterialSuggestsTheNearest) {
  std::string t = kSmallHand;
  const int line = edit(t, "material: music_wire", "material: stainless_304");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.springs[0].spring.material");
  EXPECT_EQ(r.line, line);
  EXPECT_NE(r.message.find("did you mean 'stainless_302'?"), std::string::npos) << r.message;
}

TEST(HandYamlBroken, PlatesThickerThanTheirOffset) {
  std::string t = kSmallHand;
  const int line = edit(t, "plate_thickness_b_mm: 3", "plate_thickness_b_mm: 6");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.plate_thickness_b_mm");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, SpringCoilWithoutBore) {
  std::string t = kSmallHand;
  const int line = edit(t, "outer_diameter_mm: 4", "outer_diameter_mm: 1.2");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.springs[0].spring.outer_diameter_mm");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, FixedFrameDoesNotRotate) {
  std::string t = kSmallHand;
  const int line = edit(t, "      abduction_max_deg: 0\n", "      abduction_max_deg: 5\n");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "palm.frames[0].abduction_max_deg");
  EXPECT_EQ(r.line, line);
}

TEST(HandYamlBroken, DefaultedKeyReportsItsMapping) {
  // period_us is absent (default 20000 µs); a pulse beyond it is reported on that key, at the
  // line where the servo's mapping begins.
  std::string t = kSmallHand;
  edit(t, "pulse_max_us: 2500", "pulse_max_us: 25000");
  const Refusal r = refuse(t);
  EXPECT_EQ(r.key, "servos[0].period_us");
  EXPECT_EQ(r.line, line_of(t, "- name: index_servo"));
}

TEST(HandValidate, HandBuiltInCodeIsCheckedToo) {
  fm::Hand h = fm::default_hand();
  h.fingers[2].phalanges[1].thickness_m = 0;
  try {
    fm::validate_hand(h, "<code>");
    FAIL() << "accepted a zero thickness";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "fingers[2].phalanges[1].thickness_mm");
    EXPECT_EQ(e.line(), 0);
  }
  h = fm::default_hand();
  h.fingers[0].base.spring.rate_nm_per_rad *= 2;  // no longer what its geometry gives
  EXPECT_THROW(fm::validate_hand(h, "<code>"), foldhand::InputError);
  h = fm::default_hand();
  h.palm.tendons[0].route = {"middle", "thumb"};  // skips the index layer
  try {
    fm::validate_hand(h, "<code>");
    FAIL() << "accepted a route that skips a layer";
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.key(), "palm.tendons[0].route[1]");
  }
  h = fm::default_hand();
  h.fingers[1].base.axis = Eigen::Vector3d(0, 0, 1.01);
  EXPECT_THROW(fm::validate_hand(h, "<code>"), foldhand::InputError);
}

TEST(HandYaml, LoadFileErrorsNameThePath) {
  try {
    fm::load_hand_file("/nonexistent/dir/hand.yaml");
    FAIL();
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/hand.yaml");
  }
  const fs::path dir =
      fs::temp_directory_path() / ("foldhand_hand_yaml_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / "bad.yaml";
  std::string t = kSmallHand;
  const int line = edit(t, "length_mm: 46", "length_mm: -46");
  std::ofstream(p) << t;
  try {
    fm::load_hand_file(p.string());
    FAIL();
  } catch (const foldhand::InputError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.line(), line);
    EXPECT_NE(std::string(e.what()).find(p.string() + ":" + std::to_string(line)),
              std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace

namespace {

// Every single-line defect of a valid file is either accepted or refused with an InputError that
// names a line inside the file; nothing else escapes (no crash, no yaml-cpp exception, no NaN).
TEST(HandYamlBroken, EverySingleLineMutationIsHandled) {
  const std::string base = kSmallHand;
  std::vector<std::string> lines;
  {
    std::stringstream ss(base);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
  }
  const std::vector<std::string> values = {"",   "x", "[1, 2]", "{a: 1}",
                                           "-1", "0", "1e999",  "\"7\""};
  int refused = 0, accepted = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::vector<std::string> variants;
    variants.push_back("");  // line deleted
    const size_t colon = lines[i].find(": ");
    if (colon != std::string::npos)
      for (const auto& v : values) variants.push_back(lines[i].substr(0, colon + 2) + v);
    for (const auto& v : variants) {
      std::string text;
      for (size_t j = 0; j < lines.size(); ++j) text += (j == i ? v : lines[j]) + "\n";
      try {
        const fm::Hand h = fm::parse_hand_yaml(text, "m.yaml");
        ++accepted;
        for (const auto& f : h.fingers)
          for (const auto& p : f.phalanges) EXPECT_TRUE(std::isfinite(p.length_m));
      } catch (const foldhand::InputError& e) {
        ++refused;
        EXPECT_GE(e.line(), 0) << e.what();
        EXPECT_LE(e.line(), static_cast<int>(lines.size()) + 1) << e.what();
        EXPECT_EQ(e.file(), "m.yaml");
      } catch (const std::exception& e) {
        ADD_FAILURE() << "line " << i + 1 << " -> '" << v << "': " << e.what();
      }
    }
  }
  EXPECT_GT(refused, 500);
  EXPECT_GT(accepted, 0);  // e.g. deleting a defaulted key
}

}  // namespace
