// In-hand rotation (model/inhand, Sec. III.C, Eq. 10–12). The simulation tests run on the
// built-in hand (its thumb opposes since 0.4: tripods of the 65 and 75 mm spheres) and on
// examples/hands/tripod_thumb.yaml; on the thumb-along-the-fingers and opposed-thumb examples the
// search finds none (model/inhand/README.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/inhand/inhand_simulation.hpp"
#include "model/inhand/rotation_centre.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/statics/dorsal_spring.hpp"
#include "optimize/objective/design_metrics.hpp"
#include "tests/inhand/no_grasp_counts.hpp"
#include "tests/support/cli_run.hpp"

namespace ih = foldhand::model::inhand;
using foldhand::model::Hand;

namespace {

const std::string kOpposed =
    std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/opposed_thumb.yaml";

Hand opposed_hand() {
  return foldhand::model::load_hand_file(kOpposed);
}

const std::string kAlong =
    std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/thumb_along_fingers.yaml";

// The built-in hand until 0.3: its thumb points along the fingers and never faces them.
Hand along_hand() {
  return foldhand::model::load_hand_file(kAlong);
}

const std::string kTripod = std::string(FOLDHAND_SOURCE_DIR) + "/examples/hands/tripod_thumb.yaml";

Hand tripod_hand() {
  return foldhand::model::load_hand_file(kTripod);
}

std::string tmp(const std::string& tag) {
  return (std::ostringstream() << "/tmp/foldhand_inhand_" << tag << "_" << getpid()).str();
}

using foldhand::testing::run_cli;
using foldhand::testing::slurp;

}  // namespace

TEST(InHand, Table3ObjectsAreThePapers) {
  const auto t = ih::table3_objects();
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0].object.diameter_m, 0.065);
  EXPECT_DOUBLE_EQ(t[1].object.mass_kg, 0.024);
  EXPECT_DOUBLE_EQ(t[2].paper_rotation_deg, 13.0);
  EXPECT_DOUBLE_EQ(t[2].paper_translation_mm, 15.2);
}

TEST(InHand, SensorModelIsMonotoneAndWithinOneCode) {
  const Hand h = foldhand::model::default_hand();
  const std::string s = h.fingers[0].sensor;
  double prev = -1;
  for (double f = 0; f <= 5.0; f += 0.05) {
    const double g = ih::sensed_force_n(h, s, f);
    EXPECT_GE(g, prev);
    prev = g;
  }
  // Near the 200 g setpoint the quantisation error is small against the setpoint.
  const double f_set = h.control.thumb_force_setpoint_n;
  EXPECT_NEAR(ih::sensed_force_n(h, s, f_set), f_set, 0.05 * f_set);
}

TEST(InHand, RejectsBadInput) {
  const Hand h = foldhand::model::default_hand();
  EXPECT_THROW(ih::simulate_inhand(h, {0.0, 0.011}), std::invalid_argument);
  EXPECT_THROW(ih::simulate_inhand(h, {0.065, -1.0}), std::invalid_argument);
  ih::InHandOptions o;
  o.steps = 0;
  EXPECT_THROW(ih::simulate_inhand(h, {0.065, 0.011}, o), std::invalid_argument);
  o = {};
  o.palm_travel_fraction = 1.5;
  EXPECT_THROW(ih::simulate_inhand(h, {0.065, 0.011}, o), std::invalid_argument);
}

