// Quasi-static in-hand rotation (Sec. III.C, Eq. 10–12). The model is described in the header and
// in model/inhand/README.md; this file follows its numbered items.
#include "model/inhand/inhand_simulation.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/control/thumb_pd.hpp"
#include "model/grasp/grasp_feasibility.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/kinematics/jacobian.hpp"
#include "model/palm/palm_equilibrium.hpp"
#include "model/palm/palm_geometry.hpp"
#include "model/palm/palm_table.hpp"
#include "model/palm/servo_map.hpp"
#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::inhand {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kF = kInHandFingers;
// x = [p, rotation increment w, β_1..3, per finger θ_1..n (padded to kMaxPhalanges), per finger
// tendon tension T].
constexpr int kTheta0 = 6 + kF;
constexpr int kTension0 = kTheta0 + kF * kMaxPhalanges;
constexpr int kEqVars = kTension0 + kF;
constexpr int kTheta(int finger) {
  return kTheta0 + finger * kMaxPhalanges;
}
constexpr int kTens(int finger) {
  return kTension0 + finger;
}
constexpr double kNoExcursionLimit = 1e30;

// Everything the equilibrium of one instant needs that does not change within a solve.
struct FingerModel {
  const Finger* finger = nullptr;
  FingerChain chain;
  double k_beta = 0, beta0 = 0;
  double lever_m = 0.1;  // base-to-pad distance at the grasp: scales the base residual to N
};

struct Instant {
  // Tendon length pulled in by each finger's servo (the thumb's: r_p·u). It constrains the
  // joints of an underactuated (not pinned) finger.
  std::array<double, kF> excursion{};
  std::array<double, kF> phi{};                               // metacarpal frame angles
  std::array<std::array<double, kMaxPhalanges>, kF> theta{};  // flexion
  std::array<Eigen::Vector3d, kF> anchor_body;                // a_i − o in the object frame
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  // object frame at w = 0
  Eigen::Vector3d gravity_force = Eigen::Vector3d::Zero();    // m g ĝ
  // A pinned finger's joints and tension are held at pinned_theta / pinned_tension in the solve:
  // the thumb on its free closing path at the commanded excursion (InHandOptions::
  // thumb_on_free_path), index and middle at their position-controlled posture. A finger not
  // pinned is underactuated: J_cᵀ f = τ with its tendon length fixed by the servo.
  std::array<bool, kF> pinned{};
  std::array<std::array<double, kMaxPhalanges>, kF> pinned_theta{};
  std::array<double, kF> pinned_tension{};
};

// Width of the rounded corner of the normal contact law (eval_contact).
constexpr double kContactWidth = 5e-6;

struct Params {
  double r = 0, k_n = 0, k_t = 0, k_stop = 0, k_joint_stop = 0, mu = 0;
  // Skin compression not yet applied (stage G ramps the preload δ_pre in, see try_grasp).
  double delta_offset = 0;
};

// Dorsal spring torque (Eq. 3), positive in flexion, for scalar T (dorsal_spring_torque's form).
template <typename T>
T dorsal_torque(const DorsalSpring& s, const T& gamma) {
  using std::sin;
  if (s.rate_n_per_m <= 0) return T(0);
  const T len = dorsal_spring_length(s, gamma);
  const T dl = gamma <= T(dorsal_contact_angle(s))
                   ? T(s.anchor_proximal_m * s.anchor_distal_m) * sin(T(s.alpha0_rad) + gamma) / len
                   : T(s.bearing_radius_m);
  return -dorsal_spring_tension(s, gamma) * dl;
}

// Stop plate at a joint limit: a stiff restoring torque beyond the range, zero inside.
template <typename T>
T stop_torque(double k, double lo, double hi, const T& a) {
  if (a > T(hi)) return -T(k) * (a - T(hi));
  if (a < T(lo)) return -T(k) * (a - T(lo));
  return T(0);
}

// Fingertip pad: the distal phalanx's contact candidate (where the FlexiForce sensor sits).
template <typename T>
void pad(const FingerChain& c, const T* q, Vec3<T>& t, Vec3<T>& n) {
  const FingerPose<T> p = finger_pose(c, q);
  t = p.contact[c.n - 1];
  n = p.contact_normal[c.n - 1];
}

template <typename T>
std::array<T, kMaxDofs> joint_vector(const FingerChain& c, double phi, const T& beta,
                                     const std::array<double, kMaxPhalanges>& theta) {
  std::array<T, kMaxDofs> q{};
  q[0] = T(phi);
  q[1] = beta;
  for (int k = 0; k < c.n; ++k) q[2 + k] = T(theta[k]);
  for (int k = c.n + 2; k < kMaxDofs; ++k) q[k] = T(0);
  return q;
}

// Base axis and a point on it, in the palm base frame, for a frame angle φ (item 3).
void base_axis(const FingerChain& c, double phi, Eigen::Vector3d& point, Eigen::Vector3d& axis) {
  const Eigen::Matrix3d palm =
      c.side == 0 ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(rot_z(-double(c.side) * phi));
  point = palm * c.mount_position;
  axis = palm * c.mount_rotation * c.base_axis;
}

// Per-contact quantities of item 2, for scalar T.
template <typename T>
struct ContactEval {
  Vec3<T> pad, point, force, outward;
  T delta, f_n;
  Vec3<T> f_t;
  bool saturated = false;  // on the friction cone: sliding
};

template <typename T>
ContactEval<T> eval_contact(const Params& P, const Vec3<T>& o, const T* w,
                            const Eigen::Matrix3d& orientation, const Eigen::Vector3d& anchor_body,
                            const Vec3<T>& t) {
  ContactEval<T> e;
  e.pad = t;
  const Vec3<T> d = t - o;
  const T dist = d.norm();
  e.f_n = T(0);
  e.f_t = Vec3<T>::Zero();
  e.force = Vec3<T>::Zero();
  // Guard: a pad at the sphere's centre has no outward direction (and ‖d‖'s derivative is NaN).
  if (!(dist > T(1e-12 * P.r))) {
    e.outward = Vec3<T>::UnitZ();
    e.point = o + e.outward * T(P.r);
    e.delta = T(P.r) - dist - T(P.delta_offset);
    return e;
  }
  e.outward = d / dist;
  e.point = o + e.outward * T(P.r);  // Eq. 10: ‖c − o‖ = r exactly
  e.delta = T(P.r) - dist - T(P.delta_offset);
  // Normal force: the penalty k_n·δ, its corner at δ = 0 rounded over a width w = kContactWidth
  // (softplus), so the Levenberg–Marquardt solves meet no kink where a pad lifts off; the force at
  // δ = 0 is k_n·w·ln 2 (≈ 7 mN), negligible against the 2 N setpoint.
  {
    using std::exp;
    using std::log;
    const T z = e.delta / T(kContactWidth);
    e.f_n = T(P.k_n * kContactWidth) * (z > T(30) ? z : log(T(1) + exp(z)));
  }
  if (e.f_n > T(1e-12)) {
    const Eigen::Vector3d a_ref = orientation * anchor_body;
    const T a_ref_t[3] = {T(a_ref.x()), T(a_ref.y()), T(a_ref.z())};
    T a_rot[3];
    ceres::AngleAxisRotatePoint(w, a_ref_t, a_rot);
    const Vec3<T> a = o + Vec3<T>(a_rot[0], a_rot[1], a_rot[2]);
    const Vec3<T> s = t - a;
    const Vec3<T> s_t = s - e.outward * s.dot(e.outward);
    const Vec3<T> f_stick = s_t * T(P.k_t);
    // Coulomb (item 2) inside the solve: the sticking spring force k_t·s_t is capped at the cone
    // μ·f_n by a smooth minimum, f_t = f_stick / (1 + (|f_stick|/μf_n)^8)^(1/8) (within 9 % of
    // the sharp cap at its corner, exact far from it). A contact whose spring is stretched past
    // the cone slides: the anchor is moved after the solve (Simulator::solve), so the path is
    // remembered. (A return mapping between sticking solves converged only linearly: 60 passes
    // left a tripod 4 % outside its cone.)
    using std::pow;
    const T ratio2 = f_stick.squaredNorm() / (T(P.mu * P.mu) * e.f_n * e.f_n);
    if (ratio2 > T(1e4)) {  // far past the cone the smooth cap is the sharp one (no overflow)
      using std::sqrt;
      e.f_t = f_stick * (T(P.mu) * e.f_n / sqrt(f_stick.squaredNorm()));
    } else {
      const T r8 = ratio2 * ratio2 * ratio2 * ratio2;
      e.f_t = f_stick / pow(T(1) + r8, T(0.125));
    }
    e.saturated = ratio2 > T(1);
    e.force = -e.outward * e.f_n + e.f_t;  // the pad pushes the object away from itself
  }
  return e;
}

