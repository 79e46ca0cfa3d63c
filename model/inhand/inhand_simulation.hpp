#pragma once
// Quasi-static in-hand rotation of a sphere about the palm normal z by Ω = {1, 2, 3} (thumb,
// index, middle) while the folding palm steps from adducted to abducted (Sec. III.C, Eq. 10–12;
// Sec. IV.B, Fig. 7/8, Table III). The full model, its assumptions and its estimated parameters
// are in model/inhand/README.md ("In-hand rotation model"); in short:
//
//  1. Grasp (stage G). With the palm adducted (fold table row 0) a small deterministic grid of
//     tripod postures is searched: thumb on its free closing path (tendon against the dorsal
//     springs), index/middle flexion, every base at its unloaded angle. For each, the spheres of
//     radius r through the three pad points (‖t_i − o‖ = r, Eq. 10) are candidates if they clear
//     the palm plane, touch within pad_half_angle of each pad normal, leave the thumb servo its
//     margin and are balanced within the friction cones (grasp::wrench_balance, μ =
//     contact.friction_mu). Ranked by distance from mid-range (Liégeois' criterion) plus closeness
//     to normal contact (Sec. III.C: "in normal contact"). Stage G from a candidate: index and
//     middle press grasp_preload past first touch (ramped in), the thumb's force loop is brought to
//     its steady state (sensed force = setpoint: the incremental PD has integral action), the
//     weight is ramped in, then the PD loop runs grasp_periods periods. The first candidate that
//     keeps all three contacts is the grasp.
//  2. Contact. Each pad is a point on the silicone skin with a normal stiffness k_n and a shear
//     stiffness k_t = shear_ratio·k_n (penalty regularisation of the rigid contact of Eq. 10):
//     normal force k_n·δ along the sphere normal, δ = r − ‖t_i − o‖ the skin compression, its
//     corner at δ = 0 rounded over 5 µm; tangential force k_t·(t_i − a_i)_tangential with a_i the
//     object's material point stuck to the pad, capped at the cone μ F_n by a smooth minimum
//     inside the solve (Coulomb). A contact on its cone slides: its anchor follows the pad after
//     the solve. The contact point on the object is c_i = o + r (t_i − o)/‖t_i − o‖, exactly on
//     the sphere (Eq. 10).
//  3. Equilibrium (Eq. 11 with α = 0: the quasi-static process is "a sequence of stable grasping
//     actions"). Unknowns: object position p, object rotation, base angles β_1..3, each finger's
//     joints θ and tendon tension T. Residuals:
//       Σ F_i + m g = 0,   Σ (c_i − o) × F_i = 0                 (object wrench, Eq. 11)
//       a_i · ((t_i − b_i) × (−F_i)) − k_β,i (β_i − β_0,i) − τ_stop(β_i) = 0   (compliant bases)
//       T r_j + τ_dorsal,j(θ_j) + a_j · ((t_i − j_j) × (−F_i)) + τ_stop,j = 0, Σ r_j θ_j = e_i
//                    (an underactuated finger, J_cᵀ f = τ at the servo's tendon excursion e_i)
//     or, for a pinned finger, θ and T held (the thumb on its free path; index and middle with
//     passive_fingers off).
//     solved by Ceres (Levenberg–Marquardt, Jacobians by Jets through finger_pose<T>). The
//     residual norm (torques divided by r) is reported per step.
//  4. Control (Fig. 7). Index and middle are position-controlled: their servos stay where stage
//     G put them, and (passive_fingers) their joints comply as underactuated fingers. The thumb is
//     force-controlled: the fingertip force goes through the sensor model (FlexiForce conductance ∝
//     force, the hand's inverting front end and ADC: quantisation and saturation) into the hand's
//     discrete PD loop, incremental form Δu = clamp(k_p e_k + k_d (e_k − e_{k−1})/T_s, ±clamp), e =
//     F_set − F_sensed, u the thumb servo angle. The tendon excursion r_pulley·Δu is shared over
//     the thumb's joints as Δθ_j ∝ r_j (minimum joint motion for a given excursion: equal dorsal
//     stiffnesses), each joint clamped to its range — when the thumb runs out of range the force is
//     no longer held (the paper's R2 stage).
//  5. Palm. Step n sets the palm servo to the fraction n/N of its full travel; frame angles from
//     the palm fold table (quasi-static palm equilibrium, Eq. 9 generalised). Each step is split
//     into sub-steps, each followed by PD loop periods; every change of palm or thumb command is
//     followed by continuation (≤ continuation_increment per solve, halved on a failed solve).
//     Where the path of equilibria turns (a snap, e.g. a compliant base leaving its stop) the
//     next equilibrium is found by overdamped pseudo-time steps; the grasp is lost when the
//     state settles with a contact open or without equilibrium.
//  The object's rotation is the twist about z of its orientation relative to the state after
//  lift-off (the rotation of Eq. 12 summed over the steps); its translation is the displacement
//  of its centre from there.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/kinematics/finger_chain.hpp"

