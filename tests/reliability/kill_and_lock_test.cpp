// The promises under failure (issue 19 items 3–4): a long run killed with SIGKILL at any moment
// leaves no truncated or invalid output file, the run resumed after a chain of kills ends with
// the same bytes as an uninterrupted run, and two runs never write into one folder at once.
//
// Kill moments are drawn from a seeded generator (the seed is in each test), uniform over the
// uninterrupted run's wall time, so every phase of the run is hit and a failure is repeatable.
// Outputs that carry a measured duration (a sweep point's `seconds`, the optimiser's journal and
// result timings) are compared with those fields removed: they differ between any two runs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <thread>

#include "model/hand/hand_yaml.hpp"
#include "model/io/output_lock.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/variant_hands.hpp"

namespace fs = std::filesystem;
using foldhand::testing::run_cli;
using foldhand::testing::slurp;
using Json = nlohmann::json;

namespace {

fs::path scratch(const std::string& tag) {
  return foldhand::testing::scratch_dir("rel_" + tag);
}

using foldhand::testing::spawn_cli;
// The CLI with `args` in folder `cwd` (when given), output discarded.
pid_t spawn(const std::vector<std::string>& args, const fs::path& cwd = {}) {
  return spawn_cli(args, cwd);
}

int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

double run_timed(const std::vector<std::string>& args, int* status, const fs::path& cwd = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  *status = wait_exit(spawn(args, cwd));
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool parses_as_json(const std::string& text) {
  return Json::accept(text);
}

bool parses_as_yaml(const std::string& text) {
  try {
    const YAML::Node n = YAML::Load(text);
    return n.IsDefined();
  } catch (const std::exception&) {
    return false;
  }
}

// Every output file is whole: JSON and YAML parse, a PNG ends with its IEND chunk, CSV and
// Markdown end with a newline. A JSON-lines journal may end in a torn line (its reader
// recovers it, which the resumed run then shows), every line before it must parse.
void expect_every_file_whole(const fs::path& dir, const std::string& when) {
  if (!fs::exists(dir)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string p = e.path().string(), ext = e.path().extension().string();
    const std::string text = slurp(e.path());
    if (e.path().filename().string().find(".tmp") != std::string::npos) continue;  // staging
    if (ext == ".json") {
      EXPECT_TRUE(parses_as_json(text)) << when << ": " << p;
    } else if (ext == ".yaml") {
      EXPECT_TRUE(parses_as_yaml(text)) << when << ": " << p;
    } else if (ext == ".png") {
      ASSERT_GE(text.size(), 20u) << when << ": " << p;
      EXPECT_EQ(text.substr(1, 3), "PNG") << when << ": " << p;
      EXPECT_EQ(text.substr(text.size() - 8, 4), "IEND") << when << ": " << p;
    } else if (ext == ".csv" || ext == ".md") {
      EXPECT_TRUE(!text.empty() && text.back() == '\n') << when << ": " << p;
    } else if (ext == ".jsonl") {
      size_t start = 0;
      while (true) {
        const size_t nl = text.find('\n', start);
        if (nl == std::string::npos) break;  // the torn tail, if any
        EXPECT_TRUE(parses_as_json(text.substr(start, nl - start))) << when << ": " << p;
        start = nl + 1;
      }
    }
  }
}

// A file's content for comparison: JSON without the measured-duration keys, else the bytes.
std::string comparable(const fs::path& p) {
  const std::string text = slurp(p);
  const auto strip = [](Json& j, auto&& self) -> void {
    if (j.is_object()) {
      for (const char* k : {"seconds", "wall_s", "compute_seconds", "replayed_from_journal"})
        j.erase(k);
      for (auto& [k, v] : j.items()) self(v, self);
    } else if (j.is_array()) {
      for (auto& v : j) self(v, self);
    }
  };
  const std::string ext = p.extension().string();
  if (ext == ".json") {
    Json j = Json::parse(text);
    strip(j, strip);
    return j.dump();
  }
  if (ext == ".jsonl") {
    std::string out;
    size_t start = 0, nl;
    while ((nl = text.find('\n', start)) != std::string::npos) {
      Json j = Json::parse(text.substr(start, nl - start));
      strip(j, strip);
      out += j.dump() + "\n";
      start = nl + 1;
    }
    return out;
  }
  if (ext == ".md" || ext == ".html") {
    // Reports state this run's durations (the optimiser's wall time, a sweep's compute time)
    // and how many evaluations the optimiser replayed from its journal: facts of the run,
    // masked here; everything else must match.
    static const std::regex run_facts(R"(\(\d+ from the journal\)|\b[0-9]+(\.[0-9]+)? s\b)");
    return std::regex_replace(text, run_facts, "#");
  }
  return text;
}

// Relative path → comparable content of every file of a finished run (the study cache and the
// optimiser's progress log are bookkeeping, not results, and are left out).
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel.rfind("cache/", 0) == 0) continue;
    m[rel] = comparable(e.path());
  }
  return m;
}

