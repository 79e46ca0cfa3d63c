// The hand description file: canonical round trip, example files, and broken files each refused
// with the right key and line. Expected lines are found by locating the defect in the test's own
// text, expected keys are written out by hand.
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

// ---- field-by-field comparison ----
::testing::AssertionResult near(const std::string& what, double a, double b, double rel) {
  const double tol = rel * std::max(std::fabs(a), std::fabs(b));
  if (std::fabs(a - b) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": " << a << " vs " << b;
}

void expect_torsion(const std::string& p, const fm::TorsionSpring& a, const fm::TorsionSpring& b,
                    double rel) {
  EXPECT_TRUE(near(p + ".rate", a.rate_nm_per_rad, b.rate_nm_per_rad, rel));
  EXPECT_TRUE(near(p + ".unloaded", a.unloaded_angle_rad, b.unloaded_angle_rad, rel));
  ASSERT_EQ(a.geometry.has_value(), b.geometry.has_value()) << p;
  if (a.geometry) {
    EXPECT_TRUE(near(p + ".d", a.geometry->wire_diameter_m, b.geometry->wire_diameter_m, rel));
    EXPECT_TRUE(near(p + ".od", a.geometry->outer_diameter_m, b.geometry->outer_diameter_m, rel));
    EXPECT_TRUE(near(p + ".n", a.geometry->total_coils, b.geometry->total_coils, rel));
    EXPECT_TRUE(
        near(p + ".free", a.geometry->free_leg_angle_rad, b.geometry->free_leg_angle_rad, rel));
    EXPECT_EQ(a.geometry->material, b.geometry->material) << p;
  }
}

void expect_hands_near(const fm::Hand& a, const fm::Hand& b, double rel) {
  EXPECT_EQ(a.name, b.name);
  const fm::Palm &pa = a.palm, &pb = b.palm;
  EXPECT_TRUE(near("l1", pa.hole_radius_l1_m, pb.hole_radius_l1_m, rel));
  EXPECT_TRUE(near("d", pa.layer_offset_d_m, pb.layer_offset_d_m, rel));
  EXPECT_TRUE(near("b", pa.plate_thickness_b_m, pb.plate_thickness_b_m, rel));
  EXPECT_TRUE(near("pulley", pa.pulley_radius_m, pb.pulley_radius_m, rel));
  EXPECT_EQ(pa.servo, pb.servo);
  ASSERT_EQ(pa.frames.size(), pb.frames.size());
  for (size_t i = 0; i < pa.frames.size(); ++i) {
    const auto &x = pa.frames[i], &y = pb.frames[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.side, y.side);
    EXPECT_EQ(x.layer, y.layer);
    EXPECT_TRUE(near("abd min", x.abduction_min_rad, y.abduction_min_rad, rel));
    EXPECT_TRUE(near("abd max", x.abduction_max_rad, y.abduction_max_rad, rel));
    EXPECT_TRUE(near("hole", x.hole_angle_rad, y.hole_angle_rad, rel));
  }
  ASSERT_EQ(pa.springs.size(), pb.springs.size());
  for (size_t i = 0; i < pa.springs.size(); ++i) {
    EXPECT_EQ(pa.springs[i].inner, pb.springs[i].inner);
    EXPECT_EQ(pa.springs[i].outer, pb.springs[i].outer);
    expect_torsion("palm spring", pa.springs[i].spring, pb.springs[i].spring, rel);
  }
  ASSERT_EQ(pa.tendons.size(), pb.tendons.size());
  for (size_t i = 0; i < pa.tendons.size(); ++i) {
    EXPECT_EQ(pa.tendons[i].name, pb.tendons[i].name);
    EXPECT_EQ(pa.tendons[i].route, pb.tendons[i].route);
  }
  ASSERT_EQ(a.fingers.size(), b.fingers.size());
  for (size_t i = 0; i < a.fingers.size(); ++i) {
    const auto &x = a.fingers[i], &y = b.fingers[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.servo, y.servo);
    EXPECT_EQ(x.sensor, y.sensor);
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(near("pos", x.mount.position_m[k], y.mount.position_m[k], rel));
      EXPECT_TRUE(near("rpy", x.mount.rpy_rad[k], y.mount.rpy_rad[k], rel));
      EXPECT_TRUE(near("axis", x.base.axis[k], y.base.axis[k], rel));
    }
    EXPECT_TRUE(near("base min", x.base.min_rad, y.base.min_rad, rel));
    EXPECT_TRUE(near("base max", x.base.max_rad, y.base.max_rad, rel));
    expect_torsion("base spring", x.base.spring, y.base.spring, rel);
    EXPECT_TRUE(near("finger pulley", x.tendon_pulley_radius_m, y.tendon_pulley_radius_m, rel));
    ASSERT_EQ(x.phalanges.size(), y.phalanges.size());
    for (size_t j = 0; j < x.phalanges.size(); ++j) {
      const auto &p = x.phalanges[j], &q = y.phalanges[j];
      EXPECT_TRUE(near("len", p.length_m, q.length_m, rel));
      EXPECT_TRUE(near("thick", p.thickness_m, q.thickness_m, rel));
      EXPECT_TRUE(near("width", p.width_m, q.width_m, rel));
      EXPECT_TRUE(near("jmin", p.joint_min_rad, q.joint_min_rad, rel));
      EXPECT_TRUE(near("jmax", p.joint_max_rad, q.joint_max_rad, rel));
      EXPECT_TRUE(near("contact", p.contact_at, q.contact_at, rel));
      EXPECT_TRUE(near("arm", p.tendon_moment_arm_m, q.tendon_moment_arm_m, rel));
      EXPECT_TRUE(near("l_prox", p.dorsal.anchor_proximal_m, q.dorsal.anchor_proximal_m, rel));
      EXPECT_TRUE(near("l_dist", p.dorsal.anchor_distal_m, q.dorsal.anchor_distal_m, rel));
      EXPECT_TRUE(near("r1", p.dorsal.bearing_radius_m, q.dorsal.bearing_radius_m, rel));
      EXPECT_TRUE(near("alpha0", p.dorsal.alpha0_rad, q.dorsal.alpha0_rad, rel));
      EXPECT_TRUE(near("k", p.dorsal.rate_n_per_m, q.dorsal.rate_n_per_m, rel));
      EXPECT_TRUE(near("l0", p.dorsal.free_length_m, q.dorsal.free_length_m, rel));
    }
  }
  ASSERT_EQ(a.servos.size(), b.servos.size());
  for (size_t i = 0; i < a.servos.size(); ++i) {
    const auto &x = a.servos[i], &y = b.servos[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.channel, y.channel);
    EXPECT_EQ(x.direction, y.direction);
    EXPECT_TRUE(near("pmin", x.pulse_min_us, y.pulse_min_us, rel));
    EXPECT_TRUE(near("pneu", x.pulse_neutral_us, y.pulse_neutral_us, rel));
    EXPECT_TRUE(near("pmax", x.pulse_max_us, y.pulse_max_us, rel));
    EXPECT_TRUE(near("period", x.period_us, y.period_us, rel));
    EXPECT_TRUE(near("travel", x.travel_rad, y.travel_rad, rel));
    EXPECT_TRUE(near("stall", x.stall_torque_nm, y.stall_torque_nm, rel));
  }
  ASSERT_EQ(a.sensors.size(), b.sensors.size());
  for (size_t i = 0; i < a.sensors.size(); ++i) {
    const auto &x = a.sensors[i], &y = b.sensors[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.finger, y.finger);
    EXPECT_EQ(x.model, y.model);
    EXPECT_TRUE(near("fs", x.full_scale_n, y.full_scale_n, rel));
    EXPECT_TRUE(near("vref", x.front_end.v_ref_v, y.front_end.v_ref_v, rel));
    EXPECT_TRUE(
        near("rf", x.front_end.feedback_resistance_ohm, y.front_end.feedback_resistance_ohm, rel));
    EXPECT_EQ(x.front_end.adc_bits, y.front_end.adc_bits);
    EXPECT_TRUE(near("adcref", x.front_end.adc_reference_v, y.front_end.adc_reference_v, rel));
  }
  EXPECT_TRUE(near("mu", a.contact.friction_mu, b.contact.friction_mu, rel));
  const auto &c = a.control, &d = b.control;
  EXPECT_TRUE(near("setpoint", c.thumb_force_setpoint_n, d.thumb_force_setpoint_n, rel));
  EXPECT_TRUE(near("kp", c.kp_deg_per_n, d.kp_deg_per_n, rel));
  EXPECT_TRUE(near("kd", c.kd_deg_s_per_n, d.kd_deg_s_per_n, rel));
  EXPECT_TRUE(near("loop", c.loop_period_s, d.loop_period_s, rel));
  EXPECT_TRUE(near("clamp", c.output_clamp_deg, d.output_clamp_deg, rel));
  EXPECT_TRUE(near("max tip", c.max_fingertip_force_n, d.max_fingertip_force_n, rel));
  EXPECT_TRUE(near("max tendon", c.max_tendon_tension_n, d.max_tendon_tension_n, rel));
  EXPECT_TRUE(near("env l", a.envelope.length_m, b.envelope.length_m, rel));
  EXPECT_TRUE(near("env w", a.envelope.width_m, b.envelope.width_m, rel));
  EXPECT_TRUE(near("env t", a.envelope.thickness_m, b.envelope.thickness_m, rel));
}