// Item 3: the 9 equilibrium residuals, all in N.
struct EquilibriumResidual {
  const std::array<FingerModel, kF>* fingers;
  const Instant* s;
  const Params* P;
  std::array<Eigen::Vector3d, kF> axis_point, axis_dir;
  // Relaxation through a snap (Simulator::relax): viscous terms −c (x − x_prev) on the object
  // and base rows, one backward-Euler step of overdamped motion; nullptr in equilibrium solves.
  const std::array<double, kEqVars>* x_prev = nullptr;
  double damping_scale = 1;  // pseudo-time step grows as the motion settles

  template <typename T>
  bool operator()(const T* x, T* res) const {
    const Vec3<T> o(x[0], x[1], x[2]);
    const T* w = x + 3;
    Vec3<T> force = s->gravity_force.cast<T>();
    Vec3<T> moment = Vec3<T>::Zero();
    for (int i = 0; i < kF; ++i) {
      const FingerModel& fm = (*fingers)[i];
      auto q = joint_vector(fm.chain, s->phi[i], x[6 + i], s->theta[i]);
      for (int k = 0; k < fm.chain.n; ++k) q[2 + k] = x[kTheta(i) + k];
      const FingerPose<T> pose = finger_pose(fm.chain, q.data());
      const Vec3<T> t = pose.contact[fm.chain.n - 1];
      const ContactEval<T> c = eval_contact(*P, o, w, s->orientation, s->anchor_body[i], t);
      force += c.force;
      moment += (c.point - o).cross(c.force);
      // Torque of the object's reaction −F on the finger about its base axis, against the spring
      // and, beyond the range, the stop plate.
      const T beta = x[6 + i];
      T tau = axis_dir[i].cast<T>().dot((t - axis_point[i].cast<T>()).cross(-c.force));
      tau -= T(fm.k_beta) * (beta - T(fm.beta0));
      tau += stop_torque(P->k_stop, fm.chain.base_min, fm.chain.base_max, beta);
      res[6 + i] = tau / T(fm.lever_m);
      if (s->pinned[i]) {
        for (int k = 0; k < kMaxPhalanges; ++k)
          res[kTheta(i) + k] = (x[kTheta(i) + k] - T(s->pinned_theta[i][k])) * T(P->k_n * P->r);
        res[kTens(i)] = x[kTens(i)] - T(s->pinned_tension[i]);
      } else {
        // Underactuated finger (MODEL-NOTES §2, J_cᵀ f = τ): at each joint the tendon torque T r_j
        // and the dorsal spring balance the pad's reaction; the servo fixes the tendon length.
        T excursion = T(0);
        for (int k = 0; k < kMaxPhalanges; ++k) {
          if (k >= fm.chain.n) {
            res[kTheta(i) + k] = x[kTheta(i) + k];
            continue;
          }
          const Phalanx& ph = fm.finger->phalanges[static_cast<size_t>(k)];
          const T th = x[kTheta(i) + k];
          const Vec3<T> axis = pose.rotation[k].col(0);
          T tj = x[kTens(i)] * T(ph.tendon_moment_arm_m) + dorsal_torque(ph.dorsal, th);
          tj += axis.dot((t - pose.joint[k]).cross(-c.force));
          tj += stop_torque(P->k_joint_stop, fm.chain.joint_min[k], fm.chain.joint_max[k], th);
          res[kTheta(i) + k] = tj / T(fm.lever_m);
          excursion += T(ph.tendon_moment_arm_m) * th;
        }
        res[kTens(i)] = (excursion - T(s->excursion[i])) * T(P->k_n);
      }
    }
    for (int j = 0; j < 3; ++j) {
      res[j] = force[j];
      res[3 + j] = moment[j] / T(P->r);
    }
    if (x_prev) {
      // Damping as stiff as the skin: k_n per metre of the centre, per radian at the surface
      // (w is the rotation since the last solve) and per radian at each finger's pad.
      for (int j = 0; j < 3; ++j) {
        res[j] -= T(damping_scale * P->k_n) * (x[j] - T((*x_prev)[j]));
        res[3 + j] -= T(damping_scale * P->k_n * P->r) * x[3 + j];
      }
      for (int i = 0; i < kF; ++i)
        res[6 + i] -=
            T(damping_scale * P->k_n * (*fingers)[i].lever_m) * (x[6 + i] - T((*x_prev)[6 + i]));
    }
    return true;
  }
};

// Item 1: the grasp search. Of the tripod postures that touch the sphere with all three pads, the
// one nearest the middle of every joint's range that is balanced within the friction cones is
// taken (the grasp criterion of model/grasp/grasp_feasibility.hpp, used by the grasp workspace).
// The earlier Ipopt formulation demanded a squeeze balanced by normal forces alone, which the
// default thumb (pointing along +y like the other fingers) reaches only curled past 180°; it also
// normalised the free-path step t2 − t, which vanishes when a dorsal spring has no stiffness
// (kd = 0 → division by zero → Ipopt's Invalid_Number_Detected). The search below is a small
// deterministic grid and has neither.
struct GraspCandidate {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::array<double, kF> beta{};
  std::array<std::array<double, kMaxPhalanges>, kF> theta{};
  double tension = 0;  // thumb tendon tension on its free closing path
  double score = 0;    // Σ (normalised distance from mid-range)² + w Σ (1 − n_i·u_i)²
};

// The thumb's free closing path (Sec. III.A, Eq. 3): before contact the tendon torque T r_j
// balances the dorsal spring at every joint; a joint whose spring is weaker than T r_j at its
// limit rests on the stop.
std::array<double, kMaxPhalanges> free_path(const FingerModel& fm, double tension) {
  std::array<double, kMaxPhalanges> th{};
  const FingerChain& c = fm.chain;
  for (int k = 0; k < c.n; ++k) {
    const Phalanx& ph = fm.finger->phalanges[static_cast<size_t>(k)];
    auto f = [&](double a) {
      return tension * ph.tendon_moment_arm_m + dorsal_torque(ph.dorsal, a);
    };
    double lo = c.joint_min[k], hi = c.joint_max[k];
    if (f(lo) <= 0) {
      th[k] = lo;
    } else if (f(hi) >= 0) {
      th[k] = hi;
    } else {
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (lo + hi);
        (f(m) > 0 ? lo : hi) = m;
      }
      th[k] = 0.5 * (lo + hi);
    }
  }
  return th;
}

// Sphere of radius r through three points: the two centres, or none when the points are
// collinear or their circumcircle is wider than the sphere.
int sphere_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   double r, Eigen::Vector3d out[2]) {
  const Eigen::Vector3d ab = b - a, ac = c - a, n = ab.cross(ac);
  const double n2 = n.squaredNorm();
  if (!(n2 > 1e-18)) return 0;
  const Eigen::Vector3d cc =
      a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2 * n2);
  const double rho2 = (cc - a).squaredNorm();
  if (rho2 > r * r) return 0;
  const double h = std::sqrt(r * r - rho2);
  const Eigen::Vector3d nh = n / std::sqrt(n2);
  out[0] = cc + h * nh;
  out[1] = cc - h * nh;
  return 2;
}