// Runs `args` (with `--out out`, in folder base/ref) once as the reference. Then `kills` times:
// a fresh run in base/kill is killed at a seeded moment uniform over 70 % of the reference's wall
// time, every file it left must be whole, and the run started again (with `resume_args`) must
// finish with outputs equal to the reference. Both runs see the same relative --out, so paths the
// outputs record agree.
void kill_and_resume(const std::string& tag, const std::vector<std::string>& args,
                     const std::vector<std::string>& resume_args, const fs::path& base,
                     uint64_t seed, int kills = 20) {
  auto with_out = [&](bool resume) {
    std::vector<std::string> a = args;
    a.push_back("--out");
    a.push_back("out");
    if (resume) a.insert(a.end(), resume_args.begin(), resume_args.end());
    return a;
  };
  const fs::path ref = base / "ref", run = base / "kill";
  fs::create_directories(ref);
  int status = -1;
  const double t = run_timed(with_out(false), &status, ref);
  ASSERT_EQ(status, 0) << tag << ": the uninterrupted run failed";
  const auto want = outputs(ref / "out");
  std::mt19937_64 rng(seed);
  // Over the first 70 % of the reference's time: a run slowed by the reference's own cold start
  // or a busy machine still ends after most kills.
  std::uniform_real_distribution<double> when(0.0, 0.7 * t);
  int landed = 0;
  for (int k = 0; k < kills; ++k) {
    fs::remove_all(run);
    fs::create_directories(run);
    const pid_t pid = spawn(with_out(false), run);
    const double delay = when(rng);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    kill(pid, SIGKILL);
    if (wait_exit(pid) != 0) ++landed;  // killed, not finished before the signal
    const std::string at =
        tag + ", kill " + std::to_string(k + 1) + " at " + std::to_string(delay) + " s";
    expect_every_file_whole(run / "out", at);
    expect_every_file_whole(run / "out.partial", at);
    run_timed(with_out(true), &status, run);
    ASSERT_EQ(status, 0) << at << ": the resumed run failed";
    const auto got = outputs(run / "out");
    EXPECT_EQ(got.size(), want.size()) << at;
    for (const auto& [rel, content] : want) {
      ASSERT_TRUE(got.count(rel)) << at << ": the resumed run lacks " << rel;
      EXPECT_TRUE(got.at(rel) == content) << at << ": " << rel << " differs from the reference";
    }
    EXPECT_FALSE(fs::exists(run / "out.partial")) << at;
  }
  // Kills must land inside the run, or the test shows nothing.
  EXPECT_GE(landed, kills / 4) << tag;
}

const char* kSweep =
    "design: grid\n"
    "parameters:\n"
    "  - {path: \"fingers[index].phalanges[0].length_mm\", min: 38, max: 50, steps: 6}\n"
    "metrics:\n"
    "  - {metric: eta, config: [thumb, index, middle], palm: adducted}\n"
    "  - {metric: mssv, config: [thumb, index, middle], palm: adducted}\n"
    "samples: 8192\nseed: 3\n";

TEST(KillAndResume, StudySweep) {
  const fs::path d = scratch("sweep");
  std::ofstream(d / "sweep.yaml") << kSweep;
  kill_and_resume("study sweep", {"study", "sweep", (d / "sweep.yaml").string(), "--threads", "1"},
                  {}, d, 19);
  fs::remove_all(d);
}

