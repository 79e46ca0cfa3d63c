// Table II in MuJoCo (studies/benchmark/): a good grasp holds under gravity, a one-finger grasp
// drops, the table has the paper's shape on any hand, the JSON is byte-identical for a seed, and
// a bad objects file is refused with the key named. Short protocol (GraspProtocol::quick), one
// repeat, so the area runs in seconds. Independent checks: the object's height in the world
// frame (the lift it went up with, or the table it stayed on), MuJoCo reloading each written
// scene, the paper's published Table II numbers typed here.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "model/hand/default_hand.hpp"
#include "model/hand/hand_yaml.hpp"
#include "model/io/input_error.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/variant_hands.hpp"

namespace {

using namespace foldhand;
namespace bm = foldhand::studies::benchmark;
namespace fs = std::filesystem;
using model::grasp::PalmMode;

model::Hand tripod_hand() {
  return model::load_hand_file(std::string(FOLDHAND_SOURCE_DIR) +
                               "/examples/hands/tripod_thumb.yaml");
}

bm::BenchmarkObject sphere(double d_mm, double m_g) {
  return {"ball", bm::BenchmarkObject::Shape::kSphere, d_mm * 1e-3, 0, m_g * 1e-3, ""};
}

bm::GraspBenchmarkOptions quick(const std::vector<bm::BenchmarkObject>& objects,
                                const std::vector<std::vector<int>>& configs) {
  bm::GraspBenchmarkOptions o;
  o.objects = objects;
  o.configs = configs;
  o.repeats = 1;
  o.protocol = bm::GraspProtocol::quick();
  o.keep_traces = false;
  return o;
}

const bm::BenchmarkCell& cell(const bm::GraspBenchmarkResult& r, PalmMode p) {
  for (const auto& c : r.cells)
    if (c.palm == p) return c;
  throw std::runtime_error("no cell");
}

fs::path temp_dir(const std::string& tag) {
  const fs::path p =
      fs::temp_directory_path() / ("foldhand_benchmark_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

// A 75 mm, 24 g sphere in a four-finger power grasp (thumb, index, middle, ring), palm adducted,
// lifted and then held with gravity only (no shaking), on the built-in hand and on the tripod-
// thumb example: it goes up with the hand (world height = the lift, within 5 mm) and moves less
// than the visible-motion threshold in the hand in every stage; the run's scene file loads in
// MuJoCo with its start keyframe.
TEST(GraspBenchmark, GraspedSphereStaysPutUnderGravity) {
  for (const model::Hand& hand : {model::default_hand(), tripod_hand()}) {
    SCOPED_TRACE(hand.name);
    bm::GraspBenchmarkOptions o = quick({sphere(75, 24)}, {{0, 1, 2, 3}});
    o.protocol.shake_amplitude_rad = 0;  // gravity only: stages 2 and 3 are holds
    o.keep_traces = true;
    const bm::GraspBenchmarkResult r = bm::run_grasp_benchmark(hand, o);
    const bm::BenchmarkCell& u = cell(r, PalmMode::kAdducted);
    ASSERT_TRUE(u.not_applicable.empty()) << u.not_applicable;
    ASSERT_EQ(u.runs.size(), 1u);
    const bm::RunResult& run = u.runs[0];
    EXPECT_NEAR(run.object_rise_stage1_mm, o.protocol.lift_m * 1e3, 5.0);
    for (const auto& s : run.stages) {
      EXPECT_FALSE(s.fell) << s.name << ": " << s.reason;
      EXPECT_LT(s.max_displacement_mm, o.thresholds.visible_mm) << s.name;
      EXPECT_EQ(s.score, 2) << s.name << ": " << s.reason;
    }
    EXPECT_EQ(run.total, 6);
    ASSERT_FALSE(run.trace.empty());
    double worst = 0;
    for (const auto& tp : run.trace) worst = std::max(worst, tp.displacement_mm);
    EXPECT_LT(worst, o.thresholds.visible_mm);

    // The scene file is MuJoCo-loadable and its keyframe puts the object where the run started.
    const fs::path dir = temp_dir("scene");
    fs::create_directories(dir);
    const std::string path = (dir / "scene.xml").string();
    { std::ofstream(path) << run.scene_xml; }
    char err[1000] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    ASSERT_TRUE(m) << err;
    EXPECT_EQ(m->nkey, 1);
    const int obj = mj_name2id(m, mjOBJ_JOINT, "object_free");
    ASSERT_GE(obj, 0);
    EXPECT_NEAR(m->key_qpos[m->jnt_qposadr[obj] + 2], 0.0375 + 5e-4, 1e-9);  // on the table
    mj_deleteModel(m);
    fs::remove_all(dir);
  }
}

// One finger cannot hold a 100 mm, 100 g sphere: the thumb alone closes on it, the hand lifts
// and the object stays on the table (world height within 20 mm of its start): stage 1 scores 0 as
// a drop, and the later stages 0.
TEST(GraspBenchmark, OneFingerGraspDrops) {
  const model::Hand hand = model::default_hand();
  const bm::GraspBenchmarkResult r =
      bm::run_grasp_benchmark(hand, quick({sphere(100, 100)}, {{0}}));
  for (PalmMode p : {PalmMode::kAdducted, PalmMode::kFolding}) {
    const bm::BenchmarkCell& c = cell(r, p);
    ASSERT_TRUE(c.not_applicable.empty());
    const bm::RunResult& run = c.runs.at(0);
    EXPECT_LT(run.object_rise_stage1_mm, 20.0);
    EXPECT_TRUE(run.stages[0].fell) << run.stages[0].reason;
    EXPECT_EQ(run.total, 0);
    EXPECT_EQ(c.mean_score, 0.0);
  }
}

// The score table on any hand: the paper's four columns by finger name, U and F for every object,
// the published numbers beside them (typed here from Table II), and n/a with the reason where the
// hand lacks a finger or a folding palm.
TEST(GraspBenchmark, ScoreTableHasThePapersShapeOnAnyHand) {
  // The default hand, one object: columns, cells, paper numbers (apple row: 0 6 | 6 6 | 6 6 | 6 6).
  bm::BenchmarkObject apple = sphere(75, 24);
  apple.name = "apple";
  bm::GraspBenchmarkOptions o = quick({apple}, {});
  const bm::GraspBenchmarkResult def = bm::run_grasp_benchmark(model::default_hand(), o);
  const std::vector<std::string> labels = {"(1,5)", "(1,2,4)", "(1,2,3,4)", "(1,2,3,4,5)"};
  EXPECT_EQ(def.config_labels, labels);
  ASSERT_EQ(def.cells.size(), 8u);
  const double paper_apple[8] = {0, 6, 6, 6, 6, 6, 6, 6};
  for (size_t k = 0; k < 8; ++k) {
    const auto& c = def.cells[k];
    EXPECT_EQ(c.config_label, labels[k / 2]);
    EXPECT_EQ(c.palm, k % 2 ? PalmMode::kFolding : PalmMode::kAdducted);
    ASSERT_TRUE(c.paper_score.has_value()) << k;
    EXPECT_EQ(*c.paper_score, paper_apple[k]) << k;
    EXPECT_TRUE(c.not_applicable.empty()) << c.not_applicable;
    EXPECT_GE(c.mean_score, 0.0);
    EXPECT_LE(c.mean_score, 6.0);
  }
  const auto table = bm::score_table_json(def);
  ASSERT_EQ(table["rows"].size(), 1u);
  EXPECT_EQ(table["rows"][0]["cells"].size(), 8u);
  EXPECT_EQ(table["columns"].size(), 4u);
  // The paper's "/" (cube, (1,5)) has no published score.
  bm::BenchmarkObject cube{"cube", bm::BenchmarkObject::Shape::kBox, 0.05, 0, 0.014, ""};
  o = quick({cube}, {{0, 4}});
  o.repeats = 1;
  const bm::GraspBenchmarkResult cu = bm::run_grasp_benchmark(model::default_hand(), o);
  EXPECT_FALSE(cu.cells.at(0).paper_score.has_value());

  // Three fingers (thumb, index, middle): every paper column needs a ring or little finger.
  const model::Hand three = foldhand::testing::variant_three_fingers();
  const bm::GraspBenchmarkResult t3 = bm::run_grasp_benchmark(three, quick({apple}, {}));
  ASSERT_EQ(t3.cells.size(), 8u);
  for (const auto& c : t3.cells) {
    EXPECT_NE(c.not_applicable.find("no finger named"), std::string::npos) << c.config_label;
    EXPECT_TRUE(c.runs.empty());
  }
  EXPECT_NE(bm::benchmark_markdown(t3).find("n/a"), std::string::npos);
  // ... but its own configuration runs, U and F.
  const bm::GraspBenchmarkResult t3own =
      bm::run_grasp_benchmark(three, quick({apple}, {{0, 1, 2}}));
  ASSERT_EQ(t3own.cells.size(), 2u);
  for (const auto& c : t3own.cells) {
    EXPECT_TRUE(c.not_applicable.empty()) << c.not_applicable;
    EXPECT_EQ(c.runs.size(), 1u);
  }
  EXPECT_EQ(t3own.config_labels, std::vector<std::string>{"(1,2,3)"});

  // A fixed palm: U runs, F is n/a with the palm's reason.
  const model::Hand fixed = foldhand::testing::variant_fixed_palm();
  const bm::GraspBenchmarkResult fp = bm::run_grasp_benchmark(fixed, quick({apple}, {{0, 1, 2}}));
  ASSERT_EQ(fp.cells.size(), 2u);
  EXPECT_TRUE(cell(fp, PalmMode::kAdducted).not_applicable.empty());
  EXPECT_EQ(cell(fp, PalmMode::kAdducted).runs.size(), 1u);
  EXPECT_NE(cell(fp, PalmMode::kFolding).not_applicable.find("does not fold"), std::string::npos);
}

// The same seed gives byte-identical JSON (MuJoCo single-threaded is deterministic); another seed
// perturbs the start poses, so the JSON differs.
TEST(GraspBenchmark, JsonIsByteIdenticalForAFixedSeed) {
  const model::Hand hand = tripod_hand();
  bm::GraspBenchmarkOptions o = quick({sphere(75, 24)}, {{0, 1, 3}});
  o.repeats = 2;
  o.seed = 7;
  // The cells only: the seed itself is recorded at the top of the JSON.
  auto cells = [&] {
    return bm::benchmark_json(bm::run_grasp_benchmark(hand, o))["cells"].dump(2);
  };
  const std::string a = cells(), b = cells();
  EXPECT_EQ(a, b);
  o.seed = 8;
  EXPECT_NE(a, cells());
}

// Each object and configuration is a task stepping its own data of the object's shared model
// (fork_sim): the cells are the same on one thread as on three, whichever thread ran what.
TEST(GraspBenchmark, CellsDoNotDependOnTheThreadCount) {
  const model::Hand hand = tripod_hand();
  bm::GraspBenchmarkOptions o = quick({sphere(75, 24), sphere(65, 11)}, {{0, 1, 3}, {0, 1}});
  auto cells = [&](int threads) {
    o.threads = threads;
    return bm::benchmark_json(bm::run_grasp_benchmark(hand, o))["cells"].dump(2);
  };
  const std::string one = cells(1);
  EXPECT_EQ(one, cells(3));
  EXPECT_NE(one.find("\"runs\""), std::string::npos);
}

// A bad objects file: exit 2, the file, line and key named, nothing written; the reader refuses
// unknown and missing keys, bad shapes and a length on a sphere.
TEST(GraspBenchmark, BadObjectsFileIsRefusedWithTheKeyNamed) {
  const fs::path dir = temp_dir("objects");
  fs::create_directories(dir);
  const std::string file = (dir / "objects.yaml").string();
  {
    std::ofstream f(file);
    f << "objects:\n  - {name: cube, shape: box, size_mm: 50, mass_g: 14}\n"
         "  - name: ball\n    shape: sphere\n    size_mm: -5\n    mass_g: 10\n";
  }
  const fs::path out = dir / "out";
  const auto r = foldhand::testing::run_cli("benchmark grasp --objects '" + file + "' --out '" +
                                            out.string() + "' --quick --repeats 1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("foldhand: error: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(file + ":5: 'objects[1].size_mm'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));

  auto refused_key = [&](const std::string& text) {
    try {
      bm::parse_objects_yaml(text, "o.yaml");
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("<accepted>");
  };
  EXPECT_EQ(
      refused_key("objects:\n  - {name: a, shape: box, size_mm: 5, mass_g: 1, colour: red}\n"),
      "objects[0].colour");
  EXPECT_EQ(refused_key("objects:\n  - {name: a, shape: box, size_mm: 5}\n"), "objects[0].mass_g");
  EXPECT_EQ(refused_key("objects:\n  - {name: a, shape: cone, size_mm: 5, mass_g: 1}\n"),
            "objects[0].shape");
  EXPECT_EQ(
      refused_key("objects:\n  - {name: a, shape: sphere, size_mm: 5, length_mm: 9, mass_g: 1}\n"),
      "objects[0].length_mm");
  EXPECT_EQ(refused_key("objects:\n  - {name: a, shape: cylinder, size_mm: 5, mass_g: 1}\n"),
            "objects[0].length_mm");
  EXPECT_EQ(refused_key("things: []\n"), "things");
  EXPECT_EQ(refused_key("objects:\n  - {name: a, shape: box, size_mm: 5, mass_g: 1}\n"
                        "  - {name: a, shape: box, size_mm: 5, mass_g: 1}\n"),
            "objects[1].name");
  // The shipped example reads as the built-in objects.
  const auto shipped = bm::read_objects_file(std::string(FOLDHAND_SOURCE_DIR) +
                                             "/examples/objects/paper_objects.yaml");
  const auto paper = bm::paper_objects();
  ASSERT_EQ(shipped.size(), paper.size());
  for (size_t k = 0; k < paper.size(); ++k) {
    EXPECT_EQ(shipped[k].name, paper[k].name);
    EXPECT_EQ(shipped[k].shape, paper[k].shape);
    EXPECT_NEAR(shipped[k].size_m, paper[k].size_m, 1e-12);
    EXPECT_NEAR(shipped[k].length_m, paper[k].length_m, 1e-12);
    EXPECT_NEAR(shipped[k].mass_kg, paper[k].mass_kg, 1e-12);
  }
  fs::remove_all(dir);
}

// The CLI writes the tables, the per-stage JSON, a plot, a trace and a scene per run.
TEST(GraspBenchmark, CliWritesTablesPlotsAndScenes) {
  const fs::path dir = temp_dir("cli");
  const fs::path objs = temp_dir("cli_objects");
  fs::create_directories(objs);
  {
    std::ofstream(objs / "o.yaml")
        << "objects:\n  - {name: ball, shape: sphere, size_mm: 75, mass_g: 24}\n";
  }
  const auto r = foldhand::testing::run_cli(
      "benchmark grasp --hand '" + std::string(FOLDHAND_SOURCE_DIR) +
      "/examples/hands/tripod_thumb.yaml' --objects '" + (objs / "o.yaml").string() +
      "' --configs 1,2,4 --repeats 1 " + "--quick --seed 3 --out '" + dir.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f :
       {"table2.md", "table2.json", "benchmark.json", "timing.md", "plots/ball_1-2-4_U_r1.png",
        "plots/ball_1-2-4_F_r1.png", "scenes/ball_1-2-4_U_r1.xml", "traces/ball_1-2-4_F_r1.dat"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const std::string json = foldhand::testing::slurp(dir / "benchmark.json");
  EXPECT_NE(json.find("\"seed\": 3"), std::string::npos);
  EXPECT_NE(json.find("\"hand_sha256\""), std::string::npos);
  fs::remove_all(dir);
  fs::remove_all(objs);
}

}  // namespace