// Refinement of one grid start towards normal contact (Sec. III.C: "in the initial state … the
// fingertips of all three fingers are in normal contact with the object"): least squares of
//   (o − t_i − r n_i)/r                      normal contact of every pad, 3 rows a finger
//   w (q − q_mid)/q_half                     mid-range joints and bases (Liégeois), 1 + 4 a finger
//   (T r_j + τ_dorsal,j(θ_j))/τ_scale        the thumb on its free closing path, 4 rows
// over o, β_1..3, θ (3 × kMaxPhalanges, unused joints pinned at 0) and T. Joint limits are
// parameter bounds. One residual block per finger (parameters o, β_i, θ_i) and one for the thumb's
// path (θ_1, T): each block's Jets carry only its own parameters. Exact normal contact may not
// exist; the pads are then put on the sphere afterwards (Eq. 10) and the candidate judged by the
// criteria of grasp_candidates.
struct PadRefineResidual {
  const FingerModel* finger = nullptr;
  double phi = 0, r = 0, w_mid = 0;

  template <typename T>
  bool operator()(const T* o_, const T* beta, const T* th, T* res) const {
    const FingerChain& c = finger->chain;
    const Vec3<T> o(o_[0], o_[1], o_[2]);
    std::array<T, kMaxDofs> q{};
    for (auto& v : q) v = T(0);
    q[0] = T(phi);
    // At first touch no force loads the compliant bases: they rest at their unloaded angle.
    q[1] = T(std::clamp(finger->beta0, c.base_min, c.base_max));
    for (int k = 0; k < c.n; ++k) q[2 + k] = th[k];
    Vec3<T> t, n;
    pad(c, q.data(), t, n);
    const Vec3<T> e = (o - t - n * T(r)) / T(r);
    for (int j = 0; j < 3; ++j) res[j] = e[j];
    const double bh = 0.5 * (c.base_max - c.base_min);
    res[3] = bh > 0 ? beta[0] - q[1] : T(0);  // β pinned (see above)
    for (int k = 0; k < kMaxPhalanges; ++k) {
      if (k >= c.n) {
        res[4 + k] = th[k];
        continue;
      }
      const double mid = 0.5 * (c.joint_max[k] + c.joint_min[k]);
      const double half = 0.5 * (c.joint_max[k] - c.joint_min[k]);
      res[4 + k] = half > 0 ? T(w_mid) * (th[k] - T(mid)) / T(half) : T(0);
    }
    return true;
  }
};

struct ThumbPathResidual {
  const FingerModel* thumb = nullptr;
  double tau_scale = 1;

  template <typename T>
  bool operator()(const T* th, const T* tension, T* res) const {
    for (int k = 0; k < kMaxPhalanges; ++k) {
      if (k >= thumb->chain.n) {
        res[k] = T(0);
        continue;
      }
      const Phalanx& ph = thumb->finger->phalanges[static_cast<size_t>(k)];
      res[k] = (tension[0] * T(ph.tendon_moment_arm_m) + dorsal_torque(ph.dorsal, th[k])) /
               T(tau_scale / 100.0);  // near-hard: the thumb stays on its path
    }
    return true;
  }
};

double twist_about_z(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  double a = 2.0 * std::atan2(q.z(), q.w());
  if (a > M_PI) a -= 2 * M_PI;
  if (a < -M_PI) a += 2 * M_PI;
  return a;
}

class Simulator {
 public:
  Simulator(const Hand& hand, const InHandObject& obj, const InHandOptions& opt)
      : hand_(hand), obj_(obj), opt_(opt) {
    for (int i = 0; i < kF; ++i) {
      FingerModel& fm = fingers_[i];
      fm.finger = &hand.fingers[static_cast<size_t>(i)];
      fm.chain = make_finger_chain(hand, i);
      fm.k_beta = fm.finger->base.spring.rate_nm_per_rad;
      fm.beta0 = fm.finger->base.spring.unloaded_angle_rad;
    }
    P_.r = 0.5 * obj.diameter_m;
    P_.k_n = opt.skin_normal_stiffness_n_per_m;
    P_.k_t = opt.skin_shear_ratio * opt.skin_normal_stiffness_n_per_m;
    P_.k_stop = opt.base_stop_stiffness_nm_per_rad;
    P_.k_joint_stop = opt.joint_stop_stiffness_nm_per_rad;
    P_.mu = hand.contact.friction_mu;
    // The search and stage G need only the adducted palm: the fold table's first row, solved here
    // exactly as palm_fold_table solves it (release 0 from the closed palm). The whole table (41
    // Ipopt equilibria, ≈ 0.5 s) waits until a grasp exists; without one it is never needed.
    const PalmGeometry g = make_palm_geometry(hand);
    const PalmState closed = closed_palm(g);
    adducted_ = solve_palm_equilibrium(g, 0.0, &closed).state.frame_angles;
  }

  InHandResult run();

 private:
  // Palm at table row `row` scaled by palm_travel_fraction: the frame angles are interpolated
  // linearly between the rows of the quasi-static fold table (exact at fractions 0 and 1).
  void set_palm_row(double row) {
    palm_row_ = row;
    const double s = opt_.palm_travel_fraction * row;
    if (s == 0) {  // adducted: the table's first row
      for (int i = 0; i < kF; ++i)
        s_.phi[i] = adducted_[static_cast<size_t>(fingers_[i].chain.frame)];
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
      s_.phi[i] = (1 - a) * r0.frame_angles_rad[f] + a * r1.frame_angles_rad[f];
    }
    palm_servo_ = (1 - a) * r0.servo_angle_rad + a * r1.servo_angle_rad;
  }
  void build_table() {
    if (table_.rows.empty()) table_ = palm_fold_table(hand_, opt_.steps * opt_.substeps + 1);
  }
  std::vector<GraspCandidate> grasp_candidates(std::string& summary);
  bool try_grasp(const GraspCandidate& c);
  void refine(GraspCandidate& c, std::array<Eigen::Vector3d, kF>& t,
              std::array<Eigen::Vector3d, kF>& n) const;
  bool solve();  // equilibrium with stick/slip (item 2–3); false when the grasp is lost
  bool solve_fixed_anchors(const std::array<double, kEqVars>* x_prev = nullptr,
                           double damping_scale = 1);
  void update_sliding_anchors();
  bool relax();            // overdamped motion to the equilibrium past a snap
  bool release_fingers();  // index and middle from held postures to underactuated
  // How the bases moved since `from`, for the report of a snap.
  std::string base_motion(const std::array<double, kEqVars>& from) const;
  // The equilibrium residual of the present instant (palm, anchors, command): solve, evaluate.
  EquilibriumResidual residual_function() const;
  void evaluate_state();
  bool pd_period();
  double pd_increment();  // the loop's command change for the present sensed force
  template <typename Set>
  bool continuation(double from, double to, int parts, Set set);
  bool move_palm_to(double row);      // continuation in the palm, solving on the way
  bool move_thumb_to(double target);  // continuation in the thumb command, solving on the way
  bool settle_thumb_force();          // the force loop's steady state (stage G)
  void apply_thumb_command() {
    // u_ is the thumb servo's winding angle (0 at the released end, model/palm/servo_map.hpp).
    s_.excursion[0] = pulley_tendon_m(u_, fingers_[0].finger->tendon_pulley_radius_m);
    if (!s_.pinned[0]) return;
    // Free-path posture with this excursion: Σ r_j θ_j(T) rises with T; bisection on T.
    const FingerModel& th = fingers_[0];
    auto excursion = [&](double T) {
      const auto q = free_path(th, T);
      double e = 0;
      for (int k = 0; k < th.chain.n; ++k)
        e += th.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m * q[k];
      return e;
    };
    double lo = 0, hi = 1;
    for (int it = 0; it < 60 && excursion(hi) < s_.excursion[0]; ++it) hi *= 2;
    for (int it = 0; it < 80; ++it) {
      const double m = 0.5 * (lo + hi);
      (excursion(m) < s_.excursion[0] ? lo : hi) = m;
    }
    s_.pinned_tension[0] = 0.5 * (lo + hi);
    s_.pinned_theta[0] = free_path(th, s_.pinned_tension[0]);
    for (int k = 0; k < th.chain.n; ++k) x_[kTheta(0) + k] = s_.theta[0][k] = s_.pinned_theta[0][k];
    x_[kTens(0)] = s_.pinned_tension[0];
  }
  InHandStep record(int step) const;

