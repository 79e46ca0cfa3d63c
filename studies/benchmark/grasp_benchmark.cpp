// Table II in MuJoCo: scene, protocol and scoring (see grasp_benchmark.hpp and README.md here).
#include "studies/benchmark/grasp_benchmark.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "model/export/export_hand.hpp"
#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"
#include "model/palm/palm_folds.hpp"
#include "model/util/angle.hpp"
#include "model/util/parallel_for.hpp"
#include "studies/benchmark/benchmark_scene.hpp"
#include "studies/benchmark/mujoco_sim.hpp"

namespace foldhand::studies::benchmark {
namespace {

using Clock = std::chrono::steady_clock;

// Quintic smoothstep: position, velocity and acceleration continuous at both ends, so the
// prescribed arm motion starts and stops without an impulse.
double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6 * x - 15) + 10);
}

// Counter-based uniform numbers in [−1, 1] (splitmix64): the same seed gives the same start poses
// on every platform, independent of the standard library's distributions.
uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
double symmetric_unit(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  const uint64_t h = splitmix(splitmix(splitmix(splitmix(seed) ^ a) ^ b) ^ c);
  return 2.0 * static_cast<double>(h >> 11) * 0x1.0p-53 - 1.0;
}

struct Timeline {
  double lift0, stage_start[3], stage_end[3], end;
};
Timeline timeline(const GraspProtocol& p) {
  Timeline t;
  t.lift0 = p.close_s + p.settle_s;
  t.stage_start[0] = t.lift0;
  t.stage_end[0] = t.lift0 + p.lift_s + p.hold_s;
  for (int k = 1; k < 3; ++k) {
    t.stage_start[k] = t.stage_end[k - 1];
    t.stage_end[k] = t.stage_start[k] + p.shake_s + p.rest_s;
  }
  t.end = t.stage_end[2];
  return t;
}

// The wrist's prescribed motion at time t: arm [x, y, z, rx, ry] about its start.
std::array<double, 5> arm_motion(const GraspProtocol& p, const Timeline& tl, double t) {
  std::array<double, 5> a{0, 0, 0, 0, 0};
  a[2] = p.lift_m * smooth((t - tl.lift0) / p.lift_s);
  const double ramp = std::min(0.25, p.shake_s / 4);
  for (int k = 1; k < 3; ++k) {
    const double tau = t - tl.stage_start[k];
    if (tau <= 0 || tau >= p.shake_s) continue;
    const double env = smooth(tau / ramp) * smooth((p.shake_s - tau) / ramp);
    a[2 + k] = p.shake_amplitude_rad * std::sin(2 * M_PI * p.shake_frequency_hz * tau) * env;
  }
  return a;
}

const char* kStageNames[3] = {"grasp", "shake x", "shake y"};

// Where the object goes between the fingers: in the palm plane, the centroid of the
// configuration's pads with every flexion joint at mid-range (the middle of the cage they
// close); along the palm normal, as close to the palm as the open hand lets it (the hand is
// lowered onto the object until nothing of it penetrates the object, then 1 mm more clearance).
// Leaves the scene at the start pose; the object's pose and the arm's start in the world.
struct StartPose {
  Eigen::Vector3d object_pos;
  Eigen::Quaterniond object_quat;
  std::array<double, 3> arm0;
};