// On the thumb-along-the-fingers and opposed-thumb examples no tripod fingertip grasp holds
// (model/inhand/README.md: the first thumb never faces index and middle, the second's pads face
// ulnar), so the simulation must refuse, and its message must count what each criterion kept:
// the grid is 2 sphere placements for each of grasp_grid_thumb thumb postures ×
// grasp_grid_fingers² index/middle postures, and every criterion only removes candidates, so the
// counts never rise along the chain; then one loss per candidate tried in stage G. No NaN on the
// way: the search is closed-form geometry, Ceres and wrench_balance.
TEST(InHand, GraspSearchReportsWhyNoGraspExists) {
  const ih::InHandOptions opt;
  const long grid = 2L * opt.grasp_grid_thumb * opt.grasp_grid_fingers * opt.grasp_grid_fingers;
  const std::regex& counts = foldhand::testing::no_grasp_counts();
  for (const Hand& h : {along_hand(), opposed_hand()}) {
    std::string m;
    try {
      ih::simulate_inhand(h, {0.065, 0.011}, opt);
      ADD_FAILURE() << "a tripod grasp on " << h.name;
      continue;
    } catch (const std::invalid_argument& e) {
      m = e.what();
    }
    EXPECT_EQ(m.rfind("no tripod fingertip grasp of a 65", 0), 0u) << m;
    EXPECT_EQ(m.find("nan"), std::string::npos) << m;
    std::smatch c;
    ASSERT_TRUE(std::regex_search(m, c, counts)) << m;
    EXPECT_EQ(std::stol(c[1]), grid) << m;
    EXPECT_EQ(std::stol(c[5]), static_cast<long>(opt.pad_half_angle_deg)) << m;
    const long chain[] = {std::stol(c[1]), std::stol(c[2]), std::stol(c[3]),
                          std::stol(c[4]), std::stol(c[6]), std::stol(c[7])};
    for (int i = 1; i < 6; ++i) EXPECT_LE(chain[i], chain[i - 1]) << "criterion " << i << ": " << m;
    // The thumb along the fingers never faces them: nothing balances. The opposed example's pads
    // face ulnar: placements balance (with friction) and every one tried is lost in stage G, one
    // reason each.
    const long tried = std::min<long>(chain[5], opt.grasp_attempts);
    if (h.name == along_hand().name) {
      EXPECT_EQ(chain[5], 0) << m;
    }
    const std::string lost =
        "; the " + std::to_string(tried) + " nearest mid-range tried lost the object";
    if (tried > 0) {
      EXPECT_NE(m.find(lost), std::string::npos) << m;
      const std::string tail = m.substr(m.find(lost) + lost.size());
      EXPECT_EQ(std::count(tail.begin(), tail.end(), ';'), tried - 1) << m;
    } else {
      EXPECT_EQ(m.find("tried lost"), std::string::npos) << m;
    }
  }
}

// inhand_table3 against a second route to the same figures: each row is simulate_inhand of that
// Table III object on the same hand (a grasp found: its rotation, translation and steps; none:
// the search's own message as the note), with the paper's degrees and millimetres converted to
// SI once. On the built-in hand (short runs) all three spheres are grasped since version 0.5
// (model/inhand/README.md); the no-grasp branch, a row noting the outcome's message, is
// InHandParts.StageGLossesAreListedPerCandidate. One thread and three give the same rows.
TEST(InHand, Table3FunctionReturnsThreeRowsBesideThePaper) {
  const Hand h = foldhand::model::default_hand();
  ih::InHandOptions opt;
  opt.steps = 1;  // short runs: the comparison, not the rotation, is the point here
  opt.substeps = 1;
  opt.palm_travel_fraction = 0.05;
  opt.grasp_periods = 5;
  opt.continuation_increment_deg = 0.2;
  const auto objects = ih::table3_objects();
  const auto rows = ih::inhand_table3(h, opt, 3);
  const auto serial = ih::inhand_table3(h, opt, 1);
  ASSERT_EQ(serial.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(serial[i].note, rows[i].note);
    EXPECT_EQ(serial[i].rotation_rad, rows[i].rotation_rad);
    EXPECT_EQ(serial[i].translation_m, rows[i].translation_m);
  }
  ASSERT_EQ(rows.size(), objects.size());
  ASSERT_EQ(rows.size(), 3u);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const auto& o = objects[i];
    EXPECT_EQ(row.name, o.name);
    EXPECT_EQ(row.object.diameter_m, o.object.diameter_m);
    EXPECT_EQ(row.object.mass_kg, o.object.mass_kg);
    EXPECT_NEAR(row.paper_rotation_rad, o.paper_rotation_deg * M_PI / 180, 1e-15);
    EXPECT_NEAR(row.paper_translation_m, o.paper_translation_mm / 1000, 1e-15);
    try {
      const ih::InHandResult r = ih::simulate_inhand(h, o.object, opt);
      EXPECT_TRUE(row.simulated) << row.name;
      EXPECT_EQ(row.completed, r.completed) << row.name;
      EXPECT_EQ(row.rotation_rad, r.rotation_rad) << row.name;
      EXPECT_EQ(row.translation_m, r.translation_norm_m) << row.name;
      EXPECT_EQ(row.steps.size(), r.steps.size()) << row.name;
      EXPECT_EQ(row.max_residual_n, r.max_residual_n) << row.name;
    } catch (const std::invalid_argument& e) {
      EXPECT_FALSE(row.simulated) << row.name;
      EXPECT_TRUE(row.steps.empty()) << row.name;
      EXPECT_EQ(row.rotation_rad, 0.0) << row.name;
      EXPECT_EQ(row.note, e.what()) << row.name;
    }
  }
  for (const auto& row : rows) EXPECT_TRUE(row.simulated) << row.name << ": " << row.note;
}