void expect_round_trip(const fm::Hand& h) {
  const std::string y1 = fm::hand_to_yaml(h);
  const fm::Hand h1 = fm::parse_hand_yaml(y1, "<round-trip>");
  expect_hands_near(h, h1, 1e-12);
  const std::string y2 = fm::hand_to_yaml(h1);
  EXPECT_EQ(y1, y2);
  EXPECT_EQ(fm::canonical_hand_sha256(h1), fm::canonical_hand_sha256(h));
}

TEST(HandYaml, DefaultHandRoundTripsExactly) {
  const fm::Hand h = fm::default_hand();
  EXPECT_NO_THROW(fm::validate_hand(h, "<default>"));
  expect_round_trip(h);
  // Values the default builds from decimal millimetres/degrees come back bit for bit.
  const fm::Hand h1 = fm::parse_hand_yaml(fm::hand_to_yaml(h), "<rt>");
  EXPECT_EQ(h1.fingers[0].phalanges[0].length_m, h.fingers[0].phalanges[0].length_m);
  EXPECT_EQ(h1.fingers[0].phalanges[0].joint_max_rad, h.fingers[0].phalanges[0].joint_max_rad);
  EXPECT_EQ(fm::canonical_hand_sha256(h), foldhand::io::sha256_hex(fm::hand_to_yaml(h)));
}