StartPose place_object(Sim& s, const std::vector<FingerIds>& fids, const std::vector<int>& config,
                       const BenchmarkObject& obj, RunResult& r) {
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();
  mj_resetData(m, d);
  for (int i : config)
    for (const auto& [q, mid] : fids[static_cast<size_t>(i)].joints) d->qpos[q] = mid;
  mj_kinematics(m, d);
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rh(d->xmat + 9 * s.hand_body);
  const Eigen::Vector3d ph(d->xpos + 3 * s.hand_body);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i : config)
    if (const int site = fids[static_cast<size_t>(i)].pad_site; site >= 0) {
      centroid += Rh.transpose() * (Eigen::Vector3d(d->site_xpos + 3 * site) - ph);
      ++n;
    }
  if (n > 0) centroid /= n;
  Eigen::Vector3d c(centroid.x() + 1e-3 * r.offset_x_mm, centroid.y() + 1e-3 * r.offset_y_mm, 0);
  const Eigen::Quaterniond q_obj = object_rest_quat(obj, r.yaw_deg * kDeg);
  const Eigen::Vector3d o(0, 0, half_height(obj) + 5e-4);
  // Hand frame → world: the 180° turn about x maps (x, y, z) to (x, −y, −z).
  auto place = [&](double cz) {
    mj_resetData(m, d);
    d->qpos[s.obj_q + 0] = o.x();
    d->qpos[s.obj_q + 1] = o.y();
    d->qpos[s.obj_q + 2] = o.z();
    d->qpos[s.obj_q + 3] = q_obj.w();
    d->qpos[s.obj_q + 4] = q_obj.x();
    d->qpos[s.obj_q + 5] = q_obj.y();
    d->qpos[s.obj_q + 6] = q_obj.z();
    d->qpos[s.arm_q[0]] = o.x() - c.x();
    d->qpos[s.arm_q[1]] = o.y() + c.y();
    d->qpos[s.arm_q[2]] = o.z() + cz;
    mj_fwdPosition(m, d);
  };
  c.z() = half_height(obj);
  for (int k = 0; k < 400; ++k, c.z() += 1e-3) {
    place(c.z());
    if (!contacts(s).penetrating_hand) break;
  }
  c.z() += 1e-3;
  place(c.z());
  for (int k = 0; k < 3; ++k) r.object_center_hand_mm[k] = 1e3 * c[k];
  return {o, q_obj, {d->qpos[s.arm_q[0]], d->qpos[s.arm_q[1]], d->qpos[s.arm_q[2]]}};
}

// The servos and the arm at time t. The configuration's fingers close (tendon ctrl from open to
// the closed end of its range; the force saturates at the servo's stall when the object stops the
// finger), the others stay open; a folding palm releases by `palm_release_fraction` as they
// close. The arm moves kinematically: position and velocity set every step.
void drive(Sim& s, const std::vector<FingerIds>& fids, const std::vector<int>& config,
           model::grasp::PalmMode palm, const GraspBenchmarkOptions& opt, const Timeline& tl,
           const std::array<double, 3>& arm0, double t) {
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();
  const GraspProtocol& p = opt.protocol;
  const double close = smooth(t / p.close_s);
  for (size_t i = 0; i < fids.size(); ++i) {
    const int a = fids[i].flexor;
    if (a < 0) continue;
    const bool in = std::find(config.begin(), config.end(), static_cast<int>(i)) != config.end();
    const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
    d->ctrl[a] = in ? lo + close * (hi - lo) : lo;
  }
  const double release =
      palm == model::grasp::PalmMode::kFolding ? opt.palm_release_fraction * close : 0.0;
  const double palm_max = s.palm_fold >= 0 ? m->actuator_ctrlrange[2 * s.palm_fold + 1] : 0.0;
  if (s.palm_fold >= 0) d->ctrl[s.palm_fold] = release * palm_max;
  for (int a : s.frame_servos) {
    const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
    d->ctrl[a] = lo + release * (hi - lo);
  }
  const auto a = arm_motion(p, tl, t);
  constexpr double h = 1e-6;
  const auto ap = arm_motion(p, tl, t + h), am = arm_motion(p, tl, t - h);
  for (int k = 0; k < 5; ++k) {
    d->qpos[s.arm_q[k]] = (k < 3 ? arm0[static_cast<size_t>(k)] : 0.0) + a[static_cast<size_t>(k)];
    d->qvel[s.arm_v[k]] = (ap[static_cast<size_t>(k)] - am[static_cast<size_t>(k)]) / (2 * h);
  }
}