TEST(KillAndResume, StudyPaper) {
  const fs::path d = scratch("study");
  // Thumb, index and middle with the thumb along the fingers (examples/hands/
  // thumb_along_fingers.yaml): every section runs and the in-hand one refuses at once (no tripod),
  // so the seeded kills spread over all the sections. With the built-in opposing thumb the
  // in-hand step takes 4 of the run's 5 s: most kills landed in it and every resumed run repeated
  // it (20 kills: 195 s).
  foldhand::model::Hand h = foldhand::testing::variant_three_fingers();
  h.fingers[0].mount = foldhand::model::load_hand_file(std::string(FOLDHAND_SOURCE_DIR) +
                                                       "/examples/hands/thumb_along_fingers.yaml")
                           .fingers[0]
                           .mount;
  const std::string hand = foldhand::testing::write_variant(h, "rel_study");
  // The study writes DIR.partial and swaps it in: both must be whole after every kill.
  kill_and_resume(
      "study paper",
      {"study", "paper", "--quick", "--samples", "2048", "--grasp-samples", "4096", "--hand", hand},
      {}, d, 23);
  fs::remove_all(d);
}

TEST(KillAndResume, Optimize) {
  const fs::path d = scratch("opt");
  std::ofstream(d / "spec.yaml")
      << "variables:\n"
         "  - {path: \"fingers[index].phalanges[0].length_mm\", min: 35, max: 55}\n"
         "  - {path: \"fingers[index].phalanges[1].length_mm\", min: 30, max: 50}\n"
         "objective:\n"
         "  - {metric: eta, config: [thumb, index, middle], palm: adducted, weight: 1}\n"
         "constraints: {spring_stress: fingers}\n"
         "algorithm: {global: GN_ISRES, local: LN_COBYLA, global_evaluations: 6, "
         "local_evaluations: 3, seed: 1}\n"
         "sampling: {samples: 4096, seed: 1, replicates: 2}\n";
  kill_and_resume("optimize", {"optimize", (d / "spec.yaml").string(), "--threads", "1"},
                  {"--resume"}, d, 29);
  fs::remove_all(d);
}

TEST(KillAndResume, CalibrateFitReport) {
  const fs::path d = scratch("calib");
  ASSERT_EQ(run_cli("calibrate generate --out " + (d / "logs").string()).status, 0);
  std::vector<std::string> logs;
  for (const auto& e : fs::directory_iterator(d / "logs"))
    if (e.path().extension() == ".csv" || e.path().extension() == ".tsv")
      logs.push_back(e.path().string());
  ASSERT_FALSE(logs.empty());
  std::sort(logs.begin(), logs.end());
  // One single-file log per run is enough: the fit and its report are one computation, so the
  // promise is "whole files after any kill, the same bytes when run again".
  const std::string one = logs.front();
  std::vector<std::string> args = {"calibrate", "fit", one, "--report", (d / "rep").string()};
  int status = -1;
  std::vector<std::string> ref = args;
  ref[4] = (d / "ref_rep").string();
  ref.push_back("--out");
  ref.push_back((d / "ref.json").string());
  const double t = run_timed(ref, &status);
  if (status != 0) GTEST_FAIL() << "calibrate fit on " << one << " failed";
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> when(0.0, t);
  args.push_back("--out");
  args.push_back((d / "calib.json").string());
  for (int k = 0; k < 20; ++k) {
    const pid_t pid = spawn(args);
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    kill(pid, SIGKILL);
    wait_exit(pid);
    expect_every_file_whole(d / "rep", "calibrate fit after kill " + std::to_string(k + 1));
    if (fs::exists(d / "calib.json")) {
      EXPECT_TRUE(parses_as_json(slurp(d / "calib.json")));
    }
  }
  ASSERT_EQ(run_timed(args, &status) >= 0, true);
  ASSERT_EQ(status, 0);
  EXPECT_EQ(comparable(d / "calib.json"), comparable(d / "ref.json"));
  const auto a = outputs(d / "ref_rep"), b = outputs(d / "rep");
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [rel, content] : a) {
    ASSERT_TRUE(b.count(rel)) << rel;
    if (rel.find(".md") == std::string::npos) {  // the report names its own folder's files
      EXPECT_TRUE(b.at(rel) == content) << rel;
    }
  }
  fs::remove_all(d);
}