// Equilibrium, Eq. 10 and the friction cones at every recorded step.
TEST(InHand, EveryStepIsAnEquilibriumOnTheSphereWithinTheCones) {
  const Hand h = tripod_hand();
  ih::InHandOptions opt;
  const ih::InHandResult r = ih::simulate_inhand(h, {0.065, 0.011}, opt);
  ASSERT_GE(r.steps.size(), 2u) << r.lost_reason;  // the grasp and at least one palm step
  EXPECT_LE(r.max_residual_n, opt.residual_tolerance_n);
  for (const auto& s : r.steps) {
    EXPECT_LE(s.residual_n, opt.residual_tolerance_n) << "step " << s.step;
    for (const auto& f : s.fingers) {
      EXPECT_NEAR((f.contact_point_m - s.center_m).norm(), 0.0325, 1e-12) << "step " << s.step;
      EXPECT_GT(f.normal_force_n, 0.0) << "step " << s.step;
      EXPECT_LE(f.tangential_force_n, h.contact.friction_mu * f.normal_force_n * (1 + 1e-9));
    }
    // The object's wrench balance, recomputed here from the reported contacts and the weight.
    Eigen::Vector3d force = 0.011 * opt.gravity_m_s2 * opt.gravity_direction.normalized();
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (const auto& f : s.fingers) {
      force += f.force_n;
      moment += (f.contact_point_m - s.center_m).cross(f.force_n);
    }
    EXPECT_LT(force.norm(), 1e-6) << "step " << s.step;
    EXPECT_LT(moment.norm() / 0.0325, 1e-6) << "step " << s.step;
  }
  if (!r.completed) {
    EXPECT_FALSE(r.lost_reason.empty());
  }
}

// Index and middle are underactuated fingers at a servo-fixed tendon length (passive_fingers,
// the default): at every step each joint's torques balance, J_cᵀ f = τ, recomputed here from the
// reported posture, tendon tension and contact force with the public kinematics and the dorsal
// spring law (Eq. 3); the tendon length stays what the servo set; the reported posture puts the
// pad on the ray from the centre through the reported contact point.
TEST(InHand, IndexAndMiddleComplyByFingerStaticsAtAFixedTendonLength) {
  const Hand h = tripod_hand();
  ih::InHandOptions opt;
  ASSERT_TRUE(opt.passive_fingers);
  const ih::InHandResult r = ih::simulate_inhand(h, {0.065, 0.011}, opt);
  ASSERT_GE(r.steps.size(), 2u) << r.lost_reason;
  for (int i = 1; i < ih::kInHandFingers; ++i) {
    const foldhand::model::FingerChain c = foldhand::model::make_finger_chain(h, i);
    const auto& phal = h.fingers[static_cast<size_t>(i)].phalanges;
    double excursion0 = 0;
    int checked = 0;
    for (const auto& s : r.steps) {
      const ih::InHandFingerState& f = s.fingers[static_cast<size_t>(i)];
      ASSERT_TRUE(f.underactuated);
      std::array<double, foldhand::model::kMaxPhalanges + 2> q{};  // [φ, β, θ…]
      q[0] = f.frame_angle_rad;
      q[1] = f.base_angle_rad;
      for (int k = 0; k < c.n; ++k) q[2 + k] = f.joint_angles_rad[static_cast<size_t>(k)];
      const auto pose = foldhand::model::finger_pose(c, q.data());
      const Eigen::Vector3d t = pose.contact[c.n - 1];
      EXPECT_LT(
          ((t - s.center_m).normalized() - (f.contact_point_m - s.center_m).normalized()).norm(),
          1e-9)
          << "finger " << i << " step " << s.step;
      double excursion = 0;
      for (int k = 0; k < c.n; ++k) {
        const auto& ph = phal[static_cast<size_t>(k)];
        const double th = f.joint_angles_rad[static_cast<size_t>(k)];
        excursion += ph.tendon_moment_arm_m * th;
        if (th <= c.joint_min[k] || th >= c.joint_max[k]) continue;  // on a stop plate
        const double tau = f.tendon_tension_n * ph.tendon_moment_arm_m +
                           foldhand::model::dorsal_spring_torque(ph.dorsal, th) +
                           pose.rotation[k].col(0).dot((t - pose.joint[k]).cross(-f.force_n));
        EXPECT_LT(std::abs(tau), 1e-9) << "finger " << i << " joint " << k << " step " << s.step;
        ++checked;
      }
      if (s.step == 0) excursion0 = excursion;
      EXPECT_NEAR(excursion, excursion0, 1e-10) << "finger " << i << " step " << s.step;
      EXPECT_GT(f.tendon_tension_n, 0.0);
    }
    EXPECT_GT(checked, 0);
  }
}