TEST(HandYaml, UnitsInTheFileAreTheReadableOnes) {
  const std::string y = fm::hand_to_yaml(fm::default_hand());
  // The paper's numbers appear as written: 116° flexion, ±18° base range, 0.4 mm wire.
  EXPECT_NE(y.find("joint_max_deg: 116\n"), std::string::npos);
  EXPECT_NE(y.find("min_deg: -18\n"), std::string::npos);
  EXPECT_NE(y.find("wire_diameter_mm: 0.4\n"), std::string::npos);
  EXPECT_NE(y.find("pulse_max_us: 2500\n"), std::string::npos);
  EXPECT_NE(y.find("rate_n_per_mm: 0.3\n"), std::string::npos);
}

// A hand with awkward values: not reachable from short decimals, springs by rate, stainless wire,
// an oblique axis, a finger without a sensor.
TEST(HandYaml, AwkwardHandRoundTrips) {
  fm::Hand h = fm::default_hand();
  h.name = "odd \"quoted\" name: with # and ünïcode";
  for (auto& f : h.fingers) {
    for (auto& p : f.phalanges) {
      p.length_m *= 1.0 / 3.0 + 0.7;
      p.joint_max_rad = std::nextafter(p.joint_max_rad, 0.0);
      p.contact_at = 1.0 / 7.0;
      p.dorsal.rate_n_per_m = 123.456789012345678;
    }
    f.mount.position_m *= M_PI / 3;
  }
  h.fingers[1].base.axis = Eigen::Vector3d(1, 2, 3).normalized();
  h.fingers[2].base.spring.geometry.reset();
  h.fingers[2].base.spring.rate_nm_per_rad = 0.0071234567890123;
  h.fingers[3].base.spring.geometry->material = fm::WireMaterial::kStainless302;
  h.fingers[3].base.spring.rate_nm_per_rad =
      fm::torsion_rate_nm_per_rad(*h.fingers[3].base.spring.geometry);
  h.fingers[4].sensor.clear();
  h.sensors.pop_back();
  h.palm.springs[0].spring.unloaded_angle_rad = 1.234567890123456789;
  h.servos[0].pulse_min_us = 543.21;
  h.control.loop_period_s = 1.0 / 300.0;
  h.envelope.length_m = 0.2031234567891234;
  ASSERT_NO_THROW(fm::validate_hand(h, "<awkward>"));
  expect_round_trip(h);
}

TEST(HandYaml, AxisIsNormalisedOnInput) {
  std::string y = fm::hand_to_yaml(fm::default_hand());
  const size_t at = y.find("axis: [0, 0, 1]");
  ASSERT_NE(at, std::string::npos);
  y.replace(at, 15, "axis: [0, 0, 2.5]");
  const fm::Hand h = fm::parse_hand_yaml(y, "<axis>");
  EXPECT_EQ(h.fingers[0].base.axis, Eigen::Vector3d(0, 0, 1));
}

