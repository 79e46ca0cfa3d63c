// The MJCF/URDF exports of hands whose palm differs from the paper's: a fixed palm (no palm
// servo: no palm actuator, no couplings), three fingers with one palm tendon and six fingers with
// a third little-side frame (one palm actuator coupling every moving frame), each loaded by
// MuJoCo / urdfdom; and the actuator pulses in the MJCF comments against the hand file's rule.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>

#include "model/export/export_hand.hpp"
#include "model/hand/default_hand.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/palm_variant_hands.hpp"

namespace {

using namespace foldhand::model;
namespace ex = foldhand::model::exporting;
namespace fs = std::filesystem;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MjModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

MjModelPtr load(const std::string& xml, const std::string& tag, std::string& error) {
  const std::string path =
      (fs::temp_directory_path() / ("foldhand_palmvar_" + tag + "_" + std::to_string(getpid())))
          .string() +
      ".xml";
  { std::ofstream(path) << xml; }
  char err[1000] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, err, sizeof err));
  fs::remove(path);
  error = err;
  return m;
}

int moving_frames(const Hand& h) {
  int n = 0;
  for (const auto& f : h.palm.frames) n += f.side != 0;
  return n;
}

// The hand file's rule on its own: winding w from the released end (the short pulse for
// direction +1), linear over the travel.
double rule_pulse_at_winding(const Servo& s, double w) {
  const double released = s.direction > 0 ? s.pulse_min_us : s.pulse_max_us;
  return released + s.direction * w / s.travel_rad * (s.pulse_max_us - s.pulse_min_us);
}

TEST(PalmVariantExport, FixedPalmHasNoPalmActuator) {
  const Hand h = foldhand::testing::fixed_palm_hand();
  const ex::ExportedHand m = ex::export_hand(h, ex::ExportFormat::kMjcf, "<test>", "0");
  EXPECT_TRUE(m.warning.empty()) << m.warning;
  EXPECT_EQ(m.text.find("palm_fold"), std::string::npos);
  EXPECT_EQ(m.text.find("palm_servo"), std::string::npos);
  EXPECT_EQ(m.text.find("_abduction_servo"), std::string::npos);
  EXPECT_NE(m.text.find("does not fold (no palm servo)"), std::string::npos);
  std::string err;
  const MjModelPtr model = load(m.text, "fixed", err);
  ASSERT_TRUE(model) << err;
  EXPECT_EQ(model->nu, static_cast<int>(h.fingers.size()));  // the flexors only
  EXPECT_EQ(model->neq, 0);
  EXPECT_EQ(model->ntendon, static_cast<int>(h.fingers.size()));

  const ex::ExportedHand u = ex::export_hand(h, ex::ExportFormat::kUrdf, "<test>", "0");
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(u.text);
  ASSERT_TRUE(urdf);
  const auto j = urdf->getJoint("middle_abduction");
  ASSERT_TRUE(j);
  EXPECT_EQ(j->type, urdf::Joint::FIXED);
  EXPECT_NE(u.text.find("does not fold"), std::string::npos);
}

TEST(PalmVariantExport, ThreeAndSixFingerPalmsFoldThroughOneActuator) {
  for (const Hand& h : {foldhand::testing::three_finger_hand(),
                        foldhand::testing::six_finger_hand(), default_hand()}) {
    SCOPED_TRACE(h.name);
    const ex::ExportedHand m = ex::export_hand(h, ex::ExportFormat::kMjcf, "<test>", "0");
    EXPECT_TRUE(m.warning.empty()) << m.warning;
    std::string err;
    const MjModelPtr model = load(m.text, "var", err);
    ASSERT_TRUE(model) << err;
    EXPECT_EQ(model->nu, static_cast<int>(h.fingers.size()) + 1);
    EXPECT_EQ(model->neq, moving_frames(h));
    EXPECT_GE(mj_name2id(model.get(), mjOBJ_ACTUATOR, "palm_fold"), 0);
  }
}

// The pulses the MJCF states for its actuators follow the hand file's rule: palm_fold's ctrl 0
// (the wound, adducted palm) at the winding end, a flexor's ctrl (tendon wound from the extended
// finger) at winding ctrl / pulley radius from the released end. Direction −1 too.
TEST(PalmVariantExport, ActuatorPulsesFollowTheHandFileRule) {
  for (const Hand& h : {default_hand(), foldhand::testing::reversed_palm_servo_hand()}) {
    SCOPED_TRACE(h.name);
    const std::string xml = ex::export_hand(h, ex::ExportFormat::kMjcf, "<test>", "0").text;
    const Servo& ps = h.servos[static_cast<size_t>(h.servo_index(h.palm.servo))];
    std::smatch mt;
    ASSERT_TRUE(
        std::regex_search(xml, mt,
                          std::regex("name=\"palm_fold\"[^\n]*ctrl 0\\.\\.([-0-9.e]+) = pulse "
                                     "([0-9.]+)\\.\\.([0-9.]+) us")))
        << xml;
    const double smax = std::stod(mt[1]);
    EXPECT_NEAR(std::stod(mt[2]), ps.direction > 0 ? ps.pulse_max_us : ps.pulse_min_us, 0.05);
    EXPECT_NEAR(std::stod(mt[3]), rule_pulse_at_winding(ps, ps.travel_rad - smax), 0.05);
    for (const Finger& f : h.fingers) {
      const Servo& s = h.servos[static_cast<size_t>(h.servo_index(f.servo))];
      ASSERT_TRUE(std::regex_search(xml, mt,
                                    std::regex("name=\"" + f.name +
                                               "_flexor\"[^\n]*ctrl ([-0-9.e]+)\\.\\.([-0-9.e]+) "
                                               "= pulse ([-0-9.]+)\\.\\.([-0-9.]+) us")))
          << f.name;
      for (int k : {0, 1})
        EXPECT_NEAR(std::stod(mt[3 + k]),
                    rule_pulse_at_winding(s, std::stod(mt[1 + k]) / f.tendon_pulley_radius_m), 0.05)
            << f.name;
    }
  }
}

// The shipped fixed-palm example through the CLI: exit 0, no warning, a model MuJoCo loads with
// the flexors as its only actuators.
TEST(PalmVariantExport, CliExportsTheFixedPalmExample) {
  const std::string hand =
      std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/fixed_palm_three_fingers.yaml";
  const auto r = foldhand::testing::run_cli("hand export '" + hand + "' --format mjcf");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("foldhand hand export:"), std::string::npos) << r.out;  // no warning
  std::string err;
  const MjModelPtr model = load(r.out, "cli", err);
  ASSERT_TRUE(model) << err;
  EXPECT_EQ(model->nu, 3);
  EXPECT_EQ(model->neq, 0);
}

}  // namespace
