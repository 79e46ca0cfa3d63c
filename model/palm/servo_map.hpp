#pragma once
// One mapping between a hobby servo's PWM pulse, its winding angle and the tendon on its pulley
// (issue 14, item 4). `foldhand palm`, the firmware header (firmware_params/), the MJCF export
// (model/export/) and the in-hand model (model/inhand/) all convert through this file, so a pulse
// printed by one of them drives the hand the way the others assume.
//
// Conventions, stated once:
//  - Winding angle w ∈ [0, travel]: 0 at the RELEASED end of the servo's travel, `travel` at the
//    fully WOUND end. The hand file's rule (model/hand/hand.hpp, Servo::direction): direction +1
//    means a longer pulse winds the tendon, so w = 0 at pulse_min and w = travel at pulse_max;
//    direction −1 the reverse. The pulse is linear in w between those ends (the header's
//    HAND_SERVO_* maps use the same ends).
//  - Tendon wound on a pulley of radius r: r · w (a finger's excursion Σ r_j θ_j is pulled in by
//    its servo's winding, so the extended finger sits at w = 0).
//  - Release angle a = travel − w, measured from the WOUND end: the palm fold table's
//    PalmTableRow::servo_angle_rad (model/palm/palm_table.hpp; 0 = palm tendons fully wound, palm
//    adducted), with tendon release r · a (PalmTableRow::tendon_release_m). The palm's adducted
//    row therefore sits at the servo's winding end: pulse_max for direction +1.
// Everything is a plain linear map, templated on the scalar so Jet code can use it; nothing is
// clamped (callers that need the travel's ends check them: winding_in_travel()).
#include <stdexcept>
#include <string>

#include "model/hand/hand.hpp"

namespace foldhand::model::inline palm {

class ServoMap {
 public:
  // Throws std::invalid_argument unless pulse_min < pulse_max, travel > 0 and direction is ±1
  // (what hand validation guarantees; the firmware header checks them with the key named first).
  explicit ServoMap(const Servo& s)
      : pulse_min_us_(s.pulse_min_us),
        pulse_max_us_(s.pulse_max_us),
        travel_rad_(s.travel_rad),
        direction_(s.direction) {
    if (!(pulse_min_us_ < pulse_max_us_) || !(travel_rad_ > 0) ||
        (direction_ != 1 && direction_ != -1))
      throw std::invalid_argument("servo '" + s.name +
                                  "': a pulse map needs pulse_min < pulse_max, travel > 0 and "
                                  "direction +1 or -1");
  }

  double travel_rad() const { return travel_rad_; }
  int direction() const { return direction_; }
  double span_us() const { return pulse_max_us_ - pulse_min_us_; }
  // Pulse at the released end (w = 0) and at the wound end (w = travel).
  double released_pulse_us() const { return direction_ > 0 ? pulse_min_us_ : pulse_max_us_; }
  double wound_pulse_us() const { return direction_ > 0 ? pulse_max_us_ : pulse_min_us_; }

  // Pulse (µs) at winding angle w (rad from the released end).
  template <typename T>
  T pulse_at_winding_us(const T& w) const {
    return T(released_pulse_us()) + T(direction_ * span_us() / travel_rad_) * w;
  }
  // Winding angle (rad from the released end) at a pulse (µs); the inverse of the above.
  template <typename T>
  T winding_at_pulse_rad(const T& pulse_us) const {
    return (pulse_us - T(released_pulse_us())) * T(direction_ * travel_rad_ / span_us());
  }
  // Pulse at release angle a (rad from the wound end: the palm table's servo_angle_rad).
  template <typename T>
  T pulse_at_release_us(const T& a) const {
    return pulse_at_winding_us(T(travel_rad_) - a);
  }
  template <typename T>
  T release_at_pulse_rad(const T& pulse_us) const {
    return T(travel_rad_) - winding_at_pulse_rad(pulse_us);
  }
  // True when w lies within the travel, up to `tolerance_rad`.
  bool winding_in_travel(double w, double tolerance_rad = 0) const {
    return w >= -tolerance_rad && w <= travel_rad_ + tolerance_rad;
  }

 private:
  double pulse_min_us_, pulse_max_us_, travel_rad_;
  int direction_;
};

// Tendon length taken up (or given out) by a pulley of radius r turning through `angle_rad`.
template <typename T>
T pulley_tendon_m(const T& angle_rad, double pulley_radius_m) {
  return T(pulley_radius_m) * angle_rad;
}
// The pulley angle that takes up `tendon_m`; throws std::invalid_argument for a radius ≤ 0.
template <typename T>
T pulley_angle_rad(const T& tendon_m, double pulley_radius_m) {
  if (!(pulley_radius_m > 0)) throw std::invalid_argument("pulley radius must be > 0");
  return tendon_m / T(pulley_radius_m);
}

}  // namespace foldhand::model::inline palm