// What the protocol watches after lift-off: per stage the largest displacement and rotation of
// the object from where it was when the stage began, and whether (and why) it fell.
struct StageWatch {
  int stage = -1;
  RelPose stage_ref{}, lift_ref{};
  double no_contact_s = 0;
  bool fell = false;
  std::string fall_reason;

  // One step's measurements (the kinematics and contacts at time t).
  void observe(const Sim& s, const GraspBenchmarkOptions& opt, const Timeline& tl,
               const Eigen::Vector3d& object_start, double t, bool trace, RunResult& r) {
    const GraspProtocol& p = opt.protocol;
    const ScoreThresholds& th = opt.thresholds;
    const mjData* d = s.data.get();
    const RelPose now = relative_pose(s);
    if (stage < 0) lift_ref = now;
    int st = 0;
    while (st < 2 && t + 1e-12 >= tl.stage_start[st + 1]) ++st;
    if (st != stage) {
      stage = st;
      stage_ref = now;
      no_contact_s = 0;
    }
    StageResult& sr = r.stages[static_cast<size_t>(stage)];
    if (stage == 0)
      r.object_rise_stage1_mm = 1e3 * (d->xpos[3 * s.obj_body + 2] - object_start.z());
    const double disp = 1e3 * (now.p - stage_ref.p).norm();
    const double rot = angle_between(stage_ref.R, now.R) / kDeg;
    sr.max_displacement_mm = std::max(sr.max_displacement_mm, disp);
    sr.max_rotation_deg = std::max(sr.max_rotation_deg, rot);
    const double from_grasp = 1e3 * (now.p - lift_ref.p).norm();
    const ContactState cs = contacts(s);
    // Time since the hand last touched the object (this step included).
    no_contact_s = cs.hand ? 0.0 : no_contact_s + p.timestep_s;
    if (trace) r.trace.push_back({t, from_grasp, angle_between(lift_ref.R, now.R) / kDeg});
    if (no_contact_s > th.contact_lost_s)
      fall_reason = io::fmt("dropped: no contact with the hand for %.2f s", th.contact_lost_s);
    else if (from_grasp > th.fall_mm)
      fall_reason = io::fmt("dropped: %.0f mm from its place in the grasp (> %.0f mm)", from_grasp,
                            th.fall_mm);
    else if (cs.table && t > tl.lift0 + p.lift_s)
      fall_reason = "dropped: back on the table";
    fell = !fall_reason.empty();
  }
};

// Scores: 2 held without visible motion, 1 visible motion (our middle case), 0 dropped or
// violent; a stage after the drop scores 0.
void score_stages(const StageWatch& w, const ScoreThresholds& th, RunResult& r) {
  bool gone = false;
  for (int k = 0; k < 3; ++k) {
    StageResult& sr = r.stages[static_cast<size_t>(k)];
    if (gone) {
      sr.score = 0;
      sr.fell = true;
      sr.reason = "dropped in an earlier stage";
      continue;
    }
    if (w.fell && k == std::max(w.stage, 0)) {
      sr.score = 0;
      sr.fell = true;
      sr.reason = w.fall_reason;
      gone = true;
    } else if (sr.max_displacement_mm > th.violent_mm || sr.max_rotation_deg > th.violent_deg) {
      sr.score = 0;
      sr.reason =
          io::fmt("shaken violently: %.1f mm, %.1f° (> %.0f mm or %.0f°)", sr.max_displacement_mm,
                  sr.max_rotation_deg, th.violent_mm, th.violent_deg);
    } else if (sr.max_displacement_mm > th.visible_mm || sr.max_rotation_deg > th.visible_deg) {
      sr.score = 1;
      sr.reason =
          io::fmt("held, visible motion: %.1f mm, %.1f° (> %.0f mm or %.0f°)",
                  sr.max_displacement_mm, sr.max_rotation_deg, th.visible_mm, th.visible_deg);
    } else {
      sr.score = 2;
      sr.reason = io::fmt("held: %.1f mm, %.1f°", sr.max_displacement_mm, sr.max_rotation_deg);
    }
    r.total += sr.score;
  }
}

