// Every command on hands a designer writes (issue: "any hand is the rule"): four variants the
// suite builds itself (tests/support/variant_hands.hpp: no little finger with longer fingers,
// three fingers, three phalanges, six fingers), each run through table1, grasp, workspace,
// inhand, optimize, study sweep, firmware and hand export by the built CLI. What is checked is
// what a wrong program would get wrong: exit status, that configurations are named by the hand's
// own fingers, that rows the hand cannot have are n/a with the reason, and counts that follow
// from the hand file alone (joints in the exports, sensors in the header).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "calibrate/calibration.hpp"
#include "model/grasp/grasp_configuration.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/palm/palm_folds.hpp"
#include "tests/firmware/firmware_fixture.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/variant_hands.hpp"

namespace fs = std::filesystem;
using foldhand::model::Hand;
using foldhand::testing::run_cli;
using foldhand::testing::slurp;
using Json = nlohmann::json;

namespace {

fs::path scratch(const std::string& tag) {
  return foldhand::testing::scratch_dir("variant_" + tag);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

class VariantCli : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    for (auto& v : foldhand::testing::folding_variants())
      if (v.id == GetParam()) hand_ = v.hand;
    if (GetParam() == "fixed_palm") hand_ = foldhand::testing::variant_fixed_palm();
    folds_ = foldhand::model::palm_folds(hand_);
    ASSERT_FALSE(hand_.fingers.empty());
    file_ = foldhand::testing::write_variant(hand_, GetParam());
    dir_ = scratch(GetParam());
  }
  void TearDown() override { fs::remove_all(dir_); }
  Hand hand_;
  bool folds_ = true;
  std::string file_;
  fs::path dir_;
};

TEST_P(VariantCli, ValidatesAndRoundTrips) {
  EXPECT_NO_THROW(foldhand::model::validate_hand(hand_, GetParam()));
  const auto r = run_cli("hand validate " + file_);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(foldhand::model::hand_to_yaml(foldhand::model::load_hand_file(file_)),
            foldhand::model::hand_to_yaml(hand_));
}

// Table I: the paper's rows where the hand has those fingers (by name), n/a otherwise, and an
// extra --config row by name; the numbers in each row name the same fingers in this hand.
TEST_P(VariantCli, Table1NamesTheHandsOwnFingers) {
  const auto r =
      run_cli("table1 --samples 1024 --json --hand " + file_ + " --config thumb,index", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const Json j = Json::parse(r.out);
  const std::vector<std::vector<std::string>> paper = {
      {"thumb", "index", "middle", "ring", "little"},
      {"thumb", "index", "middle", "ring"},
      {"thumb", "index", "ring"},
      {"thumb", "index", "middle"},
      {"thumb", "little"}};
  std::set<std::string> have;
  for (const auto& f : hand_.fingers) have.insert(f.name);
  ASSERT_GE(j["rows"].size(), 10u);
  for (size_t k = 0; k < paper.size(); ++k) {
    bool all = true;
    for (const auto& n : paper[k]) all = all && have.count(n);
    for (int s = 0; s < 2; ++s) {
      const Json& c = j["rows"][2 * k + static_cast<size_t>(s)];
      EXPECT_EQ(c["fingers"].get<std::vector<std::string>>().size(), paper[k].size());
      EXPECT_EQ(c["applicable"].get<bool>(), all && (s == 0 || folds_)) << c.dump();
      if (!all) {
        EXPECT_NE(c["reason"].get<std::string>().find("no finger named"), std::string::npos);
        continue;
      }
      if (s == 1 && !folds_) {
        EXPECT_NE(c["reason"].get<std::string>().find("does not fold"), std::string::npos);
        continue;
      }
      for (size_t i = 0; i < c["config"].size(); ++i)
        EXPECT_EQ(hand_.fingers[c["config"][i].get<size_t>() - 1].name,
                  c["fingers"][i].get<std::string>());
      EXPECT_GE(c["eta"].get<double>(), 0.0);
      EXPECT_LE(c["eta"].get<double>(), 1.0);
    }
  }
  // The extra row: thumb and index, wherever they sit in the finger list.
  const Json& extra = j["rows"][10];
  EXPECT_EQ(extra["fingers"], Json::array({"thumb", "index"}));
  EXPECT_EQ(extra["config"],
            Json::array({hand_.finger_index("thumb") + 1, hand_.finger_index("index") + 1}));
  // Four trends, each judged (a verdict word) — none crashes for a missing row.
  ASSERT_EQ(j["trends"].size(), 5u);
  for (const auto& t : j["trends"])
    EXPECT_TRUE(std::set<std::string>({"holds", "does not hold", "undetermined", "n/a"})
                    .count(t["verdict"].get<std::string>()));
}

TEST_P(VariantCli, GraspTakesFingerNamesAndNumbersAlike) {
  const std::string numbers = std::to_string(hand_.finger_index("thumb") + 1) + "," +
                              std::to_string(hand_.finger_index("middle") + 1);
  const auto a =
      run_cli("grasp --samples 1024 --json --config thumb,middle --hand " + file_, false);
  const auto b =
      run_cli("grasp --samples 1024 --json --config " + numbers + " --hand " + file_, false);
  ASSERT_EQ(a.status, 0) << a.out;
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_EQ(a.out, b.out);  // the same configuration, the same seed: the same bytes
  const auto bad = run_cli("grasp --config thumb,pinky --hand " + file_);
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("foldhand: error:"), std::string::npos);
  EXPECT_NE(bad.out.find("pinky"), std::string::npos);
}

