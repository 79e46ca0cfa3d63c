// The built-in hand. Every number is either published in the paper (marked [P], with its place) or
// an estimate (marked [E], with the reasoning). Estimates are chosen so the hand fits the published
// 203 × 72 × 45 mm envelope (tests/hand/hand_extent_test.cpp checks it) and are named parameters
// of the hand file, i.e. the optimiser's variables.
#include "model/hand/default_hand.hpp"

#include <cmath>

#include "model/hand/spring_rate.hpp"
#include "model/util/angle.hpp"

namespace foldhand::model::inline hand {
namespace {

constexpr double kMm = 1e-3;

TorsionSpring torsion_from_geometry(double wire_mm, double od_mm, double coils, double free_deg,
                                    double unloaded_angle_rad) {
  TorsionSpringGeometry g;
  g.wire_diameter_m = wire_mm * kMm;
  g.outer_diameter_m = od_mm * kMm;
  g.total_coils = coils;
  g.free_leg_angle_rad = free_deg * kDeg;
  g.material = WireMaterial::kMusicWire;  // [E] the paper does not name the wire
  TorsionSpring s;
  s.geometry = g;
  s.rate_nm_per_rad = torsion_rate_nm_per_rad(g);
  s.unloaded_angle_rad = unloaded_angle_rad;
  return s;
}

// [E] Dorsal extension spring of Eq. 3: anchors 6 mm either side of the joint centre, α0 = 100°
// between them, a 3 mm grooved bearing, so the spring starts to wrap at γ_c = 20° (derived);
// 0.3 N/mm with a free length just under the unflexed anchor distance (small preload).
DorsalSpring default_dorsal() {
  DorsalSpring s;
  s.anchor_proximal_m = 6 * kMm;
  s.anchor_distal_m = 6 * kMm;
  s.bearing_radius_m = 3 * kMm;
  s.alpha0_rad = 100 * kDeg;
  s.rate_n_per_m = 300;
  s.free_length_m = 9.0 * kMm;
  return s;
}

Phalanx phalanx(double length_mm, double thickness_mm, double width_mm, double max_deg,
                double contact_at, double moment_arm_mm) {
  Phalanx p;
  p.length_m = length_mm * kMm;
  p.thickness_m = thickness_mm * kMm;
  p.width_m = width_mm * kMm;
  p.joint_min_rad = 0;
  p.joint_max_rad = max_deg * kDeg;
  p.contact_at = contact_at;
  p.tendon_moment_arm_m = moment_arm_mm * kMm;
  p.dorsal = default_dorsal();
  return p;
}

Finger finger(const std::string& name, const std::string& frame, Eigen::Vector3d pos_mm,
              Eigen::Vector3d rpy_deg, std::vector<Phalanx> phalanges, const std::string& servo) {
  Finger f;
  f.name = name;
  f.frame = frame;
  f.mount.position_m = pos_mm * kMm;
  f.mount.rpy_rad = rpy_deg * kDeg;
  // [E] Compliant base axis: the finger base frame's z (the palm normal), i.e. passive
  // abduction/adduction. The paper's passive MCP joints "perform abduction, adduction" and keep the
  // fingertips in normal contact while the object turns about the palm normal (Sec. III.C).
  f.base.axis = Eigen::Vector3d::UnitZ();
  f.base.min_rad = -18 * kDeg;  // [P] Sec. II.C: rotating range ±18°
  f.base.max_rad = 18 * kDeg;
  // [P] base spring 0.4 × 5 × 3 × 60 (Sec. II.C); [E] unloaded with the finger centred.
  f.base.spring = torsion_from_geometry(0.4, 5, 3, 60, 0.0);
  f.phalanges = std::move(phalanges);
  f.tendon_pulley_radius_m = 8 * kMm;  // [E] closes the finger within 180° of servo travel
  f.servo = servo;
  f.sensor = name + "_tip";
  return f;
}

Servo servo(const std::string& name, const std::string& model, int channel, double torque_nm) {
  // [E] No public data for HPS-0618SG / KST A13-610 (MODEL-NOTES §1): the common hobby
  // convention 500–2500 µs at 50 Hz over 180°; stall torques are estimates of servos of that size.
  Servo s;
  s.name = name;
  s.model = model;
  s.channel = channel;
  s.pulse_min_us = 500;
  s.pulse_neutral_us = 1500;
  s.pulse_max_us = 2500;
  s.period_us = 20000;
  s.travel_rad = 180 * kDeg;
  s.direction = 1;
  s.stall_torque_nm = torque_nm;
  return s;
}

}  // namespace

// One long function on purpose (≈ 140 lines, over the ~120 the tree keeps to): it is the paper's
// hand written out as data, palm, fingers, sensors and servos in the paper's order, each value
// beside its source (section, figure, or MODEL-NOTES estimate). Split into pieces, the values
// would be read apart from the lines that say where they come from.
Hand default_hand() {
  Hand h;
  h.name = "Folding Hand (paper default)";

  // ---- Palm (Sec. II.B, Fig. 2d, 4c) ----
  Palm& p = h.palm;
  p.hole_radius_l1_m = 20 * kMm;    // [E] l1, unpublished; fits a 72 mm wide palm
  p.layer_offset_d_m = 5 * kMm;     // [E] d; five stacked frames within the 45 mm thickness
  p.plate_thickness_b_m = 3 * kMm;  // [E] b; d > b so adjacent plates clear each other
  p.pulley_radius_m = 8 * kMm;      // [E] the palm's full excursion fits in 180° of servo travel
  p.servo = "palm_servo";
  // [P] abduction from the middle finger: thumb 39°, index 37°, ring 46°, little 46° (Sec. II.C),
  // read as each frame's absolute angle about the base axis (Eq. 9 uses φ1, φ2 that way).
  // [E] Hole angles: Eq. 9 has the holes aligned at φ = 0, where the tendon is parallel to the
  // axis and has no moment arm, so the servo could not hold the palm shut against the springs
  // with finite tension. The default offsets the holes towards each side, 15° on the inner frames
  // and 20° on the outer ones: the inner hole must lead by more than the outer one trails it, or
  // the two segments' pulls on the inner frame cancel (equal spacing) or open it. hole_angle_deg: 0
  // reproduces Eq. 9 exactly.
  auto frame = [](const char* name, int side, int layer, double max_deg, double hole_deg) {
    PalmFrame f;
    f.name = name;
    f.side = side;
    f.layer = layer;
    f.abduction_min_rad = 0;
    f.abduction_max_rad = max_deg * kDeg;
    f.hole_angle_rad = hole_deg * kDeg;
    return f;
  };
  p.frames = {frame("thumb", +1, 2, 39, 20), frame("index", +1, 1, 37, 15),
              frame("middle", 0, 0, 0, 0), frame("ring", -1, -1, 46, 15),
              frame("little", -1, -2, 46, 20)};
  // [P] palm springs 0.7 × 4 × 3 × 60 (Sec. II.C). [E] Their installation (preload) is not
  // published. The stops are absolute, so the published openings leave the outer frames only
  // 2° (thumb past index) and 0° (little past ring) of their own; with equal springs an inner frame
  // settles where its two springs balance, so the springs must differ in preload for every frame to
  // reach its stop when the tendons are released. The estimate: the inner springs (middle–index,
  // middle–ring) unloaded at 60°, their free leg angle; the outer ones unloaded 10° beyond the
  // outer frame's published opening relative to its neighbour. Released, every frame then rests on
  // its abduction stop (tests/model/palm_test.cpp).
  auto palm_spring = [](const char* inner, const char* outer, double unloaded_deg) {
    PalmSpring s;
    s.inner = inner;
    s.outer = outer;
    s.spring = torsion_from_geometry(0.7, 4, 3, 60, unloaded_deg * kDeg);
    return s;
  };
  p.springs = {palm_spring("middle", "index", 60), palm_spring("index", "thumb", 39 - 37 + 10),
               palm_spring("middle", "ring", 60), palm_spring("ring", "little", 46 - 46 + 10)};
  // [P] two tendons from the thumb and the little finger converge at the middle finger (Sec. II.B).
  p.tendons = {{"thumb_side", {"middle", "index", "thumb"}},
               {"little_side", {"middle", "ring", "little"}}};

  // ---- Fingers ----
  // [P] maximum flexion: thumb 116°, 111°, 106°; other fingers 116°, 104° (Sec. II.C).
  // [E] lengths, thicknesses, widths and positions: anthropometric proportions scaled so the
  // adducted, extended hand fits 203 mm × 72 mm × 45 mm: its reference-posture extent
  // (model/hand/hand_extent.hpp) is 180 mm from the axis hub to the middle tip (the wrist part of
  // the 203 mm is not modelled), 62.5 mm wide and 20 mm thick measured the anthropometric way,
  // without the thumb's phalanges (its mount point counts; little finger at x = −30.5 mm, whose
  // 14 mm width reaches −37.5 mm; the index's box reaches +25 mm)
  // (tests/hand/hand_extent_test.cpp). The straight opposing thumb stands 50° out of the palm,
  // leaning towards the wrist: with it the box is 63.6 mm wide, 97.4 mm thick and reaches 45.5 mm
  // behind the axis hub, which is why breadth and thickness are measured without it. Without the
  // thumb the four fingers are 9.5 mm narrower than the published breadth. [E] tendon moment arms
  // 6/5 mm; contact candidates mid-phalanx, fingertip pad at 0.7. [E] Thumb mount (issue 16,
  // model/inhand/README.md "Thumb opposition check"): the real hand pinches and holds spheres
  // between thumb, index and middle (Fig. 1, Sec. III.C), so its thumb opposes; the paper does not
  // give its mount. Position [12, 25, 6] mm: within the thumb bases of public robot hands scaled to
  // this palm (MODEL-NOTES §6: MuJoCo Menagerie shadow_hand, inspire_hand, wonik_allegro,
  // leap_hand: x 0–17, y 25–38, z 6–24 mm) and near Buchholz, Armstrong & Goldstein 1992 (CMC ≈
  // 0.37 hand lengths proximal of the third MCP, ≈ 0.2 breadths radial: y ≈ 88 − 0.37 · 190 ≈ 18
  // mm, x ≈ 0.2 · 72 ≈ 14 mm). Orientation rpy [50, 0, −175]°: the straight thumb stands 50° out of
  // the palm plane (Taylor & Schwarz 1955: 45–60° in palmar, tip and spherical prehension;
  // Menagerie's opposition elevations 52–86°) leaning 40° proximal, its pad facing the index and
  // middle pads, its flexion axis 175° from the fingers' (Menagerie's robot hands: 123–179°).
  // Chosen by the criterion fixed before any run (session 6): the in-hand grasp search must find,
  // and stage G hold, fingertip tripods of the paper's 65, 75 and 100 mm spheres with the palm
  // adducted; ties by pad opposition, then nearness to the evidence. Of the 324 mounts of the
  // evidence family searched (x 12/17/22, y 25/32/38, z 6/14/24 mm, axis 165/170/175°, leaning back
  // 20–50°) six hold all three once the search no longer drops great-circle tripods (version 0.5);
  // one has bases on their stops and this one has the best pad opposition (every contact within 15°
  // of its pad normal). Table III's figures played no part. Version 0.4's mount [17, 38, 6] / [55,
  // 0, −170] held 65 and 75 mm only; Shadow's own angles ([90, −20, −135]) and Taylor–Schwarz's
  // ([90, −30, −135]) hold none, because their pads face ulnar and index and middle, flexing in
  // parallel planes on soft bases, cannot take that sideways force. Until version 0.3 the thumb was
  // pitched −60° about y at [22, 40, 14] mm, pointing along the fingers: it never faces them (its
  // pad's distal component is −sin θ), so no tripod exists; that hand is
  // examples/hands/thumb_along_fingers.yaml.
  using V = Eigen::Vector3d;
  h.fingers = {
      finger("thumb", "thumb", V(12, 25, 6), V(50, 0, -175),
             {phalanx(40, 18, 18, 116, 0.5, 6), phalanx(32, 16, 17, 111, 0.5, 5.5),
              phalanx(28, 15, 16, 106, 0.7, 5)},
             "thumb_servo"),
      finger("index", "index", V(17, 86, 0), V(0, 0, 0),
             {phalanx(46, 15, 16, 116, 0.5, 6), phalanx(42, 14, 15, 104, 0.7, 5)}, "index_servo"),
      finger("middle", "middle", V(0, 88, 0), V(0, 0, 0),
             {phalanx(48, 15, 16, 116, 0.5, 6), phalanx(44, 14, 15, 104, 0.7, 5)}, "middle_servo"),
      finger("ring", "ring", V(-16, 85, 0), V(0, 0, 0),
             {phalanx(46, 14, 15, 116, 0.5, 6), phalanx(42, 13, 14, 104, 0.7, 5)}, "ring_servo"),
      finger("little", "little", V(-30.5, 78, 0), V(0, 0, 0),
             {phalanx(38, 13, 14, 116, 0.5, 6), phalanx(34, 12, 13, 104, 0.7, 5)}, "little_servo"),
  };

  // ---- Servos [P] models (Sec. II.C); [E] their numbers ----
  h.servos = {
      servo("thumb_servo", "HPS-0618SG", 0, 0.18),  servo("index_servo", "HPS-0618SG", 1, 0.18),
      servo("middle_servo", "HPS-0618SG", 2, 0.18), servo("ring_servo", "HPS-0618SG", 3, 0.18),
      servo("little_servo", "HPS-0618SG", 4, 0.18), servo("palm_servo", "KST A13-610", 5, 0.6)};

  // ---- Sensors [P] five FlexiForce A101 at the fingertips (Sec. II.C) ----
  // [E] A101 standard range 10 lbf = 44.5 N; front end per Tekscan's recommended inverting
  // amplifier with V_ref = −1 V, R_F = 10 kΩ, read by the STM32's 12-bit ADC at 3.3 V.
  for (const auto& f : h.fingers) {
    Sensor s;
    s.name = f.sensor;
    s.finger = f.name;
    s.model = "FlexiForce A101";
    s.full_scale_n = 44.48;
    s.front_end.v_ref_v = -1.0;
    s.front_end.feedback_resistance_ohm = 10e3;
    s.front_end.adc_bits = 12;
    s.front_end.adc_reference_v = 3.3;
    h.sensors.push_back(s);
  }

  // [E] Silicone skin (Smooth-Sil 960, Shore 60A) on dry rigid objects: μ ≈ 0.8; published
  // silicone-rubber coefficients lie around 0.6–1.2, the low end is the conservative choice.
  h.contact.friction_mu = 0.8;

  // [P] thumb force setpoint 200 g (Sec. IV.B); [E] gains, period, clamp and limits.
  h.control.thumb_force_setpoint_n = 0.200 * 9.80665;
  // [E] Gains from the discrete loop's stability (the paper publishes none). The plant gain
  // g = ∂F/∂u is the skin stiffness times the pad's travel per servo degree: ≈ 2 N/mm × 0.7 mm/deg
  // ≈ 1.4 N/deg on a tripod grasp of the 65 mm sphere (measured in the in-hand model; the pad
  // moves more than the 0.14 mm/deg of tendon because the joints' moment arms are shorter than
  // the phalanges). The incremental PD u_k = u_{k−1} + k_p e_k + (k_d/T_s)(e_k − e_{k−1}) has the
  // characteristic polynomial λ² − (1 − g k_p − g k_d/T_s) λ − g k_d/T_s; Jury's conditions need
  // g·k_d/T_s < 1 and g (k_p + 2 k_d/T_s) < 2. k_p = 0.3 deg/N, k_d = 0.001 deg·s/N give
  // g k_p = 0.42, g k_d/T_s = 0.14 (poles 0.59 and −0.24) at 1.4 N/deg and stay stable up to
  // 4 N/deg. An earlier guess, k_p = 1.5 and k_d = 0.05, is unstable at this gain: the force
  // swung between 0.1 N and 4.2 N at the ±3° clamp (tests/inhand/inhand_test.cpp).
  h.control.kp_deg_per_n = 0.3;
  h.control.kd_deg_s_per_n = 0.001;
  h.control.loop_period_s = 0.01;
  h.control.output_clamp_deg = 3.0;
  h.control.max_fingertip_force_n = 20.0;
  h.control.max_tendon_tension_n = 30.0;

  // [P] 203 × 72 × 45 mm (Sec. II.C).
  h.envelope.length_m = 203 * kMm;
  h.envelope.width_m = 72 * kMm;
  h.envelope.thickness_m = 45 * kMm;
  return h;
}

}  // namespace foldhand::model::inline hand