RunResult simulate_run(Sim& s, const std::vector<FingerIds>& fids, const std::vector<int>& config,
                       model::grasp::PalmMode palm, const BenchmarkObject& obj,
                       const GraspBenchmarkOptions& opt, int repeat, uint64_t run_key,
                       const HandParts& hp, double mu, const std::string& run_comment) {
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();
  const GraspProtocol& p = opt.protocol;
  RunResult r;
  r.repeat = repeat;
  r.offset_x_mm = opt.perturb_mm * symmetric_unit(opt.seed, run_key, repeat, 1);
  r.offset_y_mm = opt.perturb_mm * symmetric_unit(opt.seed, run_key, repeat, 2);
  r.yaw_deg = opt.perturb_yaw_deg * symmetric_unit(opt.seed, run_key, repeat, 3);
  const StartPose start = place_object(s, fids, config, obj, r);
  if (opt.keep_traces) {
    const std::vector<double> key(d->qpos, d->qpos + m->nq);
    r.scene_xml = scene_xml(hp, obj, mu, p, start.object_pos, start.object_quat, run_comment, key);
  }

  const Timeline tl = timeline(p);
  for (int k = 0; k < 3; ++k) r.stage_start_s[static_cast<size_t>(k)] = tl.stage_start[k];
  r.stages.resize(3);
  for (int k = 0; k < 3; ++k) r.stages[static_cast<size_t>(k)].name = kStageNames[k];
  const long steps = std::lround(tl.end / p.timestep_s);
  const long trace_every = std::max(1L, std::lround(p.trace_interval_s / p.timestep_s));
  StageWatch watch;
  for (long step = 0; step < steps && !watch.fell; ++step) {
    const double t = static_cast<double>(step) * p.timestep_s;
    drive(s, fids, config, palm, opt, tl, start.arm0, t);
    mj_step(m, d);
    bool finite = d->warning[mjWARN_BADQACC].number == 0;
    for (int k = 0; k < m->nq && finite; ++k) finite = std::isfinite(d->qpos[k]);
    if (!finite) {
      r.diverged = true;
      watch.fell = true;
      watch.fall_reason = "the simulation diverged (MuJoCo: bad acceleration)";
      break;
    }
    if (t + 1e-12 < tl.lift0) continue;
    watch.observe(s, opt, tl, start.object_pos, t, opt.keep_traces && (step % trace_every) == 0, r);
  }
  score_stages(watch, opt.thresholds, r);
  return r;
}

struct PaperCell {
  const char* object;
  std::vector<std::string> names;
  double u, f;  // < 0: "/" (not tested)
};
// Table II: (1,5), (1,2,4), (1,2,3,4), (1,2,3,4,5) on the paper's numbering.
const std::vector<std::vector<std::string>>& paper_configs() {
  static const std::vector<std::vector<std::string>> c = {
      {"thumb", "little"},
      {"thumb", "index", "ring"},
      {"thumb", "index", "middle", "ring"},
      {"thumb", "index", "middle", "ring", "little"}};
  return c;
}
const char* kPaperLabels[4] = {"(1,5)", "(1,2,4)", "(1,2,3,4)", "(1,2,3,4,5)"};
// Rows cube, apple, sphere, bottle; per configuration U then F; −1 is the paper's "/".
constexpr double kPaperTable2[4][8] = {{-1, -1, 6, 6, 6, 6, -1, -1},
                                       {0, 6, 6, 6, 6, 6, 6, 6},
                                       {-1, -1, 2, 4, 6, 6, 6, 6},
                                       {-1, -1, 2, 4, 4, 6, 6, 6}};

