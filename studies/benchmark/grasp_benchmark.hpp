#pragma once
// Table II of the paper as a simulated benchmark (Sec. IV.A after Jamone et al.): the hand's MJCF
// (model/export/export_hand.hpp) in a MuJoCo world with gravity, a table and the object as a free
// body; the configuration's fingers close through their tendon servos, the hand lifts the object,
// shakes it about x, then about y. Each stage scores 2 (held without visible motion), 1 (held but
// visibly moved: our middle case) or 0 (dropped or shaken violently), thresholds below; a cell is
// the mean of `repeats` runs from seeded, perturbed start poses. Shared by `foldhand benchmark
// grasp` (cli/benchmark.cpp) and, through run_grasp_benchmark, by `study paper`.
//
// What is simulated (README of this folder): the palm faces down; the object rests on a table
// that only the object touches (the fingers pass through it, as if the experimenter placed the
// object between the open fingers); the hand is carried by a kinematic arm (prescribed slide and
// hinge motion about the hand's base origin, the wrist). U: the palm servo holds the adducted
// palm. F: the palm servo releases to `palm_release_fraction` of its travel while the fingers
// close, the frames following it through the export's quartic joint equalities.
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/grasp/grasp_configuration.hpp"
#include "model/hand/hand.hpp"

namespace foldhand::studies::benchmark {

struct BenchmarkObject {
  enum class Shape { kBox, kSphere, kCylinder };
  std::string name;
  Shape shape = Shape::kSphere;
  double size_m = 0;    // box edge; sphere and cylinder diameter
  double length_m = 0;  // cylinder only (it lies on the table, its axis along the hand's x)
  double mass_kg = 0;
  std::string note;  // where the numbers come from ([E] estimates say why)
};
const char* shape_name(BenchmarkObject::Shape s);

// The paper's four objects (Fig. 6, Table II): cube 50 mm 14 g, apple ⌀75 mm 24 g, sphere
// ⌀100 mm 100 g, bottle 160 mm 243 g (its diameter an estimate).
std::vector<BenchmarkObject> paper_objects();

// Reads an objects file (YAML; examples/objects/paper_objects.yaml):
//   objects:
//     - {name: cube, shape: box, size_mm: 50, mass_g: 14}
//     - {name: bottle, shape: cylinder, size_mm: 65, length_mm: 160, mass_g: 243}
// Unknown, missing, repeated or out-of-range keys throw InputError naming file, line and key.
std::vector<BenchmarkObject> read_objects_file(const std::string& path);
std::vector<BenchmarkObject> parse_objects_yaml(const std::string& text, const std::string& file);

// The protocol's timing and motion. Defaults: the full protocol (each stage ≥ 2 s, Sec. IV.A);
// quick(): a short one for tests and smoke runs (1 s windows; not the paper's 2 s).
struct GraspProtocol {
  double timestep_s = 0.001;
  double close_s = 1.0;   // the fingers' servos ramp from open to closed
  double settle_s = 0.5;  // then hold before lifting
  double lift_m = 0.10;   // stage 1: lift ...
  double lift_s = 1.0;
  double hold_s = 2.0;  // ... and hold
  // [E] Stages 2 and 3 ("throwing the object around the x-axis / y-axis"; the paper gives no
  // profile): the wrist turns sinusoidally by ±shake_amplitude about the world axis through the
  // hand's base origin at shake_frequency for shake_s, amplitude ramped in and out over a quarter
  // second, then rests. ±30° at 2 Hz is a brisk human wrist shake: peak angular acceleration
  // (2π·2)²·0.52 = 83 rad/s², ≈ 0.85 g tangential at the object ≈ 0.1 m from the wrist.
  double shake_amplitude_rad = 30 * M_PI / 180;
  double shake_frequency_hz = 2.0;
  double shake_s = 2.0;
  double rest_s = 0.5;
  double trace_interval_s = 0.01;  // the plotted trace's sampling
  // [E] The object's contacts: MuJoCo solref time constant (damping ratio 1) and solimp
  // 0.95 0.99 0.001. MuJoCo's default (0.02 s, solimp 0.9 0.95) lets a squeezed object sink
  // ≈ 3 mm into 20 N pads and creep out of a static grasp at ≈ 2–5 mm/s, which no real rigid
  // object in a silicone-padded hand does; 4 ms (four timesteps, MuJoCo's stability floor is
  // two) keeps the sinking under 1 mm. The scores depend on it (README here: the comparison).
  double contact_timeconst_s = 0.004;
  static GraspProtocol quick();
};

// [E] Scoring thresholds (the paper: "held ≥ 2 s without visible motion" 2 points, "falls or
// undergoes violent shaking" 0). The object's pose is measured in the hand's base frame against
// its pose at the stage's start. Visible motion: the centre moves > visible_mm or the object turns
// > visible_deg (what an observer at arm's length sees on a 50–160 mm object). Violent: > violent_
// mm or > violent_deg while still held. Fall: no contact with the hand for > contact_lost_s, or
// the centre > fall_mm from its place in the grasp at the lift, or the object back on the table.
struct ScoreThresholds {
  double visible_mm = 5, visible_deg = 10;
  double violent_mm = 15, violent_deg = 30;
  double fall_mm = 30;
  double contact_lost_s = 0.25;
};

struct GraspBenchmarkOptions {
  std::vector<BenchmarkObject> objects = paper_objects();
  // 0-based finger indices; empty: the paper's Table II set by finger name, (thumb, little),
  // (thumb, index, ring), (thumb, index, middle, ring), all five; rows the hand lacks are n/a.
  std::vector<std::vector<int>> configs;
  int repeats = 3;
  uint64_t seed = 1;
  GraspProtocol protocol;
  ScoreThresholds thresholds;
  // [E] F: the palm servo's release as a fraction of its travel, reached while the fingers close.
  double palm_release_fraction = 0.5;
  // Start-pose perturbation per repeat (uniform, seeded): the hand's placement over the object
  // ±perturb_mm in the palm plane, the object's yaw ±perturb_yaw_deg.
  double perturb_mm = 3;
  double perturb_yaw_deg = 10;
  bool keep_traces = true;  // the displacement traces (plots) and scene files of every run
  // Objects run side by side, one thread each (0: all cores). Each has its own MuJoCo model and
  // data and runs its cells in the same order, so the results do not depend on it.
  int threads = 0;
  std::function<void(const std::string&)> progress;  // called before each cell
};

struct StageResult {
  std::string name;  // "grasp", "shake x", "shake y"
  int score = 0;
  double max_displacement_mm = 0, max_rotation_deg = 0;
  bool fell = false;
  std::string reason;
};

struct TracePoint {
  double t_s, displacement_mm, rotation_deg;
};

struct RunResult {
  int repeat = 0;
  double offset_x_mm = 0, offset_y_mm = 0, yaw_deg = 0;  // the perturbation
  double object_center_hand_mm[3] = {0, 0, 0};           // the object's start in the hand frame
  std::vector<StageResult> stages;
  // The object's height above its start on the table (world z) at the end of stage 1 (or when
  // it was dropped): the lift (GraspProtocol::lift_m) when it went up with the hand.
  double object_rise_stage1_mm = 0;
  int total = 0;
  bool diverged = false;
  std::vector<TracePoint> trace;  // displacement from the pose at the lift
  std::array<double, 3> stage_start_s{};
  std::string scene_xml;  // the MuJoCo scene of this run, its start pose as keyframe "start"
};

struct BenchmarkCell {
  std::string object;
  std::string config_label;  // "(1,2,4)" on the paper's numbering, or the hand's names
  std::vector<int> fingers;
  model::grasp::PalmMode palm = model::grasp::PalmMode::kAdducted;
  std::string not_applicable;  // "" when simulated
  std::vector<RunResult> runs;
  double mean_score = 0;
  std::optional<double> paper_score;  // Table II; absent where the paper has "/" or no row
  double wall_s = 0;                  // not in the JSON (it would break byte-identity)
};

struct GraspBenchmarkResult {
  std::string hand_name;
  std::vector<BenchmarkObject> objects;
  std::vector<std::string> config_labels;  // column order
  std::vector<std::vector<std::string>> config_names;
  std::vector<BenchmarkCell> cells;  // object-major, then config, then U, F
  GraspBenchmarkOptions options;
  double wall_s = 0;
};

GraspBenchmarkResult run_grasp_benchmark(const model::Hand& hand,
                                         const GraspBenchmarkOptions& options = {});

// The whole result without wall times (byte-identical for a fixed seed), the score table only,
// and the markdown table U/F beside the paper's Table II with the protocol and thresholds.
nlohmann::ordered_json benchmark_json(const GraspBenchmarkResult& r);
nlohmann::ordered_json score_table_json(const GraspBenchmarkResult& r);
std::string benchmark_markdown(const GraspBenchmarkResult& r);
std::string timing_markdown(const GraspBenchmarkResult& r);

// Writes into `dir` (created): table2.md, table2.json, benchmark.json (per stage, every run),
// timing.md, scenes/<run>.xml, traces/<run>.dat and plots/<run>.png (gnuplot), all atomically.
// `provenance` keys (version, hand file, sha256) go first into the JSON files.
void write_benchmark(const GraspBenchmarkResult& r, const std::string& dir,
                     const nlohmann::ordered_json& provenance);

}  // namespace foldhand::studies::benchmark
