// Limits (issue 19 item 5): Ctrl-C ends a long run within a second and leaves no partial output,
// and a large calibration log is read in memory bounded by its data. The oracles are the
// process's own exit (signal or status 130, observed by waitpid), the files left behind, and the
// kernel's peak-RSS count of a child (getrusage): what these bound is the promise itself, the
// machine's speed is not asserted (the one-second bound is far above the latency, 0.5 s at most
// by design, see cli/optimize.cpp).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "calibrate/log_reader.hpp"
#include "model/hand/default_hand.hpp"
#include "tests/support/child_rss.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/variant_hands.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// The CLI with `args`, stdout to `out`, stderr to `err`.
pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  return foldhand::testing::spawn_cli(args, {}, out, err);
}

// SIGINT to `pid`; waits up to `limit` for it to end. Returns the wait status, or -1 if it was
// still running at the limit (it is then killed).
int interrupt(pid_t pid, std::chrono::milliseconds limit, double* latency_s) {
  const auto t0 = Clock::now();
  kill(pid, SIGINT);
  int st = 0;
  while (Clock::now() - t0 < limit) {
    if (waitpid(pid, &st, WNOHANG) == pid) {
      *latency_s = std::chrono::duration<double>(Clock::now() - t0).count();
      return st;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &st, 0);
  return -1;
}

bool ended_by_interrupt(int st) {
  return (WIFSIGNALED(st) && WTERMSIG(st) == SIGINT) || (WIFEXITED(st) && WEXITSTATUS(st) == 130);
}

}  // namespace

// 10^7 samples a finger takes tens of seconds; Ctrl-C after the start ends it at once and leaves
// neither the PLY nor any JSON on stdout (outputs are written whole at the end, atomically).
TEST(Limits, WorkspaceInterruptedWithinASecondLeavesNoOutput) {
  const fs::path dir = foldhand::testing::scratch_dir("limits_ws");
  const pid_t pid = spawn({"workspace", "--state", "compliant", "--samples", "10000000", "--json",
                           "--ply", (dir / "ws.ply").string()},
                          dir / "stdout", dir / "stderr");
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // into the sampling
  double latency = 0;
  const int st = interrupt(pid, std::chrono::milliseconds(1000), &latency);
  ASSERT_NE(st, -1) << "still running 1 s after SIGINT";
  EXPECT_TRUE(ended_by_interrupt(st)) << "wait status " << st;
  EXPECT_EQ(fs::file_size(dir / "stdout"), 0u);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "stdout" || name == "stderr") << "left behind: " << name;
  }
  std::printf("workspace: SIGINT latency %.3f s\n", latency);
  fs::remove_all(dir);
}

// The optimiser stops between evaluations; with 2^20 samples an evaluation takes seconds, so the
// stop must not wait for it (cli/optimize.cpp's watchdog). The journal left is whole JSON lines
// (a torn last line is allowed: --resume drops it, tests/reliability/kill_and_lock_test.cpp).
TEST(Limits, OptimizeInterruptedWithinASecondDuringALongEvaluation) {
  const fs::path dir = foldhand::testing::scratch_dir("limits_opt");
  {
    std::ofstream spec(dir / "spec.yaml");
    spec << "variables:\n"
            "  - {path: \"fingers[index].phalanges[0].length_mm\", min: 35, max: 55}\n"
            "objective:\n"
            "  - {metric: eta, config: [1, 2, 3], palm: folding, weight: 1}\n"
            "  - {metric: mssv, config: [1, 2, 3], palm: folding, weight: 1}\n"
            "algorithm:\n  global: GN_ISRES\n  local: none\n  global_evaluations: 50\n"
            "sampling:\n  samples: 1048576\n  replicates: 1\n";
  }
  const fs::path out = dir / "run";
  const pid_t pid =
      spawn({"optimize", (dir / "spec.yaml").string(), "--out", out.string(), "--threads", "1"},
            dir / "stdout", dir / "stderr");
  ASSERT_GT(pid, 0);
  // Wait for the journal's header: the first evaluation is then under way.
  const auto t0 = Clock::now();
  while (!(fs::exists(out / "journal.jsonl") && fs::file_size(out / "journal.jsonl") > 0) &&
         Clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(out / "journal.jsonl")) << foldhand::testing::slurp(dir / "stderr");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  double latency = 0;
  const int st = interrupt(pid, std::chrono::milliseconds(1000), &latency);
  ASSERT_NE(st, -1) << "still running 1 s after SIGINT";
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 130) << "wait status " << st;
  EXPECT_NE(foldhand::testing::slurp(dir / "stderr").find("--resume"), std::string::npos);
  std::ifstream j(out / "journal.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(j, line));
  EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  EXPECT_FALSE(fs::exists(out / "result.json"));
  std::printf("optimize: SIGINT latency %.3f s\n", latency);
  fs::remove_all(dir);
}