// Stage G ends with the force loop at its setpoint, and the PD loop then holds it (with the
// earlier gains k_p = 1.5 deg/N, k_d = 0.05 deg s/N the loop was unstable on this plant: the
// force swung between 0.1 and 4.2 N at the clamp).
TEST(InHand, ThumbForceLoopHoldsItsSetpointAfterTheGrasp) {
  const Hand h = foldhand::model::default_hand();
  const ih::InHandResult r = ih::simulate_inhand(h, {0.065, 0.011});
  ASSERT_FALSE(r.steps.empty());
  const double f_set = h.control.thumb_force_setpoint_n;
  EXPECT_NEAR(r.steps[0].thumb_sensed_force_n, f_set, 0.05 * f_set);
  EXPECT_TRUE(r.steps[0].force_held);
  // The true force stays within the sensor's error of the setpoint.
  EXPECT_NEAR(r.steps[0].fingers[0].normal_force_n, f_set, 0.05 * f_set);
}

// A run is bounded: with a tiny solve budget every candidate is given up in stage G, and the
// error says so (instead of a path that keeps snapping being followed for hours).
TEST(InHand, SolveBudgetBoundsTheRunAndSaysSo) {
  ih::InHandOptions opt;
  opt.solve_budget = 100;  // 50 solves for stage G
  try {
    ih::simulate_inhand(tripod_hand(), {0.065, 0.011}, opt);
    ADD_FAILURE() << "a grasp within 50 equilibrium solves";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gave up after 50 equilibrium solves in stage G"),
              std::string::npos)
        << e.what();
  }
}

TEST(InHand, PalmHeldStillDoesNotRotateTheObject) {
  ih::InHandOptions opt;
  opt.palm_travel_fraction = 0;
  const ih::InHandResult r = ih::simulate_inhand(tripod_hand(), {0.065, 0.011}, opt);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_TRUE(r.completed) << r.lost_reason;
  EXPECT_NEAR(r.rotation_rad, 0.0, 1e-4);  // PD dither at the ADC quantum only
  EXPECT_LT(r.translation_norm_m, 1e-5);
}

// Opening the palm turns the object about z (Sec. III.C): the first palm step already does. The
// 75 mm sphere: on the built-in hand the 65 mm one is lost within the first step (its tripod
// snaps; model/inhand/README.md).
TEST(InHand, OpeningThePalmRotatesTheObjectAboutZ) {
  const Hand h = foldhand::model::default_hand();
  const ih::InHandResult r = ih::simulate_inhand(h, {0.075, 0.024});
  ASSERT_GE(r.steps.size(), 2u) << r.lost_reason;
  EXPECT_GT(std::abs(r.steps[1].rotation_rad), 1.0 * M_PI / 180) << r.steps[1].rotation_rad;
  // A loss is placed between the last step held and the next (10 steps over the travel).
  if (r.completed) {
    EXPECT_EQ(r.lost_past_palm_fraction, 0.0);
  } else {
    EXPECT_GE(r.lost_past_palm_fraction, r.steps.back().palm_fraction);
    EXPECT_LT(r.lost_past_palm_fraction, r.steps.back().palm_fraction + 0.1 + 1e-9);
  }
  // The run is deterministic (no random draw anywhere).
  const ih::InHandResult again = ih::simulate_inhand(h, {0.075, 0.024});
  ASSERT_EQ(again.steps.size(), r.steps.size());
  EXPECT_EQ(again.rotation_rad, r.rotation_rad);
}