TEST_P(VariantCli, WorkspaceOfEveryFinger) {
  for (const char* state : {"fixed", "compliant", "folding"}) {
    if (std::string(state) == "folding" && !folds_) {
      const auto r = run_cli("workspace --samples 2048 --state folding --hand " + file_);
      EXPECT_EQ(r.status, 2) << r.out;
      EXPECT_NE(r.out.find("does not fold"), std::string::npos) << r.out;
      continue;
    }
    const auto r = run_cli(
        std::string("workspace --samples 2048 --json --state ") + state + " --hand " + file_,
        false);
    ASSERT_EQ(r.status, 0) << state << r.out;
    const Json j = Json::parse(r.out);
    EXPECT_GT(j["hull_volume_m3"].get<double>(), 0.0) << state;
    EXPECT_EQ(j["fingers"].size(), hand_.fingers.size()) << state;
  }
}

// The in-hand model runs on any hand with thumb, index and middle first and a folding palm; it
// either simulates or says why no tripod exists — exit 0 or 2, never a crash.
TEST_P(VariantCli, InhandRunsOrSaysWhy) {
  const auto r = run_cli("inhand --diameter-mm 65 --mass-g 11 --steps 2 --json --hand " + file_);
  EXPECT_TRUE(r.status == 0 || r.status == 2) << r.out;
  if (r.status == 2) {
    EXPECT_NE(r.out.find("foldhand: error:"), std::string::npos) << r.out;
  }
}

TEST_P(VariantCli, OptimizeASmallSpec) {
  write(dir_ / "spec.yaml",
        "variables:\n"
        "  - {path: \"fingers[index].phalanges[0].length_mm\", min: 20, max: 60}\n"
        "objective:\n"
        "  - {metric: eta, config: [thumb, index, middle], palm: " +
            std::string(folds_ ? "folding" : "adducted") +
            ", weight: 1}\n"
            // The default palm springs are over their allowable stress when the palm is closed
            // (README, model section), as in examples/optimize/: only the finger springs count.
            "constraints: {spring_stress: fingers}\n"
            "algorithm: {global: GN_ISRES, local: LN_COBYLA, global_evaluations: 3, "
            "local_evaluations: 2, seed: 1}\n"
            "sampling: {samples: 8192, seed: 1, replicates: 2}\n");
  const auto r = run_cli("optimize " + (dir_ / "spec.yaml").string() + " --hand " + file_ +
                         " --out " + (dir_ / "opt").string());
  ASSERT_EQ(r.status, 0) << r.out;
  // The optimised hand is a valid hand file with this hand's fingers.
  bool found = false;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "opt"))
    if (e.path().extension() == ".yaml" &&
        e.path().filename().string().find("hand") != std::string::npos) {
      const Hand h = foldhand::model::load_hand_file(e.path().string());
      EXPECT_EQ(h.fingers.size(), hand_.fingers.size());
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST_P(VariantCli, SweepTwoPoints) {
  write(dir_ / "sweep.yaml",
        "design: grid\n"
        "parameters:\n"
        "  - {path: \"fingers[index].phalanges[0].length_mm\", min: 40, max: 50, steps: 2}\n"
        "metrics:\n"
        "  - {metric: eta, config: [thumb, index], palm: adducted}\n"
        "samples: 1024\nseed: 1\n");
  const auto r = run_cli("study sweep " + (dir_ / "sweep.yaml").string() + " --hand " + file_ +
                         " --out " + (dir_ / "sweep").string());
  ASSERT_EQ(r.status, 0) << r.out;
  bool csv = false;
  for (const auto& e : fs::directory_iterator(dir_ / "sweep"))
    if (e.path().extension() == ".csv") {
      csv = true;
      // header + two points
      const std::string t = slurp(e.path());
      EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 3) << t;
    }
  EXPECT_TRUE(csv);
}