  const Hand& hand_;
  InHandObject obj_;
  InHandOptions opt_;
  std::array<FingerModel, kF> fingers_;
  Params P_;
  PalmTable table_;               // built once a grasp exists (build_table)
  std::vector<double> adducted_;  // frame angles of the adducted palm (the table's first row)
  Instant s_;
  std::array<double, kEqVars> x_{};       // p, w (always 0 between solves), β
  double u_ = 0, u_min_ = 0, u_max_ = 0;  // thumb servo angle (rad)
  double palm_row_ = 0;                   // fractional fold-table row
  int snaps_ = 0;                         // equilibria reached by relax()
  // Equilibrium solves left to the present phase (InHandOptions::solve_budget): a candidate or
  // palm path that keeps snapping is given up rather than followed for hours.
  long budget_ = 0;
  std::string budget_phase_;
  long budget_size_ = 0;
  long grasp_budget_left_ = 0;  // for all of stage G's candidates together
  bool out_of_budget() {
    if (budget_ > 0) return false;
    lost_ = "gave up after " + std::to_string(budget_size_) + " equilibrium solves " +
            budget_phase_ + " (InHandOptions::solve_budget)";
    return true;
  }
  void set_budget(long n, const std::string& phase) {
    budget_ = budget_size_ = std::max(1L, n);
    budget_phase_ = phase;
  }
  control::ThumbPdState<double> pd_state_;  // the thumb's force loop (e_{k-1})
  bool touching_ = false;                   // any force yet (before the first closing step none)
  bool lifted_ = false;                     // gravity on: the table no longer supports the object
  // Last evaluated state.
  std::array<ContactEval<double>, kF> contacts_{};
  std::array<bool, kF> sliding_{};
  double residual_ = 0, max_residual_ = 0, cone_ = 0;
  int solves_ = 0;
  std::string lost_;
  double palm_servo_ = 0;
  InHandResult result_;
};

void Simulator::refine(GraspCandidate& c, std::array<Eigen::Vector3d, kF>& t,
                       std::array<Eigen::Vector3d, kF>& n) const {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (int i = 0; i < kF; ++i) o += (t[i] + P_.r * n[i]) / kF;
  std::array<double, kF> beta = c.beta;
  std::array<std::array<double, kMaxPhalanges>, kF> theta{};
  for (int i = 0; i < kF; ++i)
    for (int k = 0; k < fingers_[i].chain.n; ++k) theta[i][k] = c.theta[i][k];
  double tension = c.tension;
  double tau_scale = 1e-6;
  for (int k = 0; k < fingers_[0].chain.n; ++k)
    tau_scale = std::max(tau_scale, std::abs(dorsal_torque(fingers_[0].finger->phalanges[k].dorsal,
                                                           fingers_[0].chain.joint_max[k])));
  ceres::Problem problem;
  for (int i = 0; i < kF; ++i) {
    auto* fn = new PadRefineResidual;
    fn->finger = &fingers_[i];
    fn->phi = s_.phi[i];
    fn->r = P_.r;
    fn->w_mid = opt_.grasp_mid_range_weight;
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PadRefineResidual, 4 + kMaxPhalanges, 3, 1, kMaxPhalanges>(
            fn),
        nullptr, o.data(), &beta[i], theta[i].data());
    const FingerChain& ch = fingers_[i].chain;
    problem.SetParameterLowerBound(&beta[i], 0, ch.base_min);
    problem.SetParameterUpperBound(&beta[i], 0, ch.base_max);
    for (int k = 0; k < ch.n; ++k) {
      problem.SetParameterLowerBound(theta[i].data(), k, ch.joint_min[k]);
      problem.SetParameterUpperBound(theta[i].data(), k, ch.joint_max[k]);
    }
  }
  auto* path = new ThumbPathResidual;
  path->thumb = &fingers_[0];
  path->tau_scale = tau_scale;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<ThumbPathResidual, kMaxPhalanges, kMaxPhalanges, 1>(path),
      nullptr, theta[0].data(), &tension);
  problem.SetParameterLowerBound(&tension, 0, 0.0);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 100;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  for (int i = 0; i < kF; ++i) {
    c.beta[i] = beta[i];
    for (int k = 0; k < fingers_[i].chain.n; ++k) c.theta[i][k] = theta[i][k];
    const auto q = joint_vector(fingers_[i].chain, s_.phi[i], c.beta[i], c.theta[i]);
    pad(fingers_[i].chain, q.data(), t[i], n[i]);
  }
  c.tension = tension;
}