// Table III's mechanism on this model (MODEL-NOTES §6, last sentence; model/inhand/README.md): the
// fan carries the sphere about its own axis. The palm base frame's z is the fan axis and the thumb
// and index frames turn by Rz(−φ) (side +1), so a point they carry from the lift-off centre c0
// moves along −ẑ × c0 and at most 2‖c0_xy‖ sin(φ_max / 2), φ_max the larger frame angle (the
// middle frame stays put). Checked at every palm step the grasp holds, on the built-in hand and
// on the tripod example: the centre's displacement in the palm plane points along that tangent,
// stays within that chord, and the sphere's twist has the frames' sense. None of it is read from
// the simulation's own geometry. The built-in hand with the 75 mm sphere (its 65 mm grasp is lost
// within the first step), the tripod example with the 65 mm one.
TEST(InHand, TheFanCarriesTheSphereAboutItsAxis) {
  const std::pair<Hand, ih::InHandObject> cases[] = {
      {foldhand::model::default_hand(), {0.075, 0.024}}, {tripod_hand(), {0.065, 0.011}}};
  for (const auto& [h, object] : cases) {
    SCOPED_TRACE(h.name);
    const ih::InHandResult r = ih::simulate_inhand(h, object);
    ASSERT_GE(r.steps.size(), 2u) << r.lost_reason;
    const Eigen::Vector3d c0 = r.steps[0].center_m;
    const Eigen::Vector2d c0xy(c0.x(), c0.y());
    const Eigen::Vector2d tangent = Eigen::Vector2d(c0.y(), -c0.x()).normalized();  // −ẑ × c0
    for (size_t k = 1; k < r.steps.size(); ++k) {
      const ih::InHandStep& s = r.steps[k];
      const Eigen::Vector2d d(s.center_m.x() - c0.x(), s.center_m.y() - c0.y());
      ASSERT_GT(d.norm(), 1e-4) << "step " << s.step;  // the fan moved it
      EXPECT_GT(d.normalized().dot(tangent), std::cos(15.0 * M_PI / 180)) << "step " << s.step;
      const double phi_max = std::max(s.thumb_frame_rad, s.index_frame_rad);
      EXPECT_GT(phi_max, 0.0);
      EXPECT_LE(d.norm(), 2 * c0xy.norm() * std::sin(0.5 * phi_max)) << "step " << s.step;
      EXPECT_LT(s.rotation_rad, 0.0) << "step " << s.step;  // Rz(−φ): the frames' sense
    }
  }
}

// The fixed point of a planar rigid motion (rotation_centre.hpp) against motions built by hand:
// a turn by α about a chosen P recovers P and both distances; a pure translation, or a turn below
// the threshold, has no centre; the published-figure form t / (2 sin(α/2)) agrees with it.
TEST(InHand, RotationCentreOfAPlanarMotion) {
  const Eigen::Vector2d p(0.012, -0.030);
  const Eigen::Vector3d c0(0.009, 0.088, 0.064);
  for (double alpha : {-25.1, -7.0, 3.0, 40.0}) {
    const double a = alpha * M_PI / 180;
    const Eigen::Vector2d moved = p + Eigen::Rotation2Dd(a) * (c0.head<2>() - p);
    const Eigen::Vector3d c1(moved.x(), moved.y(), c0.z() + 0.002);  // z is ignored
    const ih::PlanarRotationCentre r = ih::planar_rotation_centre(c0, c1, a);
    ASSERT_TRUE(r.defined);
    EXPECT_NEAR((r.point_m - p).norm(), 0.0, 1e-12) << alpha;
    EXPECT_NEAR(r.from_object_m, (c0.head<2>() - p).norm(), 1e-12);
    EXPECT_NEAR(r.from_fan_axis_m, p.norm(), 1e-12);
    EXPECT_NEAR(ih::rotation_radius_m(a, (moved - c0.head<2>()).norm()), r.from_object_m, 1e-12);
  }
  EXPECT_FALSE(ih::planar_rotation_centre(c0, c0 + Eigen::Vector3d(0.01, 0, 0), 0.0).defined);
  EXPECT_FALSE(ih::planar_rotation_centre(c0, c0, 0.05 * M_PI / 180).defined);
  // The paper's 65 mm row (25.1°, 5.66 mm): a turn about a point ≈ 13 mm from the object's
  // centre.
  EXPECT_NEAR(ih::rotation_radius_m(25.1 * M_PI / 180, 5.66e-3), 0.0130, 0.0001);
}