// The header carries one sensor entry per sensor of this hand and one servo per servo.
TEST_P(VariantCli, FirmwareHeaderForTheHandsSensorsAndServos) {
  const auto calib = foldhand::firmware::testing::make_calibration(hand_);
  write(dir_ / "calib.json", foldhand::calibrate::calibration_to_json(calib));
  const auto r = run_cli("firmware --hand " + file_ + " --calib " + (dir_ / "calib.json").string() +
                         " --out " + (dir_ / "hand_params.h").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string h = slurp(dir_ / "hand_params.h");
  EXPECT_NE(h.find("#define HAND_SENSOR_COUNT " + std::to_string(hand_.sensors.size())),
            std::string::npos);
  EXPECT_NE(h.find("#define HAND_SERVO_COUNT " + std::to_string(hand_.servos.size())),
            std::string::npos);
  EXPECT_NE(h.find("#define HAND_FINGER_COUNT " + std::to_string(hand_.fingers.size())),
            std::string::npos);
}

// URDF and MJCF: one flexion joint per phalanx and one base joint per finger, named by the hand.
TEST_P(VariantCli, ExportsHaveEveryJoint) {
  for (const char* fmt : {"urdf", "mjcf"}) {
    const auto r = run_cli("hand export " + file_ + " --format " + fmt, false);
    ASSERT_EQ(r.status, 0) << fmt;
    for (const auto& f : hand_.fingers) {
      EXPECT_NE(r.out.find("\"" + f.name + "_base\""), std::string::npos) << fmt << f.name;
      for (size_t k = 1; k <= f.phalanges.size(); ++k)
        EXPECT_NE(r.out.find("\"" + f.name + "_j" + std::to_string(k) + "\""), std::string::npos)
            << fmt << " " << f.name << k;
      EXPECT_EQ(r.out.find("\"" + f.name + "_j" + std::to_string(f.phalanges.size() + 1) + "\""),
                std::string::npos)
          << fmt << " " << f.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Hands, VariantCli,
                         ::testing::Values("no_little_longer", "three_fingers", "three_phalanges",
                                           "six_fingers", "fixed_palm"),
                         [](const auto& info) { return info.param; });

}  // namespace

namespace {

// `table1` and `grasp` on the built-in hand: the JSON a script reads, the seed reproducing the
// bytes (and another seed not), bad configurations refused with exit 2 and the option named.
TEST(Table1Cli, JsonKeysSeedsAndRefusals) {
  const std::string args = "table1 --samples 2048 --json --seed 7";
  const auto a = run_cli(args, false), b = run_cli(args, false);
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_EQ(a.out, b.out);
  const Json j = Json::parse(a.out);
  for (const char* k : {"version", "hand_file", "hand_sha256", "samples", "seed", "units", "rows",
                        "trends", "min_instances"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["seed"], 7);
  ASSERT_EQ(j["rows"].size(), 10u);  // five paper configurations × (U, F) on the paper's hand
  for (const char* k : {"config", "fingers", "paper_config", "palm", "applicable", "samples",
                        "instances", "eta", "eta_se", "mssv", "mssv_se", "mvm", "mvm_se", "paper"})
    EXPECT_TRUE(j["rows"][0].contains(k)) << k;
  EXPECT_EQ(j["rows"][0]["config"], j["rows"][0]["paper_config"]);  // the paper's own hand
  const auto c = run_cli("table1 --samples 2048 --json --seed 8", false);
  ASSERT_EQ(c.status, 0);
  EXPECT_NE(Json::parse(c.out)["rows"], j["rows"]);  // another point set, other estimates
  for (const char* bad : {"index,middle", "thumb,thumb", "thumb,9", "thumb,"}) {
    const auto r = run_cli(std::string("table1 --samples 1024 --config ") + bad);
    EXPECT_EQ(r.status, 2) << bad << r.out;
    EXPECT_NE(r.out.find("foldhand: error:"), std::string::npos) << bad;
    EXPECT_NE(r.out.find("--config"), std::string::npos) << bad;
  }
}

TEST(GraspCli, JsonKeysAndSeeds) {
  const auto a =
      run_cli("grasp --config thumb,index,middle --palm folding --samples 2048 --json", false);
  ASSERT_EQ(a.status, 0) << a.out;
  const Json j = Json::parse(a.out);
  for (const char* k : {"version", "config", "palm", "samples", "seed", "instances", "eta",
                        "eta_se", "mssv", "mvm", "ssv", "vm", "hand_sha256"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["config"], Json::array({1, 2, 3}));
  EXPECT_EQ(j["palm"], "folding");
  const auto b = run_cli("grasp --config 1,2,3 --palm folding --samples 2048 --json", false);
  EXPECT_EQ(a.out, b.out);
  const auto r = run_cli("grasp --config 2,3");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("must contain the thumb"), std::string::npos) << r.out;
}

// The force-controlled finger is the thumb by name: last in the list it is still the one the
// header's PD drives; a hand without a thumb gets no force-control section and still compiles for
// the Cortex-M3; grasp configurations need the thumb only where there is one.
TEST(ThumbByName, HeaderAndConfigurationsFollowTheName) {
  const fs::path d = scratch("thumb_name");
  for (const auto& [id, hand] : std::vector<std::pair<std::string, Hand>>{
           {"no_thumb", foldhand::testing::variant_no_thumb()},
           {"thumb_last", foldhand::testing::variant_thumb_last_little_side()}}) {
    const std::string file = foldhand::testing::write_variant(hand, id);
    write(d / (id + ".json"), foldhand::calibrate::calibration_to_json(
                                  foldhand::firmware::testing::make_calibration(hand)));
    const fs::path header = d / (id + ".h");
    const auto r = run_cli("firmware --hand " + file + " --calib " + (d / (id + ".json")).string() +
                           " --out " + header.string());
    ASSERT_EQ(r.status, 0) << id << r.out;
    const std::string h = slurp(header);
    const int thumb = hand.finger_index("thumb");
    if (thumb < 0) {
      EXPECT_NE(h.find("#define HAND_THUMB_FORCE_CONTROL_AVAILABLE 0"), std::string::npos);
      EXPECT_EQ(h.find("HAND_THUMB_FINGER"), std::string::npos);
      EXPECT_EQ(h.find("hand_thumb_pd_step"), std::string::npos);
    } else {
      EXPECT_NE(h.find("#define HAND_THUMB_FORCE_CONTROL_AVAILABLE 1"), std::string::npos);
      EXPECT_NE(h.find("#define HAND_THUMB_FINGER HAND_FINGER_THUMB\n"), std::string::npos);
      EXPECT_NE(h.find("#define HAND_FINGER_THUMB " + std::to_string(thumb)), std::string::npos);
    }
    std::string log;
    EXPECT_EQ(foldhand::firmware::testing::run("cd '" + d.string() + "' && " +
                                                   foldhand::firmware::testing::kArmCc +
                                                   " -x c -c '" + header.string() + "' -o h.o",
                                               &log),
              0)
        << id << log;
    // Without a thumb any fingers make a configuration; with one, it must take part.
    const auto g =
        run_cli("grasp --samples 512 --json --config index,middle --hand " + file, false);
    EXPECT_EQ(g.status, thumb < 0 ? 0 : 2) << id;
    const auto t = run_cli("table1 --samples 512 --json --hand " + file, false);
    ASSERT_EQ(t.status, 0) << id;
    for (const auto& c : Json::parse(t.out)["rows"]) {
      if (!c["applicable"].get<bool>()) continue;
      for (size_t i = 0; i < c["config"].size(); ++i) {
        EXPECT_EQ(hand.fingers[c["config"][i].get<size_t>() - 1].name,
                  c["fingers"][i].get<std::string>());
      }
    }
  }
  fs::remove_all(d);
}

}  // namespace
