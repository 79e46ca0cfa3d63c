// The generated header compiles as C99 for the Cortex-M3 and as C and C++ on the host, with all
// warnings as errors; its compile-time checks actually reject a broken header; names that could
// break C text cannot.
#include <regex>

#include "firmware_fixture.hpp"
#include "firmware_params/c_identifier.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::firmware::testing {
namespace {

// Uses every inline function, so their bodies are compiled with the strict flags.
const char* kUseAll = R"(#include "hand_params.h"
int use_all(void);
int use_all(void) {
  hand_thumb_pd_state pd;
  int32_t acc = 0;
  uint8_t i;
  hand_thumb_pd_init(&pd);
  for (i = 0; i < HAND_SENSOR_COUNT; ++i) acc += hand_adc_to_force_mn(i, 1000);
  acc += hand_thumb_pd_step(&pd, acc);
  for (i = 0; i < HAND_SERVO_COUNT; ++i)
    acc += hand_servo_wind_mdeg_to_pulse_us(i, hand_servo_pulse_to_wind_mdeg(i, 1500));
  for (i = 0; i < HAND_FINGER_COUNT; ++i)
    acc += hand_finger_tendon_um_to_pulse_us(i, hand_finger_pulse_to_tendon_um(i, 1500));
#if HAND_PALM_AVAILABLE
  acc += hand_palm_frame_angle_at_pulse_mdeg(0, 2000) + hand_palm_pulse_for_frame_angle_us(0, 1000);
#endif
  return acc + hand_force_over_limit(acc) + HAND_PARAMS_SCHEMA_VERSION + (int)HAND_PARAMS_SOURCE_HASH32;
}
)";

class HeaderCompile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    header_ = new std::string(
        generate_hand_params_header(make_inputs(model::default_hand()), HeaderOptions{}).text);
  }
  static void TearDownTestSuite() { delete header_; }
  static std::string* header_;
};
std::string* HeaderCompile::header_ = nullptr;

TEST_F(HeaderCompile, CortexM3C99Strict) {
  std::string log;
  EXPECT_EQ(compile_against(*header_, kArmCc + " -O2", kUseAll, &log), 0) << log;
}

TEST_F(HeaderCompile, HostGccC99AndC11Strict) {
  std::string log;
  EXPECT_EQ(compile_against(*header_, "gcc -std=c99 " + kStrict, kUseAll, &log), 0) << log;
  EXPECT_EQ(compile_against(*header_, "gcc -std=c11 " + kStrict, kUseAll, &log), 0) << log;
}

TEST_F(HeaderCompile, HostGxxCpp11AndCpp20Strict) {
  std::string log;
  EXPECT_EQ(compile_against(*header_, "g++ -x c++ -std=c++11 " + kStrict, kUseAll, &log), 0) << log;
  EXPECT_EQ(compile_against(*header_, "g++ -x c++ -std=c++20 " + kStrict, kUseAll, &log), 0) << log;
}

// The static-assert macro must stop the build in each dialect (negative-array typedef in C99,
// _Static_assert in C11, static_assert in C++), and accept a true condition.
TEST_F(HeaderCompile, StaticAssertMacroFiresInEveryDialect) {
  const std::string good = "#include \"hand_params.h\"\nHAND_STATIC_ASSERT(1 + 1 == 2, \"ok\");\n";
  const std::string bad = "#include \"hand_params.h\"\nHAND_STATIC_ASSERT(1 + 1 == 3, \"no\");\n";
  for (const std::string& cc : {kArmCc, "gcc -std=c99 " + kStrict, "gcc -std=c11 " + kStrict,
                                "g++ -x c++ -std=c++17 " + kStrict}) {
    std::string log;
    EXPECT_EQ(compile_against(*header_, cc, good, &log), 0) << cc << "\n" << log;
    EXPECT_NE(compile_against(*header_, cc, bad, &log), 0) << cc;
  }
}