// The tripod the paper's Sec. III.C starts from exists on the built-in hand for the 65, 75 and
// 100 mm spheres (issue 16): stage G holds all three pads with the thumb at its setpoint. On
// each sphere that holds a palm step (75 and 100 mm; the 65 mm tripod snaps within the first,
// model/inhand/README.md) that step turns the sphere about a point outside it and nearer the fan
// axis than its own centre: the fan carries it (the mechanism the study reports beside Table III).
TEST(InHand, BuiltInHandHoldsTheTable3SpheresInATripod) {
  const Hand h = foldhand::model::default_hand();
  int stepped = 0;
  for (const ih::InHandObject& o :
       {ih::InHandObject{0.065, 0.011}, {0.075, 0.024}, {0.100, 0.100}}) {
    SCOPED_TRACE(o.diameter_m);
    const ih::InHandOutcome out = ih::run_inhand(h, o);
    ASSERT_TRUE(out.grasped()) << out.no_grasp.message();
    const ih::InHandResult& r = *out.result;
    ASSERT_GE(r.steps.size(), 1u) << r.lost_reason;
    for (const auto& f : r.steps[0].fingers) EXPECT_GT(f.normal_force_n, 0.1);
    EXPECT_TRUE(r.steps[0].force_held);
    if (r.steps.size() < 2) continue;
    ++stepped;
    const ih::PlanarRotationCentre c =
        ih::planar_rotation_centre(r.steps[0].center_m, r.steps[1].center_m,
                                   r.steps[1].rotation_rad - r.steps[0].rotation_rad);
    ASSERT_TRUE(c.defined);
    EXPECT_LT(c.from_fan_axis_m, c.from_object_m);
    EXPECT_GT(c.from_object_m, 0.5 * o.diameter_m);  // not a turn about the sphere itself
  }
  EXPECT_GE(stepped, 2);
}

// A snap that carries the held sphere further than InHandOptions::snap_slip_limit_m or turns it
// by more than snap_turn_limit_deg loses the grasp, and the reason gives both figures. On the
// built-in hand the 65 mm sphere snaps early in the travel: with the limits at their defaults the
// run ends there, naming figures beyond them; with the limits lifted the same run goes on past
// that point and its sub-step path shows the jump the limits refused (more than 15 mm or 30°
// between consecutive sub-steps).
TEST(InHand, ASnapThatCarriesTheSphereAwayLosesTheGrasp) {
  const Hand h = foldhand::model::default_hand();
  ih::InHandOptions opt;
  opt.steps = 2;  // the snap lies within the first 10 % of the travel
  opt.palm_travel_fraction = 0.2;
  const ih::InHandResult strict = ih::simulate_inhand(h, {0.065, 0.011}, opt);
  ASSERT_FALSE(strict.completed);
  const std::string& why = strict.lost_reason;
  const size_t at = why.find("the sphere slipped in a snap (moved ");
  ASSERT_NE(at, std::string::npos) << why;
  double moved_mm = 0, turned_deg = 0;
  ASSERT_EQ(std::sscanf(why.c_str() + at, "the sphere slipped in a snap (moved %lf mm, turned %lf",
                        &moved_mm, &turned_deg),
            2)
      << why;
  EXPECT_TRUE(moved_mm > 15 || turned_deg > 30) << why;
  opt.snap_slip_limit_m = 1;
  opt.snap_turn_limit_deg = 360;
  const ih::InHandResult lax = ih::simulate_inhand(h, {0.065, 0.011}, opt);
  EXPECT_EQ(lax.lost_reason.find("slipped"), std::string::npos) << lax.lost_reason;
  const double strict_end = strict.path.back().palm_fraction;
  ASSERT_GT(lax.path.back().palm_fraction, strict_end);
  bool jump = false;
  for (size_t k = 1; k < lax.path.size(); ++k) {
    const auto &a = lax.path[k - 1], &b = lax.path[k];
    if (a.palm_fraction < strict_end - 1e-12) continue;
    jump = jump || std::abs(b.translation_norm_m - a.translation_norm_m) > 0.015 ||
           std::abs(b.rotation_rad - a.rotation_rad) > 30 * M_PI / 180;
  }
  EXPECT_TRUE(jump);
}