// A 1.5-million-row log (about 30 MB) is read in a child process; its peak RSS above the
// process's size before reading stays under the file's size plus 40 bytes a row (3 columns: 24
// bytes of values and 4 of line number, and slack; the text itself once, no copy of its lines).
// The reader held 2.5 times that before (122 MB for a 20 MB, 1M-row log; 49 MB now).
TEST(Limits, LargeLogReadInMemoryBoundedByItsData) {
  const fs::path dir = foldhand::testing::scratch_dir("limits_log");
  const fs::path log = dir / "big.csv";
  const int rows = 1500000;
  {
    std::FILE* f = std::fopen(log.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("Time (s),Force (N),ADC\n", f);
    for (int i = 0; i < rows; ++i) {
      const double ph = (i % 2000) / 1000.0;
      const double force = (ph < 1 ? ph : 2 - ph) * 20;
      std::fprintf(f, "%.2f,%.4f,%d\n", i * 0.01, force, static_cast<int>(force * 150));
    }
    std::fclose(f);
  }
  const double file_mb = static_cast<double>(fs::file_size(log)) / (1 << 20);
  const auto m = foldhand::testing::measure_in_child([&] {
    return static_cast<double>(foldhand::calibrate::read_table(log.string()).lines.size());
  });
  ASSERT_TRUE(m.ok);
  EXPECT_EQ(m.value, rows);
  const double grown_mb = m.rss_growth_mb;
  const double bound_mb = file_mb + 40.0 * rows / (1 << 20);
  std::printf("log of %.1f MB, %d rows: peak RSS grew %.1f MB (bound %.1f MB)\n", file_mb, rows,
              grown_mb, bound_mb);
  EXPECT_LT(grown_mb, bound_mb);
  fs::remove_all(dir);
}

// The largest hand a file may describe: 8 fingers of 4 phalanges (the default hand's five, each
// given a fourth phalanx, and three more). Every command that sizes itself by the hand must take
// it; the workspace's JSON names all eight fingers with finite volumes, and the hand's hull holds
// each finger's (a hull of a union contains the hull of each part).
TEST(Limits, EightFingersOfFourPhalanges) {
  using namespace foldhand;
  model::Hand h = model::default_hand();
  h.name = "limits: eight fingers of four phalanges";
  const char* src[] = {"ring", "little", "middle"};
  for (int k = 0; k < 3; ++k) {
    model::Finger f = h.fingers[static_cast<size_t>(h.finger_index(src[k]))];
    model::Servo s = h.servos[static_cast<size_t>(h.servo_index(f.servo))];
    f.name = "extra" + std::to_string(k + 1);
    f.mount.position_m.x() -= 0.006 * (k + 1);
    f.mount.position_m.y() -= 0.003 * (k + 1);
    for (auto& ph : f.phalanges) ph.length_m *= 0.85;
    f.servo = f.name + "_servo";
    s.name = f.servo;
    s.channel = static_cast<int>(h.servos.size());
    h.servos.push_back(s);
    model::Sensor n = h.sensors[0];
    f.sensor = f.name + "_tip";
    n.name = f.sensor;
    n.finger = f.name;
    h.sensors.push_back(n);
    h.fingers.push_back(f);
  }
  for (auto& f : h.fingers)
    while (f.phalanges.size() < 4) {
      auto ph = f.phalanges.back();
      ph.length_m *= 0.8;
      f.phalanges.push_back(ph);
    }
  const std::string file = foldhand::testing::write_variant(h, "eight_by_four");
  const auto v = foldhand::testing::run_cli("hand validate " + file);
  ASSERT_EQ(v.status, 0) << v.out;
  const auto w =
      foldhand::testing::run_cli("workspace --hand " + file + " --samples 4096 --json", false);
  ASSERT_EQ(w.status, 0) << w.out;
  const auto j = nlohmann::json::parse(w.out);
  ASSERT_EQ(j["fingers"].size(), 8u);
  const double hand_hull = j["hull_volume_m3"].get<double>();
  EXPECT_TRUE(std::isfinite(hand_hull));
  for (const auto& f : j["fingers"]) {
    const double v_f = f["hull_volume_m3"].get<double>();
    EXPECT_TRUE(std::isfinite(v_f) && v_f >= 0) << f["name"];
    EXPECT_LE(v_f, hand_hull * (1 + 1e-9)) << f["name"];
  }
  EXPECT_EQ(j["fingers"][7]["name"], "extra3");
}

// A long workspace run shows progress on stderr: one line per (finger, replicate) block, counted
// up to the hand's own fingers × replicates (5 × 4 on the built-in hand, 3 × 2 on three fingers).
TEST(Limits, WorkspaceShowsProgressPerSampleBlock) {
  const std::string three = foldhand::testing::write_variant(
      foldhand::testing::variant_three_fingers(), "progress_three_fingers");
  for (const auto& [args, total] :
       {std::pair{std::string("workspace --samples 4096 --replicates 4 --json"), 20},
        std::pair{"workspace --samples 4096 --replicates 2 --json --hand " + three, 6}}) {
    const auto r = foldhand::testing::run_cli(args, true);
    ASSERT_EQ(r.status, 0) << args << "\n" << r.out;
    size_t at = 0;
    for (int k = 1; k <= total; ++k) {
      const std::string line =
          std::to_string(k) + "/" + std::to_string(total) + " sample blocks done";
      const size_t found = r.out.find(line, at);
      ASSERT_NE(found, std::string::npos) << args << ": no '" << line << "' in order\n" << r.out;
      at = found;
    }
    EXPECT_EQ(r.out.find(std::to_string(total + 1) + "/" + std::to_string(total)),
              std::string::npos)
        << r.out;
  }
}
