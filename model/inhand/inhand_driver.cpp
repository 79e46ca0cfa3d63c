// The in-hand simulation's driver (inhand_driver.hpp): stage G and the palm steps.
#include "model/inhand/inhand_driver.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_geometry.hpp"

namespace foldhand::model::inhand {
namespace {

double twist_about_z(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  double a = 2.0 * std::atan2(q.z(), q.w());
  if (a > M_PI) a -= 2 * M_PI;
  if (a < -M_PI) a += 2 * M_PI;
  return a;
}

}  // namespace

Simulator::Simulator(const Hand& hand, const InHandObject& obj, const InHandOptions& opt)
    : hand_(hand), obj_(obj), opt_(opt), fingers_(make_fingers(hand)), path_(fingers_, P_, opt_) {
  P_.r = 0.5 * obj.diameter_m;
  P_.k_n = opt.skin_normal_stiffness_n_per_m;
  P_.k_t = opt.skin_shear_ratio * opt.skin_normal_stiffness_n_per_m;
  P_.k_stop = opt.base_stop_stiffness_nm_per_rad;
  P_.k_joint_stop = opt.joint_stop_stiffness_nm_per_rad;
  P_.mu = hand.contact.friction_mu;
  // The search and stage G need only the adducted palm: the fold table's first row, solved here
  // exactly as palm_fold_table solves it (release 0 from the closed palm). The whole table (41
  // equilibria) waits until a grasp exists; without one it is never needed.
  const PalmGeometry g = make_palm_geometry(hand);
  const PalmState closed = closed_palm(g);
  adducted_ = solve_palm_equilibrium(g, 0.0, &closed).state.frame_angles;
  // The force loop keeps running while a snap is relaxed: one PD command update per pseudo-time
  // step once anything touches.
  path_.on_relax_step = [this] {
    if (!thumb_.touching) return;
    thumb_.u = std::clamp(thumb_.u + pd_increment(), thumb_.u_min, thumb_.u_max);
    apply_thumb_command();
  };
}

void Simulator::set_palm_row(double row) {
  palm_row_ = row;
  const double s = opt_.palm_travel_fraction * row;
  if (s == 0) {  // adducted: the table's first row
    for (int i = 0; i < kF; ++i)
      path_.s.phi[i] = adducted_[static_cast<size_t>(fingers_[i].chain.frame)];
    palm_servo_ = 0;
    return;
  }
  build_table();
  const int last = static_cast<int>(table_.rows.size()) - 1;
  const int lo = std::clamp(static_cast<int>(std::floor(s)), 0, last);
  const int hi = std::min(lo + 1, last);
  const double a = std::clamp(s - lo, 0.0, 1.0);
  const PalmTableRow& r0 = table_.rows[static_cast<size_t>(lo)];
  const PalmTableRow& r1 = table_.rows[static_cast<size_t>(hi)];
  for (int i = 0; i < kF; ++i) {
    const size_t f = static_cast<size_t>(fingers_[i].chain.frame);
    path_.s.phi[i] = (1 - a) * r0.frame_angles_rad[f] + a * r1.frame_angles_rad[f];
  }
  palm_servo_ = (1 - a) * r0.servo_angle_rad + a * r1.servo_angle_rad;
}

void Simulator::build_table() {
  if (table_.rows.empty()) table_ = palm_fold_table(hand_, opt_.steps * opt_.substeps + 1);
}

// The state at first touch of candidate `c`: sphere, bases and joints where the search put them,
// every finger held, each pad anchored where it touches, the thumb's command from its posture.
void Simulator::start_candidate(const GraspCandidate& c) {
  path_.budget.set(grasp_budget_left_, "in stage G");
  Instant& s = path_.s;
  s = Instant{};
  set_palm_row(0);
  path_.x.fill(0);
  StateView<double> x = path_.state();
  for (int j = 0; j < 3; ++j) x.center(j) = c.center[j];
  for (int i = 0; i < kF; ++i) {
    const FingerChain& ch = fingers_[i].chain;
    x.base(i) = c.beta[i];
    s.theta[i] = c.theta[i];
    result_.grasp.q[i] = {};
    result_.grasp.q[i][0] = s.phi[i];
    result_.grasp.q[i][1] = c.beta[i];
    for (int k = 0; k < ch.n; ++k) {
      result_.grasp.q[i][2 + k] = c.theta[i][k];
      x.joint(i, k) = c.theta[i][k];
    }
    // Index and middle are held at their posture until stage G's preload is in (their servos
    // wind past first touch); then, with passive_fingers, release_fingers frees their joints.
    s.pinned[i] = true;
    s.pinned_theta[i] = c.theta[i];
    Eigen::Vector3d t, n, bp, ba;
    pad_at(ch, s.phi[i], c.beta[i], c.theta[i], t, n);
    s.anchor_body[i] = P_.r * (t - c.center).normalized();
    base_axis(ch, s.phi[i], bp, ba);
    fingers_[i].lever_m = std::max(1e-3, (t - bp).norm());
  }
  result_.grasp.center_m = c.center;
  double gap = 0;
  for (int i = 0; i < kF; ++i) {
    Eigen::Vector3d t, n;
    pad_at(fingers_[i].chain, s.phi[i], c.beta[i], c.theta[i], t, n);
    gap = std::max(gap, std::abs((t - c.center).norm() - P_.r));
  }
  result_.grasp.residual_m = gap;
  x.tension(0) = c.tension;
  s.excursion[0] = thumb_.start(hand_, fingers_[0], s.theta[0]);
  s.pinned[0] = opt_.thumb_on_free_path;
  s.pinned_tension[0] = c.tension;
  path_.lifted = false;
  path_.sliding.fill(false);
  path_.max_residual = 0;
  P_.k_t = opt_.skin_shear_ratio * opt_.skin_normal_stiffness_n_per_m;
  s.gravity_force.setZero();
}

// Stage G from one candidate: touch, close the thumb by its force loop with the object
// supported (no weight), then lift (weight on) and settle. Friction acts from the first touch:
// each pad sticks to the material point it touched (the grasp is an equilibrium with tangential
// forces inside the cones). False when the object is lost.
bool Simulator::try_grasp(const GraspCandidate& c) {
  start_candidate(c);
  // The pads were placed on a sphere δ_pre smaller than the object (search_grasps): index
  // and middle press δ_pre past first touch. The compression is ramped in so each solve starts
  // near its equilibrium (the soft compliant bases swing while it builds up).
  bool ok = true;
  const int ramp = opt_.grasp_preload_m > 0 ? 20 : 0;
  for (int k = 0; ok && k <= ramp; ++k) {
    P_.delta_offset = opt_.grasp_preload_m * (1.0 - double(k) / std::max(1, ramp));
    if (k > 0) ok = path_.solve();
  }
  P_.delta_offset = 0;
  thumb_.touching = true;
  path_.evaluate();
  // A tripod whose preload leaves one pad unloaded (the other two squeeze the object away from
  // it, their soft bases swinging) is a two-finger pinch, free to spin about the pinch axis.
  for (int i = 0; ok && i < kF; ++i)
    if (!(path_.contacts[i].delta > 0)) {
      path_.lost = "contact of " + fingers_[i].finger->name + " opened under the preload";
      ok = false;
    }
  if (ok && opt_.passive_fingers) ok = release_fingers();
  // Stage G ends when the thumb's force loop has settled at its setpoint: the incremental PD
  // has integral action, so its steady state has zero error. That state is solved for directly
  // (settle_thumb_force) rather than by running the loop from first touch: with the soft
  // compliant bases the loop's plant gain changes by orders of magnitude while the bases swing
  // and the closing transient alone took ~10^4 equilibrium solves per candidate. The palm steps
  // then run the PD loop itself (item 4).
  if (ok) ok = settle_thumb_force();
  // Lift-off: the weight is ramped in, the force loop holding its setpoint.
  const Eigen::Vector3d weight =
      obj_.mass_kg * opt_.gravity_m_s2 * opt_.gravity_direction.normalized();
  constexpr int kLiftRamp = 10;
  for (int k = 1; ok && k <= kLiftRamp; ++k) {
    path_.s.gravity_force = weight * (double(k) / kLiftRamp);
    path_.lifted = k == kLiftRamp;
    ok = path_.solve() && settle_thumb_force();
  }
  for (int k = 0; ok && k < opt_.grasp_periods; ++k) ok = pd_period();
  return ok;
}

// Index and middle from held postures to underactuated fingers (InHandOptions::passive_fingers):
// each servo keeps the tendon length of the present posture, and the joints comply by
// J_cᵀ f = τ. The tension starts at its least-squares value for the present contact force
// (the joint rows are linear in T); the new equilibrium is followed by relaxation if it is not
// near (the held posture need not balance the pad's force).
bool Simulator::release_fingers() {
  const EquilibriumResidual fn = path_.residual_function();
  StateView<double> x = path_.state();
  for (int i = 1; i < kF; ++i) {
    path_.s.pinned[i] = false;
    path_.s.excursion[i] = tendon_excursion(fingers_[i], path_.s.theta[i]);
    x.tension(i) = 0;
  }
  StateVector res{};
  fn(path_.x.data(), res.data());
  const ResidualView<double> rows(res.data());
  for (int i = 1; i < kF; ++i) {
    const FingerModel& fm = fingers_[i];
    double num = 0, den = 0;
    for (int k = 0; k < fm.chain.n; ++k) {
      const double rk = fm.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m;
      num -= rk * rows.joint_torque(i, k) * fm.lever_m;
      den += rk * rk;
    }
    x.tension(i) = den > 0 ? std::max(0.0, num / den) : 0;
  }
  if (path_.solve()) return true;
  return path_.relax();
}

bool Simulator::move_palm_to(double row) {
  // Frame angles change by at most continuation_increment per solve: a contact compressed by
  // a fraction of a millimetre must not be stepped over (a degree of frame rotation moves the
  // index pad ≈ 1.7 mm).
  const std::array<double, kF> phi0 = path_.s.phi;
  const double start = palm_row_;
  set_palm_row(row);
  double dphi = 0;
  for (int i = 0; i < kF; ++i) dphi = std::max(dphi, std::abs(path_.s.phi[i] - phi0[i]));
  set_palm_row(start);
  const int parts = static_cast<int>(std::ceil(dphi / (opt_.continuation_increment_deg * kDeg)));
  return path_.continuation(start, row, parts, [this](double r) { set_palm_row(r); });
}

bool Simulator::move_thumb_to(double target) {
  target = std::clamp(target, thumb_.u_min, thumb_.u_max);
  const int parts = static_cast<int>(
      std::ceil(std::abs(target - thumb_.u) / (opt_.continuation_increment_deg * kDeg)));
  return path_.continuation(thumb_.u, target, parts, [this](double u) {
    thumb_.u = u;
    apply_thumb_command();
  });
}

bool Simulator::settle_thumb_force() {
  // Secant iteration on the thumb command for sensed force = setpoint (the PD's fixed point),
  // each step followed by continuation solves; the step is capped (friction is path-dependent,
  // so the command is moved in small monotone pieces like the loop would move it).
  const std::string& sensor = fingers_[0].finger->sensor;
  const double f_set = hand_.control.thumb_force_setpoint_n;
  const double cap = 0.5 * kDeg;
  double g = 0;  // dF/du, estimated on the way
  double u_prev = thumb_.u, f_prev = 0;
  for (int it = 0; it < 200; ++it) {
    const double f = sensed_force_n(hand_, sensor, path_.contacts[0].f_n, opt_);
    const double e = f_set - f;
    if (std::abs(e) <= opt_.force_settle_tolerance * f_set) return true;
    if (it > 0 && std::abs(thumb_.u - u_prev) > 1e-12) {
      const double gn = (f - f_prev) / (thumb_.u - u_prev);
      if (gn > 0) g = gn;
    }
    const double du = g > 0 ? std::clamp(e / g, -cap, cap) : std::copysign(0.05 * kDeg, e);
    u_prev = thumb_.u;
    f_prev = f;
    if ((du > 0 && thumb_.u >= thumb_.u_max) || (du < 0 && thumb_.u <= thumb_.u_min)) {
      path_.lost = "thumb command at its limit before the force setpoint was reached";
      return false;
    }
    if (!move_thumb_to(thumb_.u + du)) return false;
  }
  path_.lost = "thumb force loop did not settle at its setpoint";
  return false;
}

bool Simulator::pd_period() {
  const double du = pd_increment();
  thumb_.touching = true;
  return move_thumb_to(thumb_.u + du);
}

double Simulator::palm_fraction() const {
  // The fold table is built only once a grasp exists (build_table): before it the palm is adducted.
  if (table_.rows.empty()) return 0;
  return table_.rows.back().servo_angle_rad > 0 ? palm_servo_ / table_.rows.back().servo_angle_rad
                                                : 0;
}

InHandStep Simulator::record(int step) const {
  InHandStep st;
  const StateView<const double> x = path_.state();
  const Instant& s = path_.s;
  st.step = step;
  st.palm_servo_rad = palm_servo_;
  st.palm_fraction = palm_fraction();
  st.center_m = x.center_vector();
  st.thumb_frame_rad = s.phi[0];
  st.index_frame_rad = s.phi[1];
  for (int i = 0; i < kF; ++i) {
    const ContactEval<double>& c = path_.contacts[i];
    InHandFingerState& f = st.fingers[i];
    f.contact_point_m = c.point;
    f.force_n = c.force;
    f.normal_force_n = c.f_n;
    f.tangential_force_n = c.f_t.norm();
    f.sliding = path_.sliding[i];
    f.base_angle_rad = x.base(i);
    f.frame_angle_rad = s.phi[i];
    f.joint_angles_rad = s.theta[i];
    f.underactuated = !s.pinned[i];
    f.tendon_tension_n = f.underactuated || i == 0 ? x.tension(i) : 0.0;
  }
  st.thumb_command_rad = thumb_.u;
  st.thumb_sensed_force_n =
      sensed_force_n(hand_, fingers_[0].finger->sensor, path_.contacts[0].f_n, opt_);
  st.force_held = std::abs(st.thumb_sensed_force_n - hand_.control.thumb_force_setpoint_n) <=
                  0.05 * hand_.control.thumb_force_setpoint_n;
  st.residual_n = path_.residual;
  st.max_cone_ratio = path_.cone;
  return st;
}

InHandOutcome Simulator::run() {
  InHandOutcome outcome;
  outcome.no_grasp.diameter_m = obj_.diameter_m;
  result_.object = obj_;
  // Item 1: candidates nearest mid-range first; the first that survives stage G (closing and
  // lift-off) is the grasp.
  set_palm_row(0);
  const GraspSearch search = search_grasps(hand_, fingers_, path_.s.phi, P_, opt_);
  outcome.no_grasp.search = search.counts;
  const std::vector<GraspCandidate>& cands = search.candidates;
  if (cands.empty()) return outcome;
  bool ok = false;
  const int attempts =
      std::min<int>(static_cast<int>(cands.size()), std::max(1, opt_.grasp_attempts));
  grasp_budget_left_ = opt_.solve_budget / 2;
  int tried = 0;
  for (; tried < attempts && !ok && grasp_budget_left_ > 0; ++tried) {
    const int before = path_.solves;
    ok = try_grasp(cands[static_cast<size_t>(tried)]);
    grasp_budget_left_ -= path_.solves - before;
    if (!ok) outcome.no_grasp.losses.push_back(path_.lost);
  }
  outcome.no_grasp.tried = tried;
  if (!ok) return outcome;
  build_table();
  path_.budget.set(opt_.solve_budget, "while the palm opened");
  const Eigen::Vector3d p0 = path_.state().center_vector();
  const Eigen::Matrix3d r0 = path_.s.orientation;
  // The sphere's motion since lift-off, now: a path point every sub-step, a full record a step.
  auto point = [&] {
    return InHandPathPoint{palm_fraction(), twist_about_z(path_.s.orientation * r0.transpose()),
                           (path_.state().center_vector() - p0).norm()};
  };
  auto finish = [&](InHandStep st) {
    const InHandPathPoint now = point();
    st.translation_m = path_.state().center_vector() - p0;
    st.translation_norm_m = now.translation_norm_m;
    st.rotation_rad = now.rotation_rad;
    return st;
  };
  result_.steps.push_back(finish(record(0)));
  result_.path.push_back(point());
  for (int n = 1; ok && n <= opt_.steps; ++n) {
    path_.sliding.fill(false);
    for (int sub = 1; ok && sub <= opt_.substeps; ++sub) {
      ok = move_palm_to((n - 1) * opt_.substeps + sub);
      for (int k = 0; ok && k < opt_.pd_periods; ++k) ok = pd_period();
      if (ok) result_.path.push_back(point());
    }
    if (ok) result_.steps.push_back(finish(record(n)));
  }
  result_.completed = ok;
  result_.lost_reason = ok ? "" : path_.lost;
  // A failed continuation restores its last equilibrium, palm row included (EquilibriumPath::
  // continuation): the palm's state now is where the grasp was last held.
  result_.lost_past_palm_fraction = ok ? 0 : palm_fraction();
  if (!result_.steps.empty()) {
    result_.rotation_rad = result_.steps.back().rotation_rad;
    result_.translation_m = result_.steps.back().translation_m;
    result_.translation_norm_m = result_.steps.back().translation_norm_m;
  }
  result_.max_residual_n = path_.max_residual;
  result_.solves = path_.solves;
  result_.snaps = path_.snaps;
  outcome.result = result_;
  return outcome;
}

}  // namespace foldhand::model::inhand
