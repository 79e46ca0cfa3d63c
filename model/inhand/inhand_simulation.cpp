// Quasi-static in-hand rotation (Sec. III.C, Eq. 10–12). The model is described in the header and
// in model/inhand/README.md; this file follows its numbered items.
#include "model/inhand/inhand_simulation.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/kinematics/jacobian.hpp"
#include "model/palm/palm_table.hpp"
#include "model/solvers/jet_nlp.hpp"
#include "model/statics/dorsal_spring.hpp"

namespace foldhand::model::inhand {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kF = kInHandFingers;
// x = [p, rotation increment w, β_1..3, thumb θ_1..n (padded to kMaxPhalanges), tendon T].
constexpr int kThumbTheta = 6 + kF;
constexpr int kTension = kThumbTheta + kMaxPhalanges;
constexpr int kEqVars = kTension + 1;
constexpr int kGraspVars = 6 + kF * kMaxPhalanges + kF + 1;

// Everything the equilibrium of one instant needs that does not change within a solve.
struct FingerModel {
  const Finger* finger = nullptr;
  FingerChain chain;
  double k_beta = 0, beta0 = 0;
  double lever_m = 0.1;  // base-to-pad distance at the grasp: scales the base residual to N
};

struct Instant {
  double thumb_excursion = 0;    // tendon length pulled in by the thumb servo, r_p·u
  std::array<double, kF> phi{};  // metacarpal frame angles
  std::array<std::array<double, kMaxPhalanges>, kF> theta{};  // flexion
  std::array<Eigen::Vector3d, kF> anchor_body;                // a_i − o in the object frame
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  // object frame at w = 0
  Eigen::Vector3d gravity_force = Eigen::Vector3d::Zero();    // m g ĝ
};

struct Params {
  double r = 0, k_n = 0, k_t = 0, k_stop = 0, k_joint_stop = 0, mu = 0;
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
};

template <typename T>
ContactEval<T> eval_contact(const Params& P, const Vec3<T>& o, const T* w,
                            const Eigen::Matrix3d& orientation, const Eigen::Vector3d& anchor_body,
                            const Vec3<T>& t) {
  ContactEval<T> e;
  e.pad = t;
  const Vec3<T> d = t - o;
  const T dist = d.norm();
  e.outward = d / dist;
  e.point = o + e.outward * T(P.r);  // Eq. 10: ‖c − o‖ = r exactly
  e.delta = T(P.r) - dist;
  e.f_n = T(0);
  e.f_t = Vec3<T>::Zero();
  e.force = Vec3<T>::Zero();
  if (e.delta >= T(0)) {
    e.f_n = T(P.k_n) * e.delta;
    const Eigen::Vector3d a_ref = orientation * anchor_body;
    const T a_ref_t[3] = {T(a_ref.x()), T(a_ref.y()), T(a_ref.z())};
    T a_rot[3];
    ceres::AngleAxisRotatePoint(w, a_ref_t, a_rot);
    const Vec3<T> a = o + Vec3<T>(a_rot[0], a_rot[1], a_rot[2]);
    const Vec3<T> s = t - a;
    const Vec3<T> s_t = s - e.outward * s.dot(e.outward);
    e.f_t = s_t * T(P.k_t);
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

  template <typename T>
  bool operator()(const T* x, T* res) const {
    const Vec3<T> o(x[0], x[1], x[2]);
    const T* w = x + 3;
    Vec3<T> force = s->gravity_force.cast<T>();
    Vec3<T> moment = Vec3<T>::Zero();
    for (int i = 0; i < kF; ++i) {
      const FingerModel& fm = (*fingers)[i];
      auto q = joint_vector(fm.chain, s->phi[i], x[6 + i], s->theta[i]);
      if (i == 0)
        for (int k = 0; k < fm.chain.n; ++k) q[2 + k] = x[kThumbTheta + k];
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
      if (i == 0) {
        // Underactuated thumb (MODEL-NOTES §2, J_cᵀ f = τ): at each joint the tendon torque T r_j
        // and the dorsal spring balance the pad's reaction; the servo fixes the tendon length.
        T excursion = T(0);
        for (int k = 0; k < kMaxPhalanges; ++k) {
          if (k >= fm.chain.n) {
            res[kThumbTheta + k] = x[kThumbTheta + k];
            continue;
          }
          const Phalanx& ph = fm.finger->phalanges[static_cast<size_t>(k)];
          const T th = x[kThumbTheta + k];
          const Vec3<T> axis = pose.rotation[k].col(0);
          T tj = x[kTension] * T(ph.tendon_moment_arm_m) + dorsal_torque(ph.dorsal, th);
          tj += axis.dot((t - pose.joint[k]).cross(-c.force));
          tj += stop_torque(P->k_joint_stop, fm.chain.joint_min[k], fm.chain.joint_max[k], th);
          res[kThumbTheta + k] = tj / T(fm.lever_m);
          excursion += T(ph.tendon_moment_arm_m) * th;
        }
        res[kTension] = (excursion - T(s->thumb_excursion)) * T(P->k_n);
      }
    }
    for (int j = 0; j < 3; ++j) {
      res[j] = force[j];
      res[3 + j] = moment[j] / T(P->r);
    }
    return true;
  }
};

// Item 1: the grasp. Variables x = [o, β_1..3, θ (all fingers), λ_1..3]. Constraints:
//   ‖t_i − o‖ = r                                   (Eq. 10: pads on the sphere)         3
//   a_i·((t_i − b_i) × f_i u_i) = k_β (β_i − β_0)   (bases balanced at the squeeze)      3
//   Σ λ_i u_i = 0, Σ λ_i = 1, λ_i ≥ λ_min           (squeeze balanced without friction)  4
//   o_z ≥ r                                          (clear of the palm plane z = 0)      1
//   n_i·u_i ≥ cos(pad half-angle)                    (the contact is on the pad)          3
// with u_i = (o − t_i)/r the inward normal and f_i = F_set λ_i/λ_1 the squeeze forces (thumb at
// its setpoint). Objective: Σ (normalised distance from mid-range)² + w Σ (1 − n_i·u_i)²
// (closest to normal contact, Sec. III.C).
struct GraspNlp {
  const std::array<FingerModel, kF>* fingers;
  std::array<double, kF> phi{};
  double r = 0, f_set = 0, cos_pad = 0, w_normal = 0;
  std::array<Eigen::Vector3d, kF> axis_point, axis_dir;
  int nv = 6;

  int nt = 0;  // thumb joints

  // Equalities first: sphere (kF), bases (kF), balance (3), Σλ (1), thumb free closing (nt);
  // then the inequalities: palm plane (1), pad facing (kF).
  int num_equalities() const { return 3 * kF + 4 + nt; }
  int num_variables() const { return nv; }
  int num_constraints() const { return num_equalities() + 1 + kF + 2; }
  double cos_close = 0;
  double max_excursion = kNoBound;  // thumb tendon excursion the servo can reach, with margin

  template <typename T>
  void evaluate(const T* x, T* f, T* g) const {
    const Vec3<T> o(x[0], x[1], x[2]);
    T obj = T(0);
    int off = 6;
    const int lam = nv - kF - 1;
    const T tension = x[nv - 1];
    const int eq = num_equalities();
    Vec3<T> balance = Vec3<T>::Zero();
    T lam_sum = T(0);
    for (int i = 0; i < kF; ++i) {
      const FingerModel& fm = (*fingers)[i];
      const FingerChain& c = fm.chain;
      std::array<T, kMaxDofs> q{};
      for (auto& v : q) v = T(0);
      q[0] = T(phi[i]);
      q[1] = x[3 + i];
      const double bh = 0.5 * (c.base_max - c.base_min);
      if (bh > 0) {
        const T v = (x[3 + i] - T(fm.beta0)) / T(bh);
        obj += v * v;
      }
      for (int k = 0; k < c.n; ++k) {
        q[2 + k] = x[off + k];
        const double mid = 0.5 * (c.joint_max[k] + c.joint_min[k]);
        const double half = 0.5 * (c.joint_max[k] - c.joint_min[k]);
        if (half > 0) {
          const T v = (x[off + k] - T(mid)) / T(half);
          obj += v * v;
        }
      }
      off += c.n;
      Vec3<T> t, n;
      pad(c, q.data(), t, n);
      const Vec3<T> d = o - t;
      const T dist = d.norm();
      const Vec3<T> u = d / dist;
      g[i] = (dist - T(r)) / T(r);
      const T force = T(f_set) * x[lam + i] / x[lam];
      const T tau = axis_dir[i].cast<T>().dot((t - axis_point[i].cast<T>()).cross(u * force));
      g[kF + i] = (tau - T(fm.k_beta) * (x[3 + i] - T(fm.beta0))) / T(f_set * r);
      if (i == 0) {
        // The thumb reaches the sphere along its free closing path (Sec. III.A): before contact
        // the tendon torque balances the dorsal springs at every joint.
        for (int k = 0; k < c.n; ++k) {
          const Phalanx& ph = fm.finger->phalanges[static_cast<size_t>(k)];
          g[3 * kF + 4 + k] =
              (tension * T(ph.tendon_moment_arm_m) + dorsal_torque(ph.dorsal, q[2 + k])) /
              T(f_set * r);
        }
        // Pulling the tendon further moves the pad along the free path, dθ_j ∝ −r_j/τ_d'(θ_j);
        // that motion must press into the sphere or the thumb cannot control its force.
        constexpr double h = 1e-6;
        std::array<T, kMaxDofs> q2 = q;
        for (int k = 0; k < c.n; ++k) {
          const Phalanx& ph = fm.finger->phalanges[static_cast<size_t>(k)];
          const T kd =
              (dorsal_torque(ph.dorsal, q[2 + k] + T(h)) - dorsal_torque(ph.dorsal, q[2 + k])) /
              T(h);
          q2[2 + k] = q[2 + k] - T(h * ph.tendon_moment_arm_m) / kd;
        }
        Vec3<T> t2, n2;
        pad(c, q2.data(), t2, n2);
        const Vec3<T> v = t2 - t;
        g[num_constraints() - 2] = v.dot(u) / v.norm() - T(cos_close);
        T exc = T(0);
        for (int k = 0; k < c.n; ++k)
          exc += T(fm.finger->phalanges[static_cast<size_t>(k)].tendon_moment_arm_m) * q[2 + k];
        g[num_constraints() - 1] = (T(max_excursion) - exc) / T(r);
      }
      const T facing = n.dot(u);
      g[eq + 1 + i] = facing - T(cos_pad);
      obj += T(w_normal) * (T(1) - facing) * (T(1) - facing);
      balance += u * x[lam + i];
      lam_sum += x[lam + i];
    }
    for (int j = 0; j < 3; ++j) g[2 * kF + j] = balance[j];
    g[3 * kF] = lam_sum - T(1);
    g[eq] = (o.z() - T(r)) / T(r);
    *f = obj;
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
    table_ = palm_fold_table(hand, opt.steps * opt.substeps + 1);
  }

  InHandResult run();

 private:
  void set_palm_row(int row) {
    for (int i = 0; i < kF; ++i)
      s_.phi[i] = table_.rows[static_cast<size_t>(row)]
                      .frame_angles_rad[static_cast<size_t>(fingers_[i].chain.frame)];
  }
  void grasp();
  bool solve();  // equilibrium with stick/slip (item 2–3); false when the grasp is lost
  bool solve_fixed_anchors();
  void evaluate_state();
  bool pd_period();
  void apply_thumb_command() {
    s_.thumb_excursion = fingers_[0].finger->tendon_pulley_radius_m * u_;
  }
  InHandStep record(int step, int row) const;

  const Hand& hand_;
  InHandObject obj_;
  InHandOptions opt_;
  std::array<FingerModel, kF> fingers_;
  Params P_;
  PalmTable table_;
  Instant s_;
  std::array<double, kEqVars> x_{};                // p, w (always 0 between solves), β
  double u0_ = 0, u_ = 0, u_min_ = 0, u_max_ = 0;  // thumb servo angle (rad)
  double e_prev_ = 0;
  bool have_e_prev_ = false;
  bool touching_ = false;  // any force yet (before the first closing step none)
  bool lifted_ = false;    // gravity on: the table no longer supports the object
  // Last evaluated state.
  std::array<ContactEval<double>, kF> contacts_{};
  std::array<bool, kF> sliding_{};
  double residual_ = 0, max_residual_ = 0, cone_ = 0;
  int solves_ = 0;
  std::string lost_;
  InHandResult result_;
};

void Simulator::grasp() {
  set_palm_row(0);
  GraspNlp nlp;
  nlp.fingers = &fingers_;
  nlp.phi = s_.phi;
  nlp.r = P_.r;
  nlp.f_set = std::max(1e-3, hand_.control.thumb_force_setpoint_n);
  nlp.cos_pad = std::cos(opt_.pad_half_angle_deg * kDeg);
  nlp.w_normal = opt_.normal_contact_weight;
  nlp.cos_close = std::cos(opt_.thumb_closing_max_angle_deg * kDeg);
  {
    const int si = hand_.servo_index(fingers_[0].finger->servo);
    if (si >= 0 && hand_.servos[static_cast<size_t>(si)].travel_rad > 0)
      nlp.max_excursion =
          fingers_[0].finger->tendon_pulley_radius_m *
          (hand_.servos[static_cast<size_t>(si)].travel_rad - opt_.thumb_command_margin_deg * kDeg);
    else
      nlp.max_excursion = 1.0;
  }
  int nv = 6 + kF + 1;
  for (const auto& fm : fingers_) nv += fm.chain.n;
  nlp.nv = nv;
  nlp.nt = fingers_[0].chain.n;
  JetNlpBounds b;
  b.x_lower.assign(static_cast<size_t>(nv), -kNoBound);
  b.x_upper.assign(static_cast<size_t>(nv), kNoBound);
  std::vector<double> x0(static_cast<size_t>(nv), 0.0);
  int off = 6;
  Eigen::Vector3d o0 = Eigen::Vector3d::Zero();
  for (int i = 0; i < kF; ++i) {
    const FingerChain& c = fingers_[i].chain;
    b.x_lower[3 + i] = c.base_min;
    b.x_upper[3 + i] = c.base_max;
    x0[3 + i] = std::clamp(fingers_[i].beta0, c.base_min, c.base_max);
    std::array<double, kMaxPhalanges> th{};
    // The thumb keeps a margin to its limits so the force loop can act both ways.
    const double margin = 0.0;
    for (int k = 0; k < c.n; ++k) {
      b.x_lower[off + k] = c.joint_min[k] + margin;
      b.x_upper[off + k] = c.joint_max[k] - margin;
      th[k] = x0[off + k] = 0.5 * (c.joint_min[k] + c.joint_max[k]);
    }
    off += c.n;
    const auto q = joint_vector(c, s_.phi[i], x0[3 + i], th);
    Eigen::Vector3d t, n;
    pad(c, q.data(), t, n);
    o0 += (t + P_.r * n) / kF;
    b.x_lower[nv - kF - 1 + i] = opt_.min_force_share;
    b.x_upper[nv - kF - 1 + i] = 1.0;
    x0[nv - kF - 1 + i] = 1.0 / kF;
  }
  for (int j = 0; j < 3; ++j) x0[j] = o0[j];
  b.x_lower[nv - 1] = 0;  // tendon tension at first touch
  x0[nv - 1] = 1.0;
  const int ncons = nlp.num_constraints(), neq = nlp.num_equalities();
  b.g_lower.assign(ncons, 0.0);
  b.g_upper.assign(ncons, 0.0);
  for (int k = neq; k < ncons; ++k) b.g_upper[k] = kNoBound;
  JetNlpOptions no;
  no.tolerance = 1e-12;
  no.max_iterations = 1000;
  const JetNlpResult sol = solve_jet_nlp<kGraspVars>(nlp, b, x0, no);
  // Verify independently of Ipopt's status: the equalities must hold, the inequalities too.
  double gap = 0, worst_ineq = 0;
  std::vector<double> g(static_cast<size_t>(ncons));
  double f = 0;
  if (!sol.x.empty()) {
    nlp.evaluate(sol.x.data(), &f, g.data());
    for (int k = 0; k < neq; ++k) gap = std::max(gap, std::abs(g[k]));
    for (int k = neq; k < ncons; ++k) worst_ineq = std::min(worst_ineq, g[k]);
  }
  if (sol.x.empty() || !(gap < 1e-9) || worst_ineq < -1e-9)
    throw std::invalid_argument(
        "no fingertip grasp holds a sphere of this diameter: the thumb, index and middle pads "
        "cannot touch it in a balanced squeeze within their joint ranges (Ipopt: " +
        sol.status + ")");
  result_.grasp.residual_m = gap;
  result_.grasp.center_m = Eigen::Vector3d(sol.x[0], sol.x[1], sol.x[2]);
  off = 6;
  for (int i = 0; i < kF; ++i) {
    const FingerChain& c = fingers_[i].chain;
    x_[6 + i] = sol.x[3 + i];
    for (int k = 0; k < c.n; ++k) s_.theta[i][k] = sol.x[off + k];
    off += c.n;
    result_.grasp.q[i][0] = s_.phi[i];
    result_.grasp.q[i][1] = sol.x[3 + i];
    for (int k = 0; k < c.n; ++k) result_.grasp.q[i][2 + k] = s_.theta[i][k];
    // Anchors: the material points touched first, and the base levers for residual scaling.
    const auto q = joint_vector(c, s_.phi[i], x_[6 + i], s_.theta[i]);
    Eigen::Vector3d t, n, bp, ba;
    pad(c, q.data(), t, n);
    s_.anchor_body[i] = result_.grasp.center_m + P_.r * (t - result_.grasp.center_m).normalized() -
                        result_.grasp.center_m;
    base_axis(c, s_.phi[i], bp, ba);
    fingers_[i].lever_m = std::max(1e-3, (t - bp).norm());
  }
  for (int j = 0; j < 3; ++j) x_[j] = sol.x[j];
  // Thumb command: tendon excursion from the extended finger, Σ r_j θ_j, over the pulley radius;
  // its range is that of the joints (and of the servo's travel).
  const FingerModel& th = fingers_[0];
  const double rp = th.finger->tendon_pulley_radius_m;
  if (!(rp > 0)) throw std::invalid_argument("thumb tendon pulley radius must be > 0");
  double e0 = 0, emin = 0, emax = 0;
  for (int k = 0; k < th.chain.n; ++k) {
    const double rk = th.finger->phalanges[k].tendon_moment_arm_m;
    e0 += rk * s_.theta[0][k];
    emin += rk * th.chain.joint_min[k];
    emax += rk * th.chain.joint_max[k];
  }
  for (int k = 0; k < th.chain.n; ++k) x_[kThumbTheta + k] = s_.theta[0][k];
  x_[kTension] = sol.x[static_cast<size_t>(nv - 1)];
  s_.thumb_excursion = e0;
  u0_ = u_ = e0 / rp;
  u_min_ = emin / rp;
  u_max_ = emax / rp;
  const int si = hand_.servo_index(th.finger->servo);
  if (si >= 0 && hand_.servos[static_cast<size_t>(si)].travel_rad > 0)
    u_max_ = std::min(u_max_, hand_.servos[static_cast<size_t>(si)].travel_rad);
}

bool Simulator::solve_fixed_anchors() {
  EquilibriumResidual* fn = new EquilibriumResidual;
  fn->fingers = &fingers_;
  fn->s = &s_;
  fn->P = &P_;
  for (int i = 0; i < kF; ++i)
    base_axis(fingers_[i].chain, s_.phi[i], fn->axis_point[i], fn->axis_dir[i]);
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
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  ++solves_;
  // Fold the rotation increment into the orientation so w stays 0 between solves.
  const double w[3] = {x_[3], x_[4], x_[5]};
  double rm[9];
  ceres::AngleAxisToRotationMatrix(w, ceres::ColumnMajorAdapter3x3(rm));
  const Eigen::Map<const Eigen::Matrix3d> dr(rm);
  s_.orientation = (dr * s_.orientation).eval();
  x_[3] = x_[4] = x_[5] = 0;
  evaluate_state();
  return residual_ <= opt_.residual_tolerance_n;
}

void Simulator::evaluate_state() {
  EquilibriumResidual fn;
  fn.fingers = &fingers_;
  fn.s = &s_;
  fn.P = &P_;
  for (int i = 0; i < kF; ++i)
    base_axis(fingers_[i].chain, s_.phi[i], fn.axis_point[i], fn.axis_dir[i]);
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

bool Simulator::solve() {
  constexpr double kConeTol = 1e-6;
  for (int it = 0; it <= opt_.max_slip_iterations; ++it) {
    if (!solve_fixed_anchors()) {
      lost_ = "no equilibrium (residual " + std::to_string(residual_) + " N)";
      return false;
    }
    max_residual_ = std::max(max_residual_, residual_);
    const Eigen::Vector3d o(x_[0], x_[1], x_[2]);
    if (cone_ <= 1 + kConeTol) {
      // Once lifted, the object is held by the three contacts only: an open one drops it.
      for (int i = 0; i < kF; ++i)
        if (lifted_ && !(contacts_[i].delta > 0)) {
          lost_ = "contact of " + fingers_[i].finger->name + " opened";
          return false;
        }
      return true;
    }
    if (it == opt_.max_slip_iterations) break;
    // Return mapping (item 2): move the anchor of every contact outside its cone so that its
    // tangential force lies on the cone, keeping its direction.
    for (int i = 0; i < kF; ++i) {
      const ContactEval<double>& c = contacts_[i];
      const double ft = c.f_t.norm();
      if (!(c.f_n > 0) || ft <= P_.mu * c.f_n) continue;
      sliding_[i] = true;
      const Eigen::Vector3d s_t_new = c.f_t * (P_.mu * c.f_n / ft) / P_.k_t;
      const Eigen::Vector3d a = o + P_.r * (c.point - s_t_new - o).normalized();
      s_.anchor_body[i] = s_.orientation.transpose() * (a - o);
    }
  }
  lost_ = "friction cones not restored after " + std::to_string(opt_.max_slip_iterations) +
          " slip passes (cone ratio " + std::to_string(cone_) + ")";
  return false;
}

// One period of the thumb's discrete PD force loop (item 4), then the new equilibrium.
bool Simulator::pd_period() {
  const Control& ctl = hand_.control;
  const double sensed =
      sensed_force_n(hand_, fingers_[0].finger->sensor, touching_ ? contacts_[0].f_n : 0.0, opt_);
  const double e = ctl.thumb_force_setpoint_n - sensed;
  const double de = have_e_prev_ && ctl.loop_period_s > 0 ? (e - e_prev_) / ctl.loop_period_s : 0;
  e_prev_ = e;
  have_e_prev_ = true;
  double du = (ctl.kp_deg_per_n * e + ctl.kd_deg_s_per_n * de) * kDeg;
  const double clamp = ctl.output_clamp_deg * kDeg;
  du = std::clamp(du, -clamp, clamp);
  const double target = std::clamp(u_ + du, u_min_, u_max_);
  // Continuation: a large command change is followed in increments so that each equilibrium
  // solve starts close to its solution (the all-open state is also an equilibrium before lift).
  const double inc = opt_.continuation_increment_deg * kDeg;
  const int parts = std::max(1, static_cast<int>(std::ceil(std::abs(target - u_) / inc)));
  const double start = u_;
  for (int k = 1; k <= parts; ++k) {
    u_ = start + (target - start) * k / parts;
    apply_thumb_command();
    touching_ = true;
    if (!solve()) return false;
  }
  return true;
}

InHandStep Simulator::record(int step, int row) const {
  InHandStep st;
  st.step = step;
  const PalmTableRow& pr = table_.rows[static_cast<size_t>(row)];
  st.palm_servo_rad = pr.servo_angle_rad;
  st.palm_fraction = table_.rows.back().servo_angle_rad > 0
                         ? pr.servo_angle_rad / table_.rows.back().servo_angle_rad
                         : 0;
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
  grasp();
  // Stage G: close the thumb on the supported object, then lift (gravity on) and settle.
  s_.gravity_force.setZero();
  P_.k_t = 0;
  bool ok = true;
  for (int k = 0; ok && k < opt_.grasp_periods; ++k) ok = pd_period();
  // Lift-off: friction engages from here (the squeeze before it settles the object on the table
  // without tangential load): every pad sticks to the material point it touches now.
  if (ok) {
    const Eigen::Vector3d o(x_[0], x_[1], x_[2]);
    for (int i = 0; i < kF; ++i)
      s_.anchor_body[i] = s_.orientation.transpose() * (contacts_[i].point - o);
    P_.k_t = opt_.skin_shear_ratio * opt_.skin_normal_stiffness_n_per_m;
    evaluate_state();
  }
  s_.gravity_force = obj_.mass_kg * opt_.gravity_m_s2 * opt_.gravity_direction.normalized();
  lifted_ = true;
  for (int k = 0; ok && k < opt_.grasp_periods; ++k) ok = pd_period();
  const Eigen::Vector3d p0(x_[0], x_[1], x_[2]);
  const Eigen::Matrix3d r0 = s_.orientation;
  auto finish = [&](InHandStep st) {
    const Eigen::Vector3d p(x_[0], x_[1], x_[2]);
    st.translation_m = p - p0;
    st.translation_norm_m = st.translation_m.norm();
    st.rotation_rad = twist_about_z(s_.orientation * r0.transpose());
    return st;
  };
  if (ok) {
    result_.steps.push_back(finish(record(0, 0)));
    for (int n = 1; ok && n <= opt_.steps; ++n) {
      sliding_.fill(false);
      int row = 0;
      for (int sub = 1; ok && sub <= opt_.substeps; ++sub) {
        row = (n - 1) * opt_.substeps + sub;
        set_palm_row(row);
        ok = solve();
        for (int k = 0; ok && k < opt_.pd_periods; ++k) ok = pd_period();
      }
      if (ok) result_.steps.push_back(finish(record(n, row)));
    }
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
  if (options.substeps < 1 || options.pd_periods < 0 || options.grasp_periods < 1)
    throw std::invalid_argument("substeps and grasp periods must be >= 1, PD periods >= 0");
  if (hand.fingers.size() < static_cast<size_t>(kF))
    throw std::invalid_argument("in-hand rotation needs thumb, index and middle (3 fingers)");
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

}  // namespace foldhand::model::inhand