namespace foldhand::model::inhand {

inline constexpr int kInHandFingers = 3;  // Ω = {1, 2, 3}: Hand::fingers[0..2]

struct InHandObject {
  double diameter_m = 0;
  double mass_kg = 0;
};

struct InHandOptions {
  int steps = 10;      // N palm steps from adducted (0) to abducted (N) (Sec. IV.B: 10 cycles)
  int substeps = 4;    // palm increments per step (friction path resolution)
  int pd_periods = 5;  // PD loop periods after each palm sub-step
  int grasp_periods =
      60;  // PD loop periods run after lift-off, the loop started at its settled state
  // Gravity in the palm base frame; default +z: palm facing down, the sphere hangs from the
  // fingertips and its weight is carried by friction (the hand picks objects from a workbench).
  Eigen::Vector3d gravity_direction = Eigen::Vector3d::UnitZ();
  double gravity_m_s2 = 9.80665;
  // [E] Silicone pad (Smooth-Sil 960, ≈ 3 mm thick) under a fingertip load: ≈ 2 N/mm normal.
  double skin_normal_stiffness_n_per_m = 2000;
  // [E] Tangential/normal stiffness of a bonded rubber pad, ≈ G/E = 1/3 for an incompressible
  // elastomer, rounded up for the pad's finite thickness.
  double skin_shear_ratio = 0.5;
  // [E] Stop plates of the compliant bases: much stiffer than the base spring.
  double base_stop_stiffness_nm_per_rad = 1.0;
  double joint_stop_stiffness_nm_per_rad = 1.0;  // [E] flexion joint limits, likewise
  // [E] FlexiForce sensitivity, conductance per newton (the calibrate generator's default:
  // 300 µS at the A101's 44.5 N full scale).
  double sensor_sensitivity_us_per_n = 6.74;
  // Grasp search (item 1): the contact must lie on the pad, within this angle of the pad's
  // normal; the weight of normal contact against mid-range joints in the ranking; the smallest
  // share of the thumb's force index and middle carry in the friction-cone check.
  double pad_half_angle_deg = 45;
  double normal_contact_weight = 1.0;
  double min_force_share = 0.1;
  // The thumb servo keeps this much travel beyond the grasp to raise the force.
  double thumb_command_margin_deg = 20;
  // Deterministic grid of the search: thumb postures on its free closing path, index/middle
  // flexion fractions (each); the best `grasp_attempts` are tried in stage G.
  int grasp_grid_thumb = 12;
  int grasp_grid_fingers = 6;
  int grasp_attempts = 24;
  // Each grid start is refined by least squares towards normal contact of all three pads, with
  // this weight on mid-range joints (dimensionless rows; see inhand_simulation.cpp).
  bool grasp_refine = true;
  // [E] Index and middle are position-controlled to postures that press their pads this far into
  // the skin at first touch (the sphere is placed through the pads with radius r − δ_pre), so
  // all three contacts start loaded: k_n·δ_pre = 1 N, half the thumb's 200 g setpoint each.
  // At 0 the squeeze comes from the thumb alone and one finger of a tripod is often left
  // unloaded; its contact then opens at lift-off.
  double grasp_preload_m = 0.25e-3;
  double grasp_mid_range_weight = 0.05;
  // Fraction of the palm servo's full travel covered over the N steps (1: adducted → abducted;
  // 0: the palm held still, a control case).
  double palm_travel_fraction = 1.0;
  // true: the thumb's joints follow its free closing path for the commanded tendon excursion
  // (contact forces do not reconfigure it; its force comes from the skin); false: the full
  // underactuated thumb, J_cᵀ f = τ with the tendon length fixed by the servo.
  bool thumb_on_free_path = true;
  // false: index and middle keep the flexion their servos set (position control, the joints
  // held); true: after stage G's preload they are underactuated fingers whose servos hold the
  // tendon length, the joints complying by J_cᵀ f = τ (Sec. IV.B: their forces "change
  // passively").
  bool passive_fingers = true;
  // Largest thumb command change per equilibrium solve (numerical continuation only).
  double continuation_increment_deg = 0.02;
  // Stage G's end: the force loop at its steady state, sensed thumb force within this share of
  // the setpoint (the ADC's quantum is ≈ 0.4 % of it).
  double force_settle_tolerance = 0.01;
  double residual_tolerance_n = 1e-8;  // equilibrium residual accepted at every solve
  // Equilibrium solves allowed for the palm steps; stage G gets half of it for all its candidates
  // together. A path that keeps snapping is given up ("gave up after …": stage G's search ends,
  // or the grasp is reported lost) instead of being followed for hours. Typical runs on the
  // tripod example: 1.0–1.2 thousand solves per candidate in stage G (one with tilted base axes
  // took ≈ 15 thousand), 0.8–3.6 thousand for the palm steps (≈ 1.3 ms each); the budget bounds a
  // run near 80 s.
  long solve_budget = 40000;
  // [E] A snap of the held sphere (EquilibriumPath::relax) that moves its centre further than
  // this, or turns it by more, has lost control of it even if three pads touch it afterwards:
  // the bounds of Table II's "held but visibly moved" (15 mm, 30°; studies/benchmark/README.md),
  // beyond which the benchmark scores a shaken object as lost. Without them a snap on the
  // built-in hand spun the 65 mm sphere 122° and carried it 28 mm within one palm sub-step.
  double snap_slip_limit_m = 0.015;
  double snap_turn_limit_deg = 30;
};

struct InHandFingerState {
  Eigen::Vector3d contact_point_m = Eigen::Vector3d::Zero();  // on the sphere (Eq. 10)
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();          // finger on object, palm frame
  double normal_force_n = 0;
  double tangential_force_n = 0;
  bool sliding = false;        // returned to the cone in this step
  double base_angle_rad = 0;   // β
  double frame_angle_rad = 0;  // φ of the finger's metacarpal frame
  // Flexion θ_1..n (n = the finger's phalanges; the rest 0) and tendon tension. The thumb's and,
  // with passive_fingers, index's and middle's come from the solve; held joints report their
  // posture and 0 N.
  std::array<double, kMaxPhalanges> joint_angles_rad{};
  double tendon_tension_n = 0;
  bool underactuated = false;  // joints from J_cᵀ f = τ at a servo-fixed tendon length
};

struct InHandStep {
  int step = 0;
  double palm_fraction = 0;  // palm servo angle / full travel
  double palm_servo_rad = 0;
  double thumb_frame_rad = 0;  // φ of the thumb and index metacarpal frames
  double index_frame_rad = 0;
  double rotation_rad = 0;  // twist about z since lift-off (signed, right-hand about +z)
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  double translation_norm_m = 0;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  // sphere centre, palm frame
  std::array<InHandFingerState, kInHandFingers> fingers{};
  double thumb_command_rad = 0;  // thumb servo angle (tendon excursion / pulley radius)
  double thumb_sensed_force_n = 0;
  bool force_held = false;    // |F_set − F_sensed| within 5 % of the setpoint
  double residual_n = 0;      // equilibrium residual norm of the last solve
  double max_cone_ratio = 0;  // max ‖F_t‖ / (μ F_n) over the contacts
};

// The sphere's motion at every palm sub-step the grasp held (InHandOptions::substeps per step),
// from lift-off: where a grasp lost between recorded steps still has figures to compare.
struct InHandPathPoint {
  double palm_fraction = 0;
  double rotation_rad = 0;
  double translation_norm_m = 0;
};

struct InHandGrasp {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();     // at first touch
  std::array<std::array<double, 6>, kInHandFingers> q{};  // [φ, β, θ…] per finger
  double residual_m = 0;                                  // max ‖o − (t_i + r n_i)‖
};

struct InHandResult {
  InHandObject object;
  InHandGrasp grasp;
  std::vector<InHandStep> steps;      // step 0 (after lift-off, palm adducted) … step N
  std::vector<InHandPathPoint> path;  // lift-off, then every sub-step held
  double rotation_rad = 0;            // final
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  double translation_norm_m = 0;
  bool completed = true;  // false when the grasp was lost (a contact opened or no equilibrium)
  std::string lost_reason;
  // Palm fraction of the last equilibrium before the loss, at the continuation's resolution (a
  // loss between recorded steps: e.g. 0.137 when steps.back() is at 0.10); 0 when completed.
  double lost_past_palm_fraction = 0;
  double max_residual_n = 0;  // over every solve
  int solves = 0;
  int snaps = 0;  // equilibria reached past a limit point of the path (overdamped relaxation)
};

// What the grasp search (item 1) found, criterion by criterion: each count is a subset of the
// one before it.
struct GraspSearchCounts {
  int placements = 0;    // candidate sphere placements (two per grid posture)
  int touching = 0;      // touch the sphere with all three pads
  int clear_palm = 0;    // clear the palm plane
  int on_pads = 0;       // within pad_half_angle_deg of the pad normals
  int servo_margin = 0;  // leave the thumb servo its margin
  int balanced = 0;      // balanced within the friction cones: the candidates for stage G
  double pad_half_angle_deg = 0;
  double friction_mu = 0;
  // Over the placements that clear the palm, the smallest worst angle between a contact's inward
  // normal and its pad normal: how far the nearest placement is from the pad criterion (negative
  // when none clears the palm).
  double nearest_pad_angle_deg = -1;
  std::string nearest_pad_finger;  // the finger of that worst contact
  std::string summary() const;     // "864 candidate placements, 648 touch … (mu 0.80)"
};

// "No grasp": an outcome of the model on this hand and sphere, not an input error. Either no
// placement passed every criterion of the search (tried 0), or every candidate tried lost the
// object in stage G, each for the reason in `losses`.
struct NoGrasp {
  double diameter_m = 0;
  GraspSearchCounts search;
  int tried = 0;                    // candidates tried in stage G
  std::vector<std::string> losses;  // how each of them lost the object
  std::string message() const;      // one sentence with the counts and the losses
};

struct InHandOutcome {
  std::optional<InHandResult> result;  // set when a grasp held through lift-off
  NoGrasp no_grasp;                    // why not, when result is empty
  bool grasped() const { return result.has_value(); }
};

// The simulation. Throws std::invalid_argument only for options and objects the model refuses
// (a non-positive diameter, mass or step count, a hand with fewer than three fingers, …); no
// grasp is the outcome's no_grasp.
InHandOutcome run_inhand(const Hand& hand, const InHandObject& object,
                         const InHandOptions& options = {});

// run_inhand for callers that treat no grasp like a refused input: throws
// std::invalid_argument(no_grasp.message()) then.
InHandResult simulate_inhand(const Hand& hand, const InHandObject& object,
                             const InHandOptions& options = {});

// Force the thumb sensor reports for a true normal force (sensor model of item 4 above).
double sensed_force_n(const Hand& hand, const std::string& sensor, double force_n,
                      const InHandOptions& options = {});

// The paper's Table III objects with their published rotation and translation.
struct Table3Object {
  std::string name;
  InHandObject object;
  double paper_rotation_deg = 0;
  double paper_translation_mm = 0;
};
std::vector<Table3Object> table3_objects();

// Table III beside the model: each of table3_objects() simulated on `hand`. SI units (the
// paper's figures converted); `completed` false and `note` set when the grasp was not found or
// was lost (then rotation and translation are those of the last equilibrium, or 0).
struct InHandTableRow {
  std::string name;
  InHandObject object;
  double paper_rotation_rad = 0;
  double paper_translation_m = 0;
  bool simulated = false;  // a grasp was found and at least step 0 was reached
  bool completed = false;  // every palm step kept the grasp
  double rotation_rad = 0;
  double translation_m = 0;  // ‖Δ centre‖ at the last step
  double max_residual_n = 0;
  std::string note;                    // without a grasp: NoGrasp::message()
  std::vector<InHandStep> steps;       // the simulated steps (empty without a grasp)
  std::vector<InHandPathPoint> path;   // InHandResult::path
  double lost_past_palm_fraction = 0;  // InHandResult's
};
// The objects run side by side on `threads` threads (0: every core); the rows do not depend on it.
std::vector<InHandTableRow> inhand_table3(const Hand& hand, const InHandOptions& options = {},
                                          int threads = 0);

}  // namespace foldhand::model::inhand