// A run killed between write_file_atomic's temporary and its rename leaves `.NAME.tmpXXXXXX`
// behind (the kill tests met it about once in four runs: the resumed folder had one file too
// many). The next run that takes the folder removes exactly those, in DIR and DIR.partial, and
// nothing else; a sweep run into such a folder ends with the same files as a clean one.
TEST(OutputLock, TakingAFolderRemovesAKilledWritersStagingFiles) {
  const fs::path d = scratch("staging");
  const std::vector<fs::path> stale = {d / "out" / ".results.csv.tmpAb12Cd",
                                       d / "out" / "points" / ".3.json.tmpZZ99zz",
                                       d / "out.partial" / "cache" / ".report.md.tmp123456"};
  const std::vector<fs::path> kept = {d / "out" / ".keep", d / "out" / "a.tmp",
                                      d / "out" / "results.csv", d / "out" / ".x.tmpABC",
                                      d / "out" / ".y.tmpAB-123"};
  for (const auto& p : stale) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << "torn";
  }
  for (const auto& p : kept) std::ofstream(p) << "mine";
  { const foldhand::io::OutputLock lock((d / "out").string() + "/"); }
  for (const auto& p : stale) EXPECT_FALSE(fs::exists(p)) << p;
  for (const auto& p : kept) EXPECT_TRUE(fs::exists(p)) << p;

  std::ofstream(d / "sweep.yaml") << kSweep;
  const std::vector<std::string> a = {
      "study", "sweep", (d / "sweep.yaml").string(), "--out", "out", "--threads", "1"};
  fs::create_directories(d / "dirty" / "out" / "points");
  std::ofstream(d / "dirty" / "out" / "points" / ".2.json.tmpq1w2e3") << "{\"ind";
  fs::create_directories(d / "clean");
  int status = -1;
  run_timed(a, &status, d / "dirty");
  ASSERT_EQ(status, 0);
  run_timed(a, &status, d / "clean");
  ASSERT_EQ(status, 0);
  EXPECT_EQ(outputs(d / "dirty" / "out"), outputs(d / "clean" / "out"));
  fs::remove_all(d);
}

// Two runs into one folder: while one holds it, every writer command is refused at once with
// exit 2 and the lock named; released (the holder gone), the next run proceeds.
TEST(OutputLock, ASecondRunIntoTheSameFolderIsRefused) {
  const fs::path d = scratch("lock");
  std::ofstream(d / "sweep.yaml") << kSweep;
  {
    const foldhand::io::OutputLock held((d / "out").string());
    for (const std::string& cmd :
         {"study sweep " + (d / "sweep.yaml").string() + " --out " + (d / "out").string(),
          "study paper --quick --out " + (d / "out").string(),
          "optimize " + std::string(FOLDHAND_SOURCE_DIR) +
              "/examples/optimize/fingers_123.yaml --out " + (d / "out").string()}) {
      const auto r = run_cli(cmd);
      EXPECT_EQ(r.status, 2) << cmd << "\n" << r.out;
      EXPECT_NE(r.out.find("another foldhand run is writing into this folder"), std::string::npos)
          << r.out;
      EXPECT_NE(r.out.find("pid " + std::to_string(getpid())), std::string::npos) << r.out;
    }
    EXPECT_FALSE(fs::exists(d / "out" / "points")) << "a refused run wrote";
  }
  // Two shards started together into one folder: one runs, the other is refused or waits its
  // turn; either way the folder ends with one sweep's points, equal to a run alone.
  const std::vector<std::string> a = {
      "study", "sweep", (d / "sweep.yaml").string(), "--out", "out", "--threads", "1"};
  fs::create_directories(d / "both");
  fs::create_directories(d / "alone");
  const pid_t p1 = spawn(a, d / "both"), p2 = spawn(a, d / "both");
  const int s1 = wait_exit(p1), s2 = wait_exit(p2);
  EXPECT_TRUE(s1 == 0 || s2 == 0) << s1 << " " << s2;
  EXPECT_TRUE((s1 == 0 || s1 == 2) && (s2 == 0 || s2 == 2)) << s1 << " " << s2;
  int status = -1;
  run_timed(a, &status, d / "alone");
  ASSERT_EQ(status, 0);
  EXPECT_EQ(outputs(d / "both" / "out"), outputs(d / "alone" / "out"));
  fs::remove_all(d);
}

}  // namespace
