// The emitter writes what a FirmwareParams value holds and nothing it computes itself: values set
// by hand in a FirmwareParams show up unchanged in the macros. The static inline helpers are the
// checked-in firmware_params/runtime/hand_params_runtime.h: the embedded copy is that file byte
// for byte (a stale build fails here), and every section of it is in the header, verbatim, where
// it applies (the compile and Cortex-M3 tests then compile and run those sections).
#include <regex>

#include "firmware_fixture.hpp"
#include "firmware_params/firmware_params.hpp"
#include "firmware_params/runtime_text.hpp"
#include "tests/support/variant_hands.hpp"

namespace foldhand::firmware::testing {
namespace {

long long macro(const std::string& text, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("#define " + name + " \\(?(-?[0-9]+)\\)?\\s")))
    throw std::runtime_error("macro " + name + " not found");
  return std::stoll(m[1]);
}

size_t count(const std::string& text, std::string_view part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(HeaderEmitter, WritesTheValuesItIsGiven) {
  FirmwareParams p = compute_firmware_params(make_inputs(model::default_hand()), HeaderOptions{});
  p.servos[1].channel = 201;
  p.servos[2].pulse_neutral_us = 1234;
  p.fingers[3].tendon_stroke_um = 777777;
  p.sensors[0].table.values_mn[5] = 4242;
  p.sensors[4].rated_full_scale_mn = 99001;
  p.thumb->kp_mdeg_per_mn_q16 = 31337;
  p.safety.max_tendon_tension_mn = 12345;
  p.palm->pulse_us[3] = 1777;
  const size_t nf = p.palm->frame_ids.size();
  std::string row2 = "\n  ";
  for (size_t f = 0; f < nf; ++f) {
    p.palm->angle_mdeg[2 * nf + f] = -5555 - static_cast<int32_t>(f);
    row2 += (f ? ", " : "") + std::to_string(-5555 - static_cast<int>(f));
  }
  const std::string t = emit_hand_params_header(p);
  const std::string S1 = "HAND_SERVO_" + p.servos[1].id, S2 = "HAND_SERVO_" + p.servos[2].id;
  EXPECT_EQ(macro(t, S1 + "_CHANNEL"), 201);
  EXPECT_EQ(macro(t, S2 + "_PULSE_NEUTRAL_US"), 1234);
  EXPECT_EQ(macro(t, "HAND_FINGER_" + p.fingers[3].id + "_TENDON_STROKE_UM"), 777777);
  EXPECT_EQ(macro(t, "HAND_FT_" + p.sensors[0].id + "_05_MN"), 4242);
  EXPECT_EQ(macro(t, "HAND_SENSOR_" + p.sensors[4].id + "_RATED_FULL_SCALE_MN"), 99001);
  EXPECT_EQ(macro(t, "HAND_THUMB_KP_MDEG_PER_MN_Q16"), 31337);
  EXPECT_EQ(macro(t, "HAND_MAX_TENDON_TENSION_MN"), 12345);
  EXPECT_EQ(macro(t, "HAND_PALM_ROW_03_PULSE_US"), 1777);
  EXPECT_NE(t.find(row2 + ",\n"), std::string::npos) << row2;
  // Counts come from the value's vectors.
  p.fingers.pop_back();
  EXPECT_EQ(macro(emit_hand_params_header(p), "HAND_FINGER_COUNT"), 4);
}

TEST(HeaderEmitter, WithoutThumbOrPalmTheirSectionsAreLeftOut) {
  FirmwareParams p = compute_firmware_params(make_inputs(model::default_hand()), HeaderOptions{});
  p.thumb.reset();
  p.palm.reset();
  p.palm_absent_reason = "left out by the test";
  const std::string t = emit_hand_params_header(p);
  EXPECT_EQ(macro(t, "HAND_THUMB_FORCE_CONTROL_AVAILABLE"), 0);
  EXPECT_EQ(macro(t, "HAND_PALM_AVAILABLE"), 0);
  EXPECT_EQ(macro(t, "HAND_PALM_FOLDS"), 1);
  EXPECT_NE(t.find(" * NOT INCLUDED: left out by the test\n"), std::string::npos);
  EXPECT_EQ(count(t, runtime_section("thumb_pd")), 0u);
  EXPECT_EQ(count(t, runtime_section("palm")), 0u);
  EXPECT_EQ(count(t, runtime_section("safety")), 1u);
}

TEST(HeaderRuntime, EmbeddedTextIsTheCheckedInFile) {
  const std::string file = read_text(std::string(FOLDHAND_SOURCE_DIR) +
                                     "/firmware_params/runtime/hand_params_runtime.h");
  ASSERT_FALSE(file.empty());
  EXPECT_TRUE(runtime_file_text() == file) << "rebuild: the embedded runtime is stale";
  const std::vector<std::string> want = {"fixed_point", "sensors", "servos", "fingers",
                                         "thumb_pd",    "safety",  "palm"};
  EXPECT_EQ(runtime_section_names(), want);
  EXPECT_THROW(runtime_section("no_such_section"), std::logic_error);
  // The sections and their markers make up the file after its preamble, in order.
  std::string joined;
  for (const auto& n : want) joined += std::string(runtime_section(n));
  size_t markers = 0;
  std::string rest;
  std::istringstream lines(file);
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("/* @section ", 0) == 0 || l == "/* @end */")
      ++markers;
    else if (markers > 0 && markers <= want.size())
      rest += l + "\n";
  }
  EXPECT_EQ(markers, want.size() + 1);
  EXPECT_EQ(rest, joined);
}

// Every section the header needs is in it once, verbatim, on every hand (thumb and palm sections
// where the hand has them).
TEST(HeaderRuntime, EverySectionIsInTheHeaderVerbatim) {
  using namespace foldhand::testing;
  for (const auto& [id, hand, thumb, palm] :
       std::vector<std::tuple<std::string, model::Hand, bool, bool>>{
           {"default", model::default_hand(), true, true},
           {"no_thumb", variant_no_thumb(), false, true},
           {"fixed_palm", variant_fixed_palm(), true, false}}) {
    SCOPED_TRACE(id);
    const std::string t =
        generate_hand_params_header(make_inputs(hand, palm), HeaderOptions{}).text;
    for (const std::string& n : runtime_section_names()) {
      const size_t want = (n == "thumb_pd" && !thumb) || (n == "palm" && !palm) ? 0 : 1;
      EXPECT_EQ(count(t, runtime_section(n)), want) << n;
    }
    EXPECT_EQ(t.find("@section"), std::string::npos);
    EXPECT_EQ(t.find("#error"), std::string::npos);
  }
}

// The runtime file is not a header to include: it says so at compile time.
TEST(HeaderRuntime, IncludingTheRuntimeFileDirectlyFails) {
  std::string log;
  const std::string main_c = "#include \"" + std::string(FOLDHAND_SOURCE_DIR) +
                             "/firmware_params/runtime/hand_params_runtime.h\"\n";
  EXPECT_NE(compile_against("", "gcc -std=c99", main_c, &log, "runtime"), 0);
  EXPECT_NE(log.find("include that instead"), std::string::npos) << log;
}

}  // namespace
}  // namespace foldhand::firmware::testing