std::vector<GraspCandidate> Simulator::grasp_candidates(std::string& summary) {
  set_palm_row(0);
  const int si = hand_.servo_index(fingers_[0].finger->servo);
  double max_excursion = kNoExcursionLimit;
  if (si >= 0 && hand_.servos[static_cast<size_t>(si)].travel_rad > 0)
    max_excursion = pulley_tendon_m(
        hand_.servos[static_cast<size_t>(si)].travel_rad - opt_.thumb_command_margin_deg * kDeg,
        fingers_[0].finger->tendon_pulley_radius_m);
  const double cos_pad = std::cos(opt_.pad_half_angle_deg * kDeg);
  const double f_set = std::max(1e-3, hand_.control.thumb_force_setpoint_n);

  // Thumb grid: points of its free closing path, evenly spaced in tendon tension between the
  // tension that starts to lift the first joint off its stop and the one that closes them all.
  const FingerModel& th = fingers_[0];
  double t_lo = kNoExcursionLimit, t_hi = 0;
  bool springs = false;
  for (int k = 0; k < th.chain.n; ++k) {
    const Phalanx& ph = th.finger->phalanges[static_cast<size_t>(k)];
    if (!(ph.tendon_moment_arm_m > 0)) continue;
    springs = springs || ph.dorsal.rate_n_per_m > 0;
    t_lo = std::min(t_lo, std::max(0.0, -dorsal_torque(ph.dorsal, th.chain.joint_min[k])) /
                              ph.tendon_moment_arm_m);
    t_hi =
        std::max(t_hi, -dorsal_torque(ph.dorsal, th.chain.joint_max[k]) / ph.tendon_moment_arm_m);
  }
  std::vector<std::array<double, kMaxPhalanges>> thumb_postures;
  std::vector<double> thumb_tension;
  const int nt = std::max(2, opt_.grasp_grid_thumb);
  for (int j = 1; j <= nt; ++j) {
    const double s = double(j) / (nt + 1);
    if (springs && t_hi > t_lo) {
      const double T = t_lo + s * (t_hi - t_lo);
      thumb_postures.push_back(free_path(th, T));
      thumb_tension.push_back(T);
    } else {  // no dorsal springs: any posture is free; spread them over the range
      std::array<double, kMaxPhalanges> q{};
      for (int k = 0; k < th.chain.n; ++k)
        q[k] = th.chain.joint_min[k] + s * (th.chain.joint_max[k] - th.chain.joint_min[k]);
      thumb_postures.push_back(q);
      thumb_tension.push_back(0);
    }
  }
  // Index and middle: the same fraction of every joint's range (their servos set the posture).
  std::vector<double> fractions;
  const int nf = std::max(1, opt_.grasp_grid_fingers);
  for (int j = 1; j <= nf; ++j) fractions.push_back(0.15 + 0.7 * (j - 1) / std::max(1, nf - 1));
  auto norm2 = [](double v, double lo, double hi) {
    const double half = 0.5 * (hi - lo);
    if (!(half > 0)) return 0.0;
    const double d = (v - 0.5 * (hi + lo)) / half;
    return d * d;
  };
  int n_total = 0, n_reach = 0, n_palm = 0, n_pad = 0, n_servo = 0, n_balance = 0;
  std::vector<GraspCandidate> out;
  grasp::FeasibilityOptions fo;
  fo.friction_mu = P_.mu;
  for (size_t it = 0; it < thumb_postures.size(); ++it)
    for (double fi : fractions)
      for (double fm : fractions) {
        GraspCandidate c;
        c.tension = thumb_tension[it];
        c.theta[0] = thumb_postures[it];
        // Every base starts at its unloaded angle: at first touch nothing loads it yet (a grid of
        // base angles would start the grasp off equilibrium); the equilibrium then settles them.
        for (int i = 0; i < kF; ++i) {
          const FingerChain& ch = fingers_[i].chain;
          c.beta[i] = std::clamp(fingers_[i].beta0, ch.base_min, ch.base_max);
          if (i == 0) continue;
          const double f = i == 1 ? fi : fm;
          for (int k = 0; k < ch.n; ++k)
            c.theta[i][k] = ch.joint_min[k] + f * (ch.joint_max[k] - ch.joint_min[k]);
        }
        std::array<Eigen::Vector3d, kF> t, n;
        for (int i = 0; i < kF; ++i) {
          const auto q = joint_vector(fingers_[i].chain, s_.phi[i], c.beta[i], c.theta[i]);
          pad(fingers_[i].chain, q.data(), t[i], n[i]);
        }
        if (opt_.grasp_refine) refine(c, t, n);
        if (springs && opt_.thumb_on_free_path) {  // exactly on the path the solve follows
          c.theta[0] = free_path(th, c.tension);
          const auto q = joint_vector(th.chain, s_.phi[0], c.beta[0], c.theta[0]);
          pad(th.chain, q.data(), t[0], n[0]);
        }
        Eigen::Vector3d centres[2];
        // Placed through the pads with radius r − δ_pre: the real sphere then presses every pad
        // δ_pre into its skin (index and middle commanded that far past first touch).
        const int nc = sphere_through(t[0], t[1], t[2], P_.r - opt_.grasp_preload_m, centres);
        n_total += 2;
        for (int s = 0; s < nc; ++s) {
          const Eigen::Vector3d o = centres[s];
          ++n_reach;
          if (o.z() < P_.r) continue;  // the sphere must clear the palm plane z = 0
          ++n_palm;
          std::array<Eigen::Vector3d, kF> u;
          bool on_pad = true;
          double facing = 0;
          for (int i = 0; i < kF; ++i) {
            u[i] = (o - t[i]).normalized();  // inward normal at the contact
            const double cf = n[i].dot(u[i]);
            on_pad = on_pad && cf >= cos_pad;
            facing += (1 - cf) * (1 - cf);
          }
          if (!on_pad) continue;
          ++n_pad;
          double exc = 0;
          for (int k = 0; k < th.chain.n; ++k)
            exc += th.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m * c.theta[0][k];
          if (exc > max_excursion) continue;
          ++n_servo;
          // Normal forces: the thumb at its setpoint, index and middle any pair on a small
          // grid (from min_force_share to 3× the setpoint, plus the least-squares pair that
          // best cancels the thumb); the grasp exists if for one of them friction closes the
          // wrench within the cones (object rows; the compliant bases settle in the
          // equilibrium of item 3: with β held at this start their rows would over-determine
          // the tangential forces).
          Eigen::Matrix<double, 3, 2> A;
          A << u[1], u[2];
          Eigen::Vector2d fl = A.colPivHouseholderQr().solve(-f_set * u[0]);
          std::vector<Eigen::Vector2d> pairs;
          for (int j = 0; j < 2; ++j) fl[j] = std::max(fl[j], opt_.min_force_share * f_set);
          pairs.push_back(fl);
          const int ng = 6;
          for (int a = 0; a < ng; ++a)
            for (int b2 = 0; b2 < ng; ++b2) {
              const double lo = opt_.min_force_share, hi = 3.0;
              pairs.emplace_back(f_set * (lo + (hi - lo) * a / (ng - 1)),
                                 f_set * (lo + (hi - lo) * b2 / (ng - 1)));
            }
          grasp::Feasibility fz;
          for (const Eigen::Vector2d& pr : pairs) {
            std::vector<grasp::LoadedContact> lc(kF);
            for (int i = 0; i < kF; ++i) {
              lc[static_cast<size_t>(i)].position_m = t[i];
              lc[static_cast<size_t>(i)].normal = u[i];
              lc[static_cast<size_t>(i)].normal_force_n = i == 0 ? f_set : pr[i - 1];
            }
            fz = grasp::wrench_balance(lc, {}, o, fo);
            if (fz.feasible) break;
          }
          if (!fz.feasible) continue;
          ++n_balance;
          c.center = o;
          c.score = opt_.normal_contact_weight * facing;
          for (int i = 0; i < kF; ++i) {
            const FingerChain& ch = fingers_[i].chain;
            c.score += norm2(c.beta[i], ch.base_min, ch.base_max);
            for (int k = 0; k < ch.n; ++k)
              c.score += norm2(c.theta[i][k], ch.joint_min[k], ch.joint_max[k]);
          }
          out.push_back(c);
        }
      }
  std::sort(out.begin(), out.end(),
            [](const GraspCandidate& a, const GraspCandidate& b) { return a.score < b.score; });
  summary =
      std::to_string(n_total) + " candidate placements, " + std::to_string(n_reach) +
      " touch the sphere with all three pads, " + std::to_string(n_palm) + " clear the palm, " +
      std::to_string(n_pad) + " touch within " +
      std::to_string(static_cast<int>(opt_.pad_half_angle_deg)) + " deg of the pad normals, " +
      std::to_string(n_servo) + " leave the thumb servo its margin, " + std::to_string(n_balance) +
      " are balanced within the friction cones (mu " + std::to_string(P_.mu).substr(0, 4) + ")";
  return out;
}