// The sweep's in-hand metrics (optimize/objective/design_metrics.hpp) are the simulation's own
// figures in the labelled units: travel = the palm fraction the grasp held to, rotation in
// degrees, translation in mm; no grasp (the thumb along the fingers) is travel 0 and no rotation.
TEST(InHand, SweepMetricsAreTheSimulationsFigures) {
  namespace opt = foldhand::optimize;
  std::vector<opt::MetricSpec> m(3);
  m[0].metric = opt::Metric::kInHandTravel;
  m[1].metric = opt::Metric::kInHandRotationDeg;
  m[2].metric = opt::Metric::kInHandTranslationMm;
  for (auto& x : m) x.object = {0.065, 0.011};
  const Hand h = tripod_hand();
  const ih::InHandResult r = ih::simulate_inhand(h, {0.065, 0.011});
  ASSERT_FALSE(r.steps.empty());
  const auto v = opt::evaluate_metrics(h, m, {});
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], r.completed ? 1.0 : double(r.steps.back().step) / 10);
  // k/N is the fraction step k was commanded to; the recorded servo ratio agrees to round-off.
  EXPECT_NEAR(v[0], r.completed ? 1.0 : r.steps.back().palm_fraction, 1e-12);
  EXPECT_GT(v[0], 0.0);
  EXPECT_DOUBLE_EQ(v[1], r.rotation_rad * 180.0 / M_PI);
  EXPECT_DOUBLE_EQ(v[2], r.translation_norm_m * 1e3);
  const auto none = opt::evaluate_metrics(along_hand(), m, {});
  EXPECT_EQ(none[0], 0.0);
  EXPECT_FALSE(std::isfinite(none[1]));
  EXPECT_FALSE(std::isfinite(none[2]));
}

TEST(InHand, CliJsonAndBadInput) {
  const std::string file = tmp("file") + ".json";
  // Bad input: exit 2, nothing written.
  std::remove(file.c_str());
  auto r = run_cli("inhand --diameter-mm -5 --mass-g 11 --out " + file);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_FALSE(std::ifstream(file).good());
  EXPECT_NE(r.out.find("--diameter-mm"), std::string::npos) << r.out;
  // No grasp (the opposed-thumb example): exit 2, the reason on stderr, nothing written.
  r = run_cli("inhand --diameter-mm 65 --mass-g 11 --json --hand " + kOpposed + " --out " + file);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_FALSE(std::ifstream(file).good());
  EXPECT_NE(r.out.find("foldhand: error: " + kOpposed + ": no tripod fingertip grasp"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("--diameter-mm"), std::string::npos) << r.out;  // no option is at fault
  // With a grasp (the tripod example) the JSON carries the documented keys.
  r = run_cli("inhand --diameter-mm 65 --mass-g 11 --json --hand " + kTripod + " --out " + file);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string j = slurp(file);
  // A lost grasp says how far past its last step it was last held.
  EXPECT_EQ(j.find("\"completed\": false") != std::string::npos,
            j.find("\"lost_past_palm_fraction\"") != std::string::npos)
      << j;
  for (const char* k :
       {"\"rotation_deg\"", "\"translation_mm\"", "\"steps\"", "\"palm_fraction\"",
        "\"contact_forces_n\"", "\"thumb_command\"", "\"residual_n\"", "\"diameter_mm\"",
        "\"mass_g\"", "\"version\"", "\"hand_sha256\"", "\"joint_angles_deg\"",
        "\"tendon_tension_n\"", "\"passive_fingers\": true"})
    EXPECT_NE(j.find(k), std::string::npos) << k;
  // --held-fingers: index and middle keep their grasp flexion (the model records it).
  // --plot draws the per-step PNG beside it.
  const std::string png = tmp("plot") + ".png";
  std::remove(png.c_str());
  r = run_cli("inhand --diameter-mm 65 --mass-g 11 --steps 1 --held-fingers --json --hand " +
              kTripod + " --out " + file + " --plot " + png);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(slurp(file).find("\"passive_fingers\": false"), std::string::npos);
  EXPECT_EQ(slurp(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::remove(png.c_str());
  // A plot that cannot be written fails the command before its output is written.
  std::remove(file.c_str());
  r = run_cli("inhand --diameter-mm 65 --mass-g 11 --steps 1 --json --hand " + kTripod + " --out " +
              file + " --plot /nonexistent-folder/p.png");
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("p.png"), std::string::npos) << r.out;
  EXPECT_FALSE(std::ifstream(file).good());
  std::remove(file.c_str());
}
