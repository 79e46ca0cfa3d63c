// Hand parameters by key path: values land in the SI fields in the key's unit, names and indices
// address the same element, and every kind of bad path is refused with the path named.
#include <gtest/gtest.h>

#include <cmath>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "model/io/input_error.hpp"

namespace fm = foldhand::model;

namespace {

TEST(HandParameter, SetsLengthInMillimetresByNameAndByIndex) {
  const fm::Hand h = fm::default_hand();
  const int index = h.finger_index("index");
  ASSERT_GE(index, 0);
  const fm::Hand a = fm::set_hand_parameters(h, {{"fingers[index].phalanges[0].length_mm", 47.5}});
  EXPECT_DOUBLE_EQ(a.fingers[index].phalanges[0].length_m, 0.0475);
  const fm::Hand b = fm::set_hand_parameters(
      h, {{"fingers[" + std::to_string(index) + "].phalanges[0].length_mm", 47.5}});
  EXPECT_DOUBLE_EQ(b.fingers[index].phalanges[0].length_m, 0.0475);
  // Nothing else moved.
  EXPECT_EQ(a.fingers[index].phalanges[1].length_m, h.fingers[index].phalanges[1].length_m);
  EXPECT_DOUBLE_EQ(fm::get_hand_parameter(a, "fingers[index].phalanges[0].length_mm"), 47.5);
}

TEST(HandParameter, DegreesAndPalmScalars) {
  const fm::Hand h = fm::default_hand();
  const fm::Hand a = fm::set_hand_parameters(
      h, {{"palm.frames[thumb].abduction_max_deg", 30}, {"palm.layer_offset_d_mm", 6}});
  const int thumb = a.frame_index("thumb");
  EXPECT_NEAR(a.palm.frames[thumb].abduction_max_rad, 30 * M_PI / 180, 1e-15);
  EXPECT_DOUBLE_EQ(a.palm.layer_offset_d_m, 0.006);
  EXPECT_DOUBLE_EQ(fm::get_hand_parameter(h, "palm.layer_offset_d_mm"),
                   h.palm.layer_offset_d_m * 1e3);
}

TEST(HandParameter, RateOfAGeometrySpringIsTheResolvedRateAndSettingItReplacesGeometry) {
  const fm::Hand h = fm::default_hand();
  const int thumb = h.finger_index("thumb");
  ASSERT_TRUE(h.fingers[thumb].base.spring.geometry.has_value());
  // The paper's 0.4 x 5 x 3 base spring: 5.999 N·mm/rad (hand-file.md).
  const std::string path = "fingers[thumb].base.spring.rate_nmm_per_rad";
  EXPECT_NEAR(fm::get_hand_parameter(h, path), h.fingers[thumb].base.spring.rate_nm_per_rad * 1e3,
              1e-9);
  const fm::Hand a = fm::set_hand_parameters(h, {{path, 9.0}});
  EXPECT_DOUBLE_EQ(a.fingers[thumb].base.spring.rate_nm_per_rad, 9e-3);
  EXPECT_FALSE(a.fingers[thumb].base.spring.geometry.has_value());
  EXPECT_EQ(a.fingers[thumb].base.spring.unloaded_angle_rad,
            h.fingers[thumb].base.spring.unloaded_angle_rad);
}

TEST(HandParameter, VectorElement) {
  const fm::Hand h = fm::default_hand();
  const fm::Hand a = fm::set_hand_parameters(h, {{"fingers[thumb].mount.position_mm[2]", 1.5}});
  EXPECT_DOUBLE_EQ(a.fingers[0].mount.position_m.z(), 1.5e-3);
  EXPECT_EQ(a.fingers[0].mount.position_m.x(), h.fingers[0].mount.position_m.x());
}

void expect_refused(const std::string& path, double v, const std::string& fragment) {
  const fm::Hand h = fm::default_hand();
  try {
    fm::set_hand_parameters(h, {{path, v}}, "spec.yaml", 7);
    ADD_FAILURE() << path << " accepted";
  } catch (const foldhand::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("spec.yaml:7"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(HandParameter, BadPathsAreRefusedWithThePathNamed) {
  expect_refused("fingers[index].phalanges[0].lenght_mm", 40, "valid keys there");
  expect_refused("fingers[pinky].phalanges[0].length_mm", 40, "no element 'pinky'");
  expect_refused("fingers[index].phalanges[7].length_mm", 40, "no element '7'");
  expect_refused("fingers[index].phalanges", 40, "single number");
  expect_refused("fingers[index].name", 40, "not a number");
  expect_refused("palm..servo", 40, "empty key");
  expect_refused("fingers[index].phalanges[0].length_mm", -3, "invalid hand");
  expect_refused("fingers[index].phalanges[0].length_mm", NAN, "finite");
}

TEST(HandParameter, ListedPathsAllReadBack) {
  const fm::Hand h = fm::default_hand();
  const auto paths = fm::list_hand_parameters(h);
  EXPECT_GT(paths.size(), 100u);
  for (const auto& p : paths) EXPECT_NO_THROW(fm::get_hand_parameter(h, p)) << p;
}

}  // namespace