// Stage G from one candidate: touch, close the thumb by its force loop with the object
// supported (no weight), then lift (weight on) and settle. Friction acts from the first touch:
// each pad sticks to the material point it touched (the grasp is an equilibrium with tangential
// forces inside the cones). False when the object is lost.
bool Simulator::try_grasp(const GraspCandidate& c) {
  set_budget(grasp_budget_left_, "in stage G");
  s_ = Instant{};
  set_palm_row(0);
  x_.fill(0);
  for (int j = 0; j < 3; ++j) x_[j] = c.center[j];
  for (int i = 0; i < kF; ++i) {
    const FingerChain& ch = fingers_[i].chain;
    x_[6 + i] = c.beta[i];
    s_.theta[i] = c.theta[i];
    result_.grasp.q[i] = {};
    result_.grasp.q[i][0] = s_.phi[i];
    result_.grasp.q[i][1] = c.beta[i];
    for (int k = 0; k < ch.n; ++k) {
      result_.grasp.q[i][2 + k] = c.theta[i][k];
      x_[kTheta(i) + k] = c.theta[i][k];
    }
    // Index and middle are held at their posture until stage G's preload is in (their servos
    // wind past first touch); then, with passive_fingers, release_fingers frees their joints.
    s_.pinned[i] = true;
    s_.pinned_theta[i] = c.theta[i];
    const auto q = joint_vector(ch, s_.phi[i], c.beta[i], c.theta[i]);
    Eigen::Vector3d t, n, bp, ba;
    pad(ch, q.data(), t, n);
    s_.anchor_body[i] = P_.r * (t - c.center).normalized();
    base_axis(ch, s_.phi[i], bp, ba);
    fingers_[i].lever_m = std::max(1e-3, (t - bp).norm());
  }
  result_.grasp.center_m = c.center;
  double gap = 0;
  for (int i = 0; i < kF; ++i) {
    const auto q = joint_vector(fingers_[i].chain, s_.phi[i], c.beta[i], c.theta[i]);
    Eigen::Vector3d t, n;
    pad(fingers_[i].chain, q.data(), t, n);
    gap = std::max(gap, std::abs((t - c.center).norm() - P_.r));
  }
  result_.grasp.residual_m = gap;
  // Thumb command: tendon excursion from the extended finger, Σ r_j θ_j, over the pulley radius.
  const FingerModel& th = fingers_[0];
  const double rp = th.finger->tendon_pulley_radius_m;
  double e0 = 0, emin = 0, emax = 0;
  for (int k = 0; k < th.chain.n; ++k) {
    const double rk = th.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m;
    e0 += rk * s_.theta[0][k];
    emin += rk * th.chain.joint_min[k];
    emax += rk * th.chain.joint_max[k];
  }
  x_[kTens(0)] = c.tension;
  s_.excursion[0] = e0;
  s_.pinned[0] = opt_.thumb_on_free_path;
  s_.pinned_tension[0] = c.tension;
  u_ = pulley_angle_rad(e0, rp);
  u_min_ = pulley_angle_rad(emin, rp);
  u_max_ = pulley_angle_rad(emax, rp);
  const int si = hand_.servo_index(th.finger->servo);
  if (si >= 0 && hand_.servos[static_cast<size_t>(si)].travel_rad > 0)
    u_max_ = std::min(u_max_, hand_.servos[static_cast<size_t>(si)].travel_rad);
  pd_state_ = {};
  touching_ = false;
  lifted_ = false;
  sliding_.fill(false);
  max_residual_ = 0;
  P_.k_t = opt_.skin_shear_ratio * opt_.skin_normal_stiffness_n_per_m;
  s_.gravity_force.setZero();
  // The pads were placed on a sphere δ_pre smaller than the object (grasp_candidates): index
  // and middle press δ_pre past first touch. The compression is ramped in so each solve starts
  // near its equilibrium (the soft compliant bases swing while it builds up).
  bool ok = true;
  const int ramp = opt_.grasp_preload_m > 0 ? 20 : 0;
  for (int k = 0; ok && k <= ramp; ++k) {
    P_.delta_offset = opt_.grasp_preload_m * (1.0 - double(k) / std::max(1, ramp));
    if (k > 0) ok = solve();
  }
  P_.delta_offset = 0;
  touching_ = true;
  evaluate_state();
  // A tripod whose preload leaves one pad unloaded (the other two squeeze the object away from
  // it, their soft bases swinging) is a two-finger pinch, free to spin about the pinch axis.
  for (int i = 0; ok && i < kF; ++i)
    if (!(contacts_[i].delta > 0)) {
      lost_ = "contact of " + fingers_[i].finger->name + " opened under the preload";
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
    s_.gravity_force = weight * (double(k) / kLiftRamp);
    lifted_ = k == kLiftRamp;
    ok = solve() && settle_thumb_force();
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
  const EquilibriumResidual fn = residual_function();
  for (int i = 1; i < kF; ++i) {
    const FingerModel& fm = fingers_[i];
    s_.pinned[i] = false;
    double e = 0;
    for (int k = 0; k < fm.chain.n; ++k)
      e += fm.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m * s_.theta[i][k];
    s_.excursion[i] = e;
    x_[kTens(i)] = 0;
  }
  std::array<double, kEqVars> res{};
  fn(x_.data(), res.data());
  for (int i = 1; i < kF; ++i) {
    const FingerModel& fm = fingers_[i];
    double num = 0, den = 0;
    for (int k = 0; k < fm.chain.n; ++k) {
      const double rk = fm.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m;
      num -= rk * res[static_cast<size_t>(kTheta(i) + k)] * fm.lever_m;
      den += rk * rk;
    }
    x_[kTens(i)] = den > 0 ? std::max(0.0, num / den) : 0;
  }
  if (solve()) return true;
  return relax();
}

bool Simulator::solve_fixed_anchors(const std::array<double, kEqVars>* x_prev,
                                    double damping_scale) {
  EquilibriumResidual* fn = new EquilibriumResidual(residual_function());
  fn->x_prev = x_prev;
  fn->damping_scale = damping_scale;
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<EquilibriumResidual, kEqVars, kEqVars>(fn), nullptr,
      x_.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-20;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  // Stop once the residual is far below the accepted tolerance: LM would otherwise spend as many
  // iterations again polishing round-off (≈ 12 to converge, then ≈ 20 rejected or tiny steps).
  struct EnoughCallback : ceres::IterationCallback {
    double cost = 0;
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
      return it.cost <= cost ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
    }
  } enough;
  const double r_stop = 1e-3 * opt_.residual_tolerance_n;  // 1e-11 N
  enough.cost = 0.5 * r_stop * r_stop;
  so.callbacks.push_back(&enough);
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  ++solves_;
  --budget_;
  // Fold the rotation increment into the orientation so w stays 0 between solves.
  const double w[3] = {x_[3], x_[4], x_[5]};
  double rm[9];
  ceres::AngleAxisToRotationMatrix(w, ceres::ColumnMajorAdapter3x3(rm));
  const Eigen::Map<const Eigen::Matrix3d> dr(rm);
  s_.orientation = (dr * s_.orientation).eval();
  x_[3] = x_[4] = x_[5] = 0;
  // Joints are unknowns of the solve: keep the posture record in step with them.
  for (int i = 0; i < kF; ++i)
    for (int k = 0; k < fingers_[i].chain.n; ++k) s_.theta[i][k] = x_[kTheta(i) + k];
  evaluate_state();
  return residual_ <= opt_.residual_tolerance_n;
}

EquilibriumResidual Simulator::residual_function() const {
  EquilibriumResidual fn;
  fn.fingers = &fingers_;
  fn.s = &s_;
  fn.P = &P_;
  for (int i = 0; i < kF; ++i)
    base_axis(fingers_[i].chain, s_.phi[i], fn.axis_point[i], fn.axis_dir[i]);
  return fn;
}

void Simulator::evaluate_state() {
  const EquilibriumResidual fn = residual_function();
  std::array<double, kEqVars> res{};
  fn(x_.data(), res.data());
  residual_ = Eigen::Map<Eigen::Matrix<double, kEqVars, 1>>(res.data()).norm();
  const Eigen::Vector3d o(x_[0], x_[1], x_[2]);
  const double w0[3] = {0, 0, 0};
  cone_ = 0;
  for (int i = 0; i < kF; ++i) {
    const auto q = joint_vector(fingers_[i].chain, s_.phi[i], x_[6 + i], s_.theta[i]);
    Eigen::Vector3d t, n;
    pad(fingers_[i].chain, q.data(), t, n);
    contacts_[i] = eval_contact(P_, o, w0, s_.orientation, s_.anchor_body[i], t);
    if (contacts_[i].f_n > 0)
      cone_ = std::max(cone_, contacts_[i].f_t.norm() / (P_.mu * contacts_[i].f_n));
  }
}

void Simulator::update_sliding_anchors() {
  // Sliding contacts: the anchor follows the pad so that the tangential spring sits exactly on
  // the cone (the path memory of Coulomb friction).
  const Eigen::Vector3d o(x_[0], x_[1], x_[2]);
  for (int i = 0; i < kF; ++i) {
    const ContactEval<double>& c = contacts_[i];
    if (!c.saturated || !(c.f_n > 0)) continue;
    sliding_[i] = true;
    const Eigen::Vector3d s_t_new = c.f_t / P_.k_t;
    const Eigen::Vector3d a = o + P_.r * (c.point - s_t_new - o).normalized();
    s_.anchor_body[i] = s_.orientation.transpose() * (a - o);
  }
}