std::optional<double> paper_score(const std::string& object, const std::vector<std::string>& names,
                                  model::grasp::PalmMode palm) {
  const char* objects[4] = {"cube", "apple", "sphere", "bottle"};
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  for (int o = 0; o < 4; ++o) {
    if (object != objects[o]) continue;
    for (size_t c = 0; c < paper_configs().size(); ++c) {
      std::vector<std::string> pc = paper_configs()[c];
      std::sort(pc.begin(), pc.end());
      if (pc != sorted) continue;
      const double v = kPaperTable2[o][2 * c + (palm == model::grasp::PalmMode::kFolding)];
      if (v >= 0) return v;
    }
  }
  return std::nullopt;
}

// A column of the score table: a configuration, or why the hand cannot take it.
struct Column {
  std::string label;
  std::vector<int> fingers;
  std::vector<std::string> names;
  std::string not_applicable;
};

// Object oi in configuration column ci: its U and F cells (each its repeats), in order.
std::vector<BenchmarkCell> column_cells(size_t oi, size_t ci, const Column& col, Sim& sim,
                                        const std::vector<FingerIds>& fids, const model::Hand& hand,
                                        const HandParts& hp, double mu,
                                        const GraspBenchmarkOptions& options,
                                        std::mutex& progress_mutex) {
  using model::grasp::PalmMode;
  std::vector<BenchmarkCell> out;
  const BenchmarkObject& obj = options.objects[oi];
  for (PalmMode pm : {PalmMode::kAdducted, PalmMode::kFolding}) {
    BenchmarkCell cell;
    cell.object = obj.name;
    cell.config_label = col.label;
    cell.fingers = col.fingers;
    cell.palm = pm;
    cell.paper_score = paper_score(obj.name, col.names, pm);
    cell.not_applicable = col.not_applicable;
    if (cell.not_applicable.empty())
      cell.not_applicable = model::grasp::configuration_not_applicable({col.fingers, pm}, hand);
    const char* pl = pm == PalmMode::kAdducted ? "U" : "F";
    if (!cell.not_applicable.empty()) {
      out.push_back(cell);
      continue;
    }
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(obj.name + " " + col.label + " " + pl);
    }
    const auto t0 = Clock::now();
    double sum = 0;
    for (int rep = 1; rep <= options.repeats; ++rep) {
      // The same perturbations for U and F: the pair differs in the palm only.
      const uint64_t key = splitmix(oi * 1000003ull + ci);
      const std::string comment = "Object " + obj.name + ", configuration " + col.label +
                                  ", palm " + pl + ", repeat " + std::to_string(rep) + ", seed " +
                                  std::to_string(options.seed) +
                                  "; keyframe 'start' is this run's start pose.";
      RunResult run =
          simulate_run(sim, fids, col.fingers, pm, obj, options, rep, key, hp, mu, comment);
      sum += run.total;
      cell.runs.push_back(std::move(run));
    }
    cell.mean_score = sum / options.repeats;
    cell.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    out.push_back(std::move(cell));
  }
  return out;
}

}  // namespace

GraspProtocol GraspProtocol::quick() {
  GraspProtocol p;
  p.close_s = 0.6;
  p.settle_s = 0.2;
  p.lift_s = 0.5;
  p.hold_s = 1.0;
  p.shake_s = 1.0;
  p.rest_s = 0.2;
  return p;
}