// MODEL-NOTES §1 and spring_rate.hpp: by hand, 207e3 N/mm² · 0.4⁴ mm⁴ / (64 · 4.6 mm · 3) =
// 5.999 N·mm/rad for the 0.4 × 5 × 3 × 60 base spring; 207e3 · 0.7⁴ / (64 · 3.3 · 3) = 78.44 for
// the 0.7 × 4 × 3 × 60 palm spring. Resolved through the file, not from the struct.
TEST(HandYaml, ResolvedSpringRatesFromWireGeometry) {
  const fm::Hand h = fm::parse_hand_yaml(fm::hand_to_yaml(fm::default_hand()), "<default>");
  for (const auto& f : h.fingers) {
    ASSERT_TRUE(f.base.spring.geometry.has_value());
    EXPECT_NEAR(f.base.spring.rate_nm_per_rad * 1e3, 6.0, 0.06) << f.name;
  }
  for (const auto& s : h.palm.springs) EXPECT_NEAR(s.spring.rate_nm_per_rad * 1e3, 78.44, 0.78);
}

TEST(HandYaml, ExampleFilesLoadAndRoundTrip) {
  const fs::path dir = fs::path(FOLDHAND_SOURCE_DIR) / "examples" / "hands";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    SCOPED_TRACE(e.path().string());
    fm::Hand h;
    ASSERT_NO_THROW(h = fm::load_hand_file(e.path().string()));
    expect_round_trip(h);
  }
  EXPECT_GE(n, 2);
  const fm::Hand four = fm::load_hand_file((dir / "four_finger_three_joint.yaml").string());
  EXPECT_EQ(four.fingers.size(), 4u);
  for (const auto& f : four.fingers) EXPECT_EQ(f.phalanges.size(), 3u) << f.name;
  const fm::Hand rate = fm::load_hand_file((dir / "springs_by_rate.yaml").string());
  for (const auto& f : rate.fingers) EXPECT_FALSE(f.base.spring.geometry.has_value()) << f.name;
  // The rates are the file's numbers, not the default's.
  EXPECT_NE(rate.fingers[0].base.spring.rate_nm_per_rad,
            fm::default_hand().fingers[0].base.spring.rate_nm_per_rad);
}

}  // namespace

#include <yaml-cpp/yaml.h>

namespace {

void collect_keys(const YAML::Node& n, std::set<std::string>& numeric, std::set<std::string>& all,
                  const std::string& key = "") {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      all.insert(k);
      collect_keys(kv.second, numeric, all, k);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) collect_keys(e, numeric, all, key);
  } else if (n.IsScalar() && n.Tag() == "?") {
    double x;
    if (YAML::convert<double>::decode(n, x)) numeric.insert(key);
  }
}

bool ends_with(const std::string& s, const std::string& suf) {
  return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

// The canonical file carries units in its key names, and the schema document names every key.
TEST(HandYaml, EveryNumericKeyNamesItsUnitAndIsDocumented) {
  const YAML::Node root = YAML::Load(fm::hand_to_yaml(fm::default_hand()));
  std::set<std::string> numeric, all;
  collect_keys(root, numeric, all);
  const std::set<std::string> unitless = {"schema_version", "side",     "layer",      "channel",
                                          "direction",      "adc_bits", "contact_at", "total_coils",
                                          "friction_mu",    "axis"};
  const std::vector<std::string> units = {"_mm", "_deg", "_us",          "_ms",
                                          "_n",  "_nmm", "_nmm_per_rad", "_n_per_mm",
                                          "_v",  "_ohm", "_deg_per_n",   "_deg_s_per_n"};
  for (const auto& k : numeric) {
    if (unitless.count(k)) continue;
    bool ok = false;
    for (const auto& u : units) ok = ok || ends_with(k, u);
    EXPECT_TRUE(ok) << "numeric key without a unit suffix: " << k;
  }
  std::ifstream in(fs::path(FOLDHAND_SOURCE_DIR) / "model" / "hand" / "hand-file.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  ASSERT_FALSE(doc.empty());
  for (const auto& k : all)
    EXPECT_TRUE(doc.find("`" + k + "`") != std::string::npos ||
                doc.find("." + k + "`") != std::string::npos)
        << "key not documented in hand-file.md: " << k;
}

}  // namespace