// Hand-edit the header the way a careless fix would: the checks must reject it at compile time.
TEST_F(HeaderCompile, CompileTimeChecksRejectEditedHeader) {
  const std::string main_c = "#include \"hand_params.h\"\n";
  std::string log;
  ASSERT_EQ(compile_against(*header_, kArmCc, main_c, &log), 0) << log;
  // 1. A force-table node below its predecessor (non-monotone table).
  {
    std::smatch m;
    const std::regex node("#define (HAND_FT_INDEX_TIP_05_MN) (-?[0-9]+)");
    ASSERT_TRUE(std::regex_search(*header_, m, node));
    const std::string edited = std::regex_replace(*header_, node, "#define $1 -1000000",
                                                  std::regex_constants::format_first_only);
    EXPECT_NE(compile_against(edited, kArmCc, main_c, &log), 0) << "non-monotone table compiled";
  }
  // 2. A servo's neutral pulse below its minimum.
  {
    const std::regex neutral("#define (HAND_SERVO_THUMB_PULSE_NEUTRAL_US) [0-9]+");
    ASSERT_TRUE(std::regex_search(*header_, neutral));
    const std::string edited = std::regex_replace(*header_, neutral, "#define $1 100");
    EXPECT_NE(compile_against(edited, kArmCc, main_c, &log), 0) << "min > neutral compiled";
  }
  // 3. A table with a node missing (size check).
  {
    const std::regex arr(
        "(static const int32_t hand_force_table_thumb_tip_mn\\[\\] = \\{)"
        "HAND_FT_THUMB_TIP_00_MN, ");
    ASSERT_TRUE(std::regex_search(*header_, arr));
    const std::string edited = std::regex_replace(*header_, arr, "$1");
    EXPECT_NE(compile_against(edited, kArmCc, main_c, &log), 0) << "short table compiled";
  }
}

TEST_F(HeaderCompile, ExampleControlStepBuildsForCortexM3) {
  const std::string dir = scratch_dir("example");
  write_text(dir + "/hand_params.h", *header_);
  std::string log;
  EXPECT_EQ(run("cd '" + dir + "' && " + kArmCc + " -O2 -I. -I'" + kExampleDir + "' -c '" +
                    kExampleDir + "/control_step.c' -o control_step.o",
                &log),
            0)
      << log;
  EXPECT_TRUE(std::filesystem::exists(dir + "/control_step.o"));
  std::filesystem::remove_all(dir);
}

TEST(CIdentifier, DeterministicAndSafe) {
  EXPECT_EQ(c_identifier("index_tip"), "INDEX_TIP");
  EXPECT_EQ(c_identifier("Index tip #2"), "INDEX_TIP_2");
  EXPECT_EQ(c_identifier("  a--b  "), "A_B");
  EXPECT_EQ(c_identifier("tip*/ \"x\"\n"), "TIP_X");
  EXPECT_EQ(c_identifier("pouce\xc3\xa9"), "POUCE");  // UTF-8 bytes are not identifier chars
  EXPECT_EQ(c_identifier("*/"), "");
  EXPECT_EQ(comment_safe("a*/b\"c\nd\\e?"
                         "?/f"),
            "a_/b_c d_e__/f");
}

// Names holding a comment terminator, quotes, a backslash, a trigraph and a newline end up in
// comments and identifiers; the header must still compile everywhere.
TEST(HeaderNames, HostileNamesCannotBreakTheHeader) {
  model::Hand hand = model::default_hand();
  const std::string evil_sensor =
      "thumb*/ int x = \"1\"; /*\ntip\\?"
      "?/";
  const std::string evil_servo = "thumb \"servo\" */\n#error broken";
  hand.sensors[0].name = evil_sensor;
  hand.fingers[0].sensor = evil_sensor;
  hand.servos[0].name = evil_servo;
  hand.fingers[0].servo = evil_servo;
  hand.name = "*/ #error hand \"name\"\n";
  FirmwareInputs in = make_inputs(hand);
  in.hand_source = "dir/*/hand\".yaml";
  in.calibration_source = "calib\n#error.json";
  const std::string text = generate_hand_params_header(in, HeaderOptions{}).text;
  EXPECT_NE(text.find("#define HAND_SENSOR_THUMB_INT_X_1_TIP 0"), std::string::npos);
  EXPECT_NE(text.find("#define HAND_SERVO_THUMB_SERVO_ERROR_BROKEN 0"), std::string::npos);
  std::string log;
  EXPECT_EQ(compile_against(text, kArmCc, kUseAll, &log), 0) << log;
  EXPECT_EQ(compile_against(text, "g++ -x c++ -std=c++17 " + kStrict, kUseAll, &log), 0) << log;
}

TEST(HeaderNames, CollidingIdentifiersAreAnInputError) {
  model::Hand hand = model::default_hand();
  hand.sensors[1].name = "thumb-tip";  // → THUMB_TIP, as sensors[0] "thumb_tip"
  hand.fingers[1].sensor = "thumb-tip";
  FirmwareInputs in = make_inputs(hand);
  in.calibration.sensors[1].sensor = "thumb-tip";
  try {
    generate_hand_params_header(in, HeaderOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "sensors[1].name");
    EXPECT_NE(std::string(e.what()).find("THUMB_TIP"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace foldhand::firmware::testing