// Past a limit point of the equilibrium path (a snap: e.g. a compliant base leaving its stop)
// the next equilibrium is not near the last one. It is found by pseudo-time steps of overdamped
// motion, each a well-posed solve with viscous terms (EquilibriumResidual::x_prev), sliding
// anchors updated after each, until the state stops moving; then an equilibrium solve.
bool Simulator::relax() {
  const std::array<double, kEqVars> start = x_;
  for (int it = 0; it < 400; ++it) {
    if (out_of_budget()) return false;
    const std::array<double, kEqVars> prev = x_;
    // Backward-Euler steps whose size grows while the motion settles (damping ×0.8 per step,
    // down to 10⁻⁴ of the skin's stiffness), so the end converges like an equilibrium solve.
    solve_fixed_anchors(&prev, std::max(1e-4, std::pow(0.8, it)));
    update_sliding_anchors();
    // The force loop keeps running while the grasp moves: one PD command update per pseudo-time
    // step (without it the thumb is held and the grasp only loosens).
    if (touching_) {
      u_ = std::clamp(u_ + pd_increment(), u_min_, u_max_);
      apply_thumb_command();
    }
    double move = 0;
    for (int j = 0; j < 3; ++j) move = std::max(move, std::abs(x_[j] - prev[j]));
    for (int i = 0; i < kF; ++i)
      move = std::max(move, std::abs(x_[6 + i] - prev[6 + i]) * fingers_[i].lever_m);
    if (lifted_)
      for (int i = 0; i < kF; ++i)
        if (!(contacts_[i].delta > 0)) {
          lost_ = "contact of " + fingers_[i].finger->name + " opened after a snap (" +
                  base_motion(start) + ")";
          return false;
        }
    if (move < 1e-9) break;
  }
  const bool ok = solve();
  if (ok) ++snaps_;
  return ok;
}

// How the compliant bases moved since `from` (a snap's report): "base angles thumb -7.8 deg ->
// -18.6 deg (on its stop), …" — which base swung and which reached a stop plate.
std::string Simulator::base_motion(const std::array<double, kEqVars>& from) const {
  std::string out = "base angles";
  char buf[96];
  for (int i = 0; i < kF; ++i) {
    const FingerChain& ch = fingers_[i].chain;
    const double b = x_[6 + i];
    const bool stop = b <= ch.base_min + 1e-9 || b >= ch.base_max - 1e-9;
    std::snprintf(buf, sizeof buf, "%s %s %.1f deg -> %.1f deg%s", i ? "," : "",
                  fingers_[i].finger->name.c_str(), from[6 + i] / kDeg, b / kDeg,
                  stop ? " (on its stop)" : "");
    out += buf;
  }
  return out;
}

bool Simulator::solve() {
  if (out_of_budget()) return false;
  if (!solve_fixed_anchors()) {
    lost_ = "no equilibrium (residual " + std::to_string(residual_) + " N)";
    return false;
  }
  max_residual_ = std::max(max_residual_, residual_);
  // Once lifted, the object is held by the three contacts only: an open one drops it.
  for (int i = 0; i < kF; ++i)
    if (lifted_ && !(contacts_[i].delta > 0)) {
      lost_ = "contact of " + fingers_[i].finger->name + " opened";
      return false;
    }
  update_sliding_anchors();
  return true;
}

// Continuation from the current equilibrium to the one at parameter value `to`: `set` applies a
// value (palm row or thumb command), in `parts` solves of equal size. A failed solve is retried
// from the last equilibrium with the increment halved (down to 1/64): LM started too far from
// the next equilibrium can stall where contacts switch between sticking and sliding.
template <typename Set>
bool Simulator::continuation(double from, double to, int parts, Set set) {
  double step = (to - from) / std::max(1, parts);
  const double min_step = step / 64;
  double at = from;
  while (std::abs(to - at) > 1e-15 * std::max(1.0, std::abs(to))) {
    const double next = std::abs(to - at) <= std::abs(step) ? to : at + step;
    const Instant s_keep = s_;
    const std::array<double, kEqVars> x_keep = x_;
    const std::array<bool, kF> slide_keep = sliding_;
    set(next);
    if (solve()) {
      at = next;
      continue;
    }
    const std::string why = lost_;
    s_ = s_keep;
    x_ = x_keep;
    sliding_ = slide_keep;
    set(at);
    if (budget_ <= 0) {
      evaluate_state();
      return false;
    }
    if (std::abs(step) <= std::abs(min_step) * (1 + 1e-9)) {
      set(next);
      if (relax()) {  // a snap: the path has no nearby equilibrium
        at = next;
        continue;
      }
      s_ = s_keep;
      x_ = x_keep;
      sliding_ = slide_keep;
      set(at);
      evaluate_state();
      lost_ = why + "; " + lost_;
      return false;
    }
    step *= 0.5;
  }
  return true;
}

bool Simulator::move_palm_to(double row) {
  // Frame angles change by at most continuation_increment per solve: a contact compressed by
  // a fraction of a millimetre must not be stepped over (a degree of frame rotation moves the
  // index pad ≈ 1.7 mm).
  const std::array<double, kF> phi0 = s_.phi;
  const double start = palm_row_;
  set_palm_row(row);
  double dphi = 0;
  for (int i = 0; i < kF; ++i) dphi = std::max(dphi, std::abs(s_.phi[i] - phi0[i]));
  set_palm_row(start);
  const int parts = static_cast<int>(std::ceil(dphi / (opt_.continuation_increment_deg * kDeg)));
  return continuation(start, row, parts, [this](double r) { set_palm_row(r); });
}