GraspBenchmarkResult run_grasp_benchmark(const model::Hand& hand,
                                         const GraspBenchmarkOptions& options) {
  using model::grasp::PalmMode;
  const auto t_start = Clock::now();
  if (options.repeats < 1) throw InputError("", 0, "repeats", "at least 1 repeat");
  if (!(options.palm_release_fraction >= 0 && options.palm_release_fraction <= 1))
    throw InputError("", 0, "palm_release_fraction", "expected a fraction of the travel in [0, 1]");
  if (options.objects.empty()) throw InputError("", 0, "objects", "no objects to grasp");
  GraspBenchmarkResult res;
  res.hand_name = hand.name;
  res.objects = options.objects;
  res.options = options;
  res.options.progress = nullptr;

  // Columns: the paper's set by finger name (n/a when the hand lacks one), or the caller's.
  std::vector<Column> cols;
  if (options.configs.empty()) {
    for (size_t c = 0; c < paper_configs().size(); ++c) {
      Column col{kPaperLabels[c], {}, paper_configs()[c], ""};
      for (const auto& nm : col.names) {
        const int i = hand.finger_index(nm);
        if (i < 0 && col.not_applicable.empty())
          col.not_applicable = "the hand has no finger named " + nm;
        col.fingers.push_back(i);
      }
      if (!col.not_applicable.empty()) col.fingers.clear();
      std::sort(col.fingers.begin(), col.fingers.end());
      cols.push_back(col);
    }
  } else {
    for (const auto& f : options.configs) {
      Column col;
      std::vector<int> sorted = f;
      std::sort(sorted.begin(), sorted.end());
      col.fingers = sorted;
      col.label = "(";
      for (size_t k = 0; k < sorted.size(); ++k) {
        if (sorted[k] < 0 || sorted[k] >= static_cast<int>(hand.fingers.size()))
          throw InputError("", 0, "configs", "finger number out of range");
        col.label += (k ? "," : "") + std::to_string(sorted[k] + 1);
        col.names.push_back(hand.fingers[static_cast<size_t>(sorted[k])].name);
      }
      col.label += ")";
      cols.push_back(col);
    }
  }
  for (const auto& c : cols) {
    res.config_labels.push_back(c.label);
    res.config_names.push_back(c.names);
  }

  // The hand's MJCF once (the palm coupling solves the fold table: ≈ 0.5 s).
  const auto exported =
      model::exporting::export_hand(hand, model::exporting::ExportFormat::kMjcf, hand.name, "-");
  if (!exported.warning.empty()) std::cerr << "foldhand benchmark: " << exported.warning << "\n";
  const HandParts hp = split_hand_mjcf(exported.text);
  const double mu = hand.contact.friction_mu;

  // One MuJoCo model per object, compiled here one after the other (the XML compiler is not
  // known to be thread-safe); the tasks below step their own data of it in parallel.
  const size_t n_objects = options.objects.size();
  std::vector<Sim> sims;
  std::vector<std::vector<FingerIds>> object_fids;
  for (const BenchmarkObject& obj : options.objects) {
    const Eigen::Vector3d o(0, 0, half_height(obj) + 5e-4);
    sims.push_back(
        make_sim(scene_xml(hp, obj, mu, options.protocol, o, object_rest_quat(obj, 0), "", {})));
    object_fids.push_back(finger_ids(sims.back(), hand));
  }
  // One task per object and configuration, each stepping its own data of the object's model
  // (fork_sim): every run starts from mj_resetData, so a task's cells are what one sim stepping
  // them all in turn gave. (Per object, the cube's two-finger cells held one thread for 6.3 s of
  // `study paper`'s 6.3 s benchmark while the other finished the three other objects in 4.5.)
  const size_t n_tasks = n_objects * cols.size();
  std::vector<std::vector<BenchmarkCell>> task_cells(n_tasks);
  std::vector<std::exception_ptr> failed(n_tasks);
  std::mutex progress_mutex;
  const auto run_task = [&](int index) {
    const auto t = static_cast<size_t>(index);
    const size_t oi = t / cols.size(), ci = t % cols.size();
    try {
      Sim sim = fork_sim(sims[oi]);
      task_cells[t] = column_cells(oi, ci, cols[ci], sim, object_fids[oi], hand, hp, mu, options,
                                   progress_mutex);
    } catch (...) {
      failed[t] = std::current_exception();
    }
  };
  model::parallel_for(static_cast<int>(n_tasks), model::resolve_threads(options.threads), run_task);
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  for (auto& cells : task_cells)
    for (auto& cell : cells) res.cells.push_back(std::move(cell));
  res.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return res;
}

}  // namespace foldhand::studies::benchmark
