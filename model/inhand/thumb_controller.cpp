// The thumb's force control and the sensor model (thumb_controller.hpp, inhand_simulation.hpp).
#include "model/inhand/thumb_controller.hpp"

#include <algorithm>
#include <cmath>

#include "model/palm/servo_map.hpp"

namespace foldhand::model::inhand {

double ThumbController::start(const Hand& hand, const FingerModel& thumb,
                              const std::array<double, kMaxPhalanges>& theta) {
  // Thumb command: tendon excursion from the extended finger, Σ r_j θ_j, over the pulley radius.
  const double rp = thumb.finger->tendon_pulley_radius_m;
  const double e0 = tendon_excursion(thumb, theta);
  u = pulley_angle_rad(e0, rp);
  u_min = pulley_angle_rad(tendon_excursion(thumb, thumb.chain.joint_min), rp);
  u_max = pulley_angle_rad(tendon_excursion(thumb, thumb.chain.joint_max), rp);
  const int si = hand.servo_index(thumb.finger->servo);
  if (si >= 0 && hand.servos[static_cast<size_t>(si)].travel_rad > 0)
    u_max = std::min(u_max, hand.servos[static_cast<size_t>(si)].travel_rad);
  pd_ = {};
  touching = false;
  return e0;
}

double ThumbController::increment(const Hand& hand, const FingerModel& thumb, double normal_force_n,
                                  const InHandOptions& opt) {
  const double sensed =
      sensed_force_n(hand, thumb.finger->sensor, touching ? normal_force_n : 0.0, opt);
  // The hand's law in deg per N (model/control/thumb_pd.hpp), the increment in radians.
  return control::thumb_pd_step(control::thumb_pd_from_control(hand.control), sensed, pd_) * kDeg;
}

void ThumbController::apply(const FingerModel& thumb, Instant& s, StateView<double> x) const {
  // u is the thumb servo's winding angle (0 at the released end, model/palm/servo_map.hpp).
  s.excursion[0] = pulley_tendon_m(u, thumb.finger->tendon_pulley_radius_m);
  if (!s.pinned[0]) return;
  // Free-path posture with this excursion: Σ r_j θ_j(T) rises with T; bisection on T.
  auto excursion = [&](double T) { return tendon_excursion(thumb, free_path(thumb, T)); };
  double lo = 0, hi = 1;
  for (int it = 0; it < 60 && excursion(hi) < s.excursion[0]; ++it) hi *= 2;
  for (int it = 0; it < 80; ++it) {
    const double m = 0.5 * (lo + hi);
    (excursion(m) < s.excursion[0] ? lo : hi) = m;
  }
  s.pinned_tension[0] = 0.5 * (lo + hi);
  s.pinned_theta[0] = free_path(thumb, s.pinned_tension[0]);
  for (int k = 0; k < thumb.chain.n; ++k) x.joint(0, k) = s.theta[0][k] = s.pinned_theta[0][k];
  x.tension(0) = s.pinned_tension[0];
}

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

}  // namespace foldhand::model::inhand