bool Simulator::move_thumb_to(double target) {
  target = std::clamp(target, u_min_, u_max_);
  const int parts =
      static_cast<int>(std::ceil(std::abs(target - u_) / (opt_.continuation_increment_deg * kDeg)));
  return continuation(u_, target, parts, [this](double u) {
    u_ = u;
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
  double u_prev = u_, f_prev = 0;
  for (int it = 0; it < 200; ++it) {
    const double f = sensed_force_n(hand_, sensor, contacts_[0].f_n, opt_);
    const double e = f_set - f;
    if (std::abs(e) <= opt_.force_settle_tolerance * f_set) return true;
    if (it > 0 && std::abs(u_ - u_prev) > 1e-12) {
      const double gn = (f - f_prev) / (u_ - u_prev);
      if (gn > 0) g = gn;
    }
    const double du = g > 0 ? std::clamp(e / g, -cap, cap) : std::copysign(0.05 * kDeg, e);
    u_prev = u_;
    f_prev = f;
    if ((du > 0 && u_ >= u_max_) || (du < 0 && u_ <= u_min_)) {
      lost_ = "thumb command at its limit before the force setpoint was reached";
      return false;
    }
    if (!move_thumb_to(u_ + du)) return false;
  }
  lost_ = "thumb force loop did not settle at its setpoint";
  return false;
}

// One period of the thumb's discrete PD force loop (item 4), then the new equilibrium.
double Simulator::pd_increment() {
  const double sensed =
      sensed_force_n(hand_, fingers_[0].finger->sensor, touching_ ? contacts_[0].f_n : 0.0, opt_);
  // The hand's law in deg per N (model/control/thumb_pd.hpp), the increment in radians.
  return control::thumb_pd_step(control::thumb_pd_from_control(hand_.control), sensed, pd_state_) *
         kDeg;
}

bool Simulator::pd_period() {
  const double du = pd_increment();
  touching_ = true;
  return move_thumb_to(u_ + du);
}

InHandStep Simulator::record(int step) const {
  InHandStep st;
  st.step = step;
  st.palm_servo_rad = palm_servo_;
  st.palm_fraction =
      table_.rows.back().servo_angle_rad > 0 ? palm_servo_ / table_.rows.back().servo_angle_rad : 0;
  st.center_m = Eigen::Vector3d(x_[0], x_[1], x_[2]);
  st.thumb_frame_rad = s_.phi[0];
  st.index_frame_rad = s_.phi[1];
  for (int i = 0; i < kF; ++i) {
    InHandFingerState& f = st.fingers[i];
    f.contact_point_m = contacts_[i].point;
    f.force_n = contacts_[i].force;
    f.normal_force_n = contacts_[i].f_n;
    f.tangential_force_n = contacts_[i].f_t.norm();
    f.sliding = sliding_[i];
    f.base_angle_rad = x_[6 + i];
    f.frame_angle_rad = s_.phi[i];
    f.joint_angles_rad = s_.theta[i];
    f.underactuated = !s_.pinned[i];
    f.tendon_tension_n = f.underactuated || i == 0 ? x_[kTens(i)] : 0.0;
  }
  st.thumb_command_rad = u_;
  st.thumb_sensed_force_n =
      sensed_force_n(hand_, fingers_[0].finger->sensor, contacts_[0].f_n, opt_);
  st.force_held = std::abs(st.thumb_sensed_force_n - hand_.control.thumb_force_setpoint_n) <=
                  0.05 * hand_.control.thumb_force_setpoint_n;
  st.residual_n = residual_;
  st.max_cone_ratio = cone_;
  return st;
}

InHandResult Simulator::run() {
  result_.object = obj_;
  // Item 1: candidates nearest mid-range first; the first that survives stage G (closing and
  // lift-off) is the grasp.
  std::string summary;
  const std::vector<GraspCandidate> cands = grasp_candidates(summary);
  if (cands.empty())
    throw std::invalid_argument("no tripod fingertip grasp of a " +
                                std::to_string(obj_.diameter_m * 1e3).substr(0, 5) +
                                " mm sphere with the palm adducted: " + summary);
  bool ok = false;
  std::string reasons;
  const int attempts =
      std::min<int>(static_cast<int>(cands.size()), std::max(1, opt_.grasp_attempts));
  grasp_budget_left_ = opt_.solve_budget / 2;
  int tried = 0;
  for (; tried < attempts && !ok && grasp_budget_left_ > 0; ++tried) {
    const int before = solves_;
    ok = try_grasp(cands[static_cast<size_t>(tried)]);
    grasp_budget_left_ -= solves_ - before;
    if (!ok) reasons += (reasons.empty() ? "" : "; ") + lost_;
  }
  if (!ok)
    throw std::invalid_argument(summary + "; the " + std::to_string(tried) +
                                " nearest mid-range tried lost the object while closing or "
                                "lifting (" +
                                reasons + ")");
  build_table();
  set_budget(opt_.solve_budget, "while the palm opened");
  const Eigen::Vector3d p0(x_[0], x_[1], x_[2]);
  const Eigen::Matrix3d r0 = s_.orientation;
  auto finish = [&](InHandStep st) {
    const Eigen::Vector3d p(x_[0], x_[1], x_[2]);
    st.translation_m = p - p0;
    st.translation_norm_m = st.translation_m.norm();
    st.rotation_rad = twist_about_z(s_.orientation * r0.transpose());
    return st;
  };
  result_.steps.push_back(finish(record(0)));
  for (int n = 1; ok && n <= opt_.steps; ++n) {
    sliding_.fill(false);
    for (int sub = 1; ok && sub <= opt_.substeps; ++sub) {
      ok = move_palm_to((n - 1) * opt_.substeps + sub);
      for (int k = 0; ok && k < opt_.pd_periods; ++k) ok = pd_period();
    }
    if (ok) result_.steps.push_back(finish(record(n)));
  }
  result_.completed = ok;
  result_.lost_reason = ok ? "" : lost_;
  if (!result_.steps.empty()) {
    result_.rotation_rad = result_.steps.back().rotation_rad;
    result_.translation_m = result_.steps.back().translation_m;
    result_.translation_norm_m = result_.steps.back().translation_norm_m;
  }
  result_.max_residual_n = max_residual_;
  result_.solves = solves_;
  result_.snaps = snaps_;
  return result_;
}

}  // namespace

double sensed_force_n(const Hand& hand, const std::string& sensor, double force_n,
                      const InHandOptions& options) {
  const int si = hand.sensor_index(sensor);
  if (si < 0) return force_n;  // no sensor model: the true force
  const SensorFrontEnd& fe = hand.sensors[static_cast<size_t>(si)].front_end;
  const double gain = std::abs(fe.v_ref_v) * fe.feedback_resistance_ohm;  // V per S
  if (!(gain > 0) || !(fe.adc_reference_v > 0) || fe.adc_bits < 1 ||
      !(options.sensor_sensitivity_us_per_n > 0))
    return force_n;
  // Conductance ∝ force (FlexiForce), |V_out| = G·|V_ref|·R_F, ADC code rounded and clamped.
  const double full = std::ldexp(1.0, fe.adc_bits) - 1;
  const double g_s = options.sensor_sensitivity_us_per_n * 1e-6 * std::max(0.0, force_n);
  const double code = std::clamp(std::round(g_s * gain / fe.adc_reference_v * full), 0.0, full);
  return code / full * fe.adc_reference_v / gain / (options.sensor_sensitivity_us_per_n * 1e-6);
}

InHandResult simulate_inhand(const Hand& hand, const InHandObject& object,
                             const InHandOptions& options) {
  if (!(object.diameter_m > 0)) throw std::invalid_argument("object diameter must be > 0");
  if (!(object.mass_kg > 0)) throw std::invalid_argument("object mass must be > 0");
  if (options.steps < 1) throw std::invalid_argument("steps must be >= 1");
  if (!(options.palm_travel_fraction >= 0 && options.palm_travel_fraction <= 1))
    throw std::invalid_argument("palm travel fraction must lie in [0, 1]");
  if (options.substeps < 1 || options.pd_periods < 0 || options.grasp_periods < 1)
    throw std::invalid_argument("substeps and grasp periods must be >= 1, PD periods >= 0");
  if (hand.fingers.size() < static_cast<size_t>(kF))
    throw std::invalid_argument("in-hand rotation needs thumb, index and middle (3 fingers)");
  if (!(options.grasp_preload_m >= 0 && options.grasp_preload_m < 0.5 * object.diameter_m))
    throw std::invalid_argument("grasp preload must lie in [0, object radius)");
  if (!(options.gravity_direction.norm() > 0))
    throw std::invalid_argument("gravity direction must be non-zero");
  Simulator sim(hand, object, options);
  return sim.run();
}

std::vector<Table3Object> table3_objects() {
  // Table III: bell pepper, apple, sphere (Sec. IV.B).
  return {{"bell pepper", {0.065, 0.011}, 25.1, 5.66},
          {"apple", {0.075, 0.024}, 18.8, 12.4},
          {"sphere", {0.100, 0.100}, 13.0, 15.2}};
}

std::vector<InHandTableRow> inhand_table3(const Hand& hand, const InHandOptions& options) {
  std::vector<InHandTableRow> out;
  for (const Table3Object& t : table3_objects()) {
    InHandTableRow row;
    row.name = t.name;
    row.object = t.object;
    row.paper_rotation_rad = t.paper_rotation_deg * kDeg;
    row.paper_translation_m = t.paper_translation_mm * 1e-3;
    try {
      const InHandResult r = simulate_inhand(hand, t.object, options);
      row.simulated = !r.steps.empty();
      row.completed = r.completed;
      row.rotation_rad = r.rotation_rad;
      row.translation_m = r.translation_norm_m;
      row.max_residual_n = r.max_residual_n;
      row.steps = r.steps;
      if (!r.completed && !r.steps.empty()) {
        // Say how far the palm got: the figures are those of the last equilibrium.
        char buf[96];
        std::snprintf(buf, sizeof buf, "grasp held to palm fraction %.2f, lost before %.2f: ",
                      r.steps.back().palm_fraction,
                      std::min(1.0, r.steps.back().palm_fraction + 1.0 / options.steps));
        row.note = buf + r.lost_reason;
      } else {
        row.note = r.lost_reason;
      }
    } catch (const std::exception& e) {
      row.note = e.what();
    }
    out.push_back(row);
  }
  return out;
}

}  // namespace foldhand::model::inhand
