/* See control_step.h. */
#include "control_step.h"

void hand_controller_init(hand_controller* c, int32_t thumb_wind_mdeg) {
  hand_thumb_pd_init(&c->pd);
  c->thumb_wind_mdeg = thumb_wind_mdeg;
}

void hand_control_step(hand_controller* c, const uint16_t adc[HAND_SENSOR_COUNT],
                       hand_control_output* out) {
  uint8_t s;
  int32_t thumb_force;
  const int32_t travel = hand_servo_travel_mdeg[HAND_THUMB_SERVO];
  out->flags = 0;
  for (s = 0; s < HAND_SENSOR_COUNT; ++s) {
    out->force_mn[s] = hand_adc_to_force_mn(s, adc[s]);
    if (hand_force_over_limit(out->force_mn[s])) out->flags |= HAND_CONTROL_FLAG_OVER_LIMIT;
  }
  thumb_force = out->force_mn[HAND_THUMB_SENSOR];
  if (thumb_force == HAND_FORCE_SATURATED_MN) out->flags |= HAND_CONTROL_FLAG_SATURATED;
  if (hand_force_over_limit(thumb_force)) {
    /* Safety first: release the thumb at the largest allowed rate and restart the PD, so that
     * it does not act on a stale derivative when the force comes back into range. */
    out->thumb_increment_mdeg = -HAND_THUMB_OUTPUT_CLAMP_MDEG;
    hand_thumb_pd_init(&c->pd);
    out->flags |= HAND_CONTROL_FLAG_BACKED_OFF;
  } else {
    out->thumb_increment_mdeg = hand_thumb_pd_step(&c->pd, thumb_force);
  }
  c->thumb_wind_mdeg += out->thumb_increment_mdeg;
  if (c->thumb_wind_mdeg < 0) c->thumb_wind_mdeg = 0;
  if (c->thumb_wind_mdeg > travel) c->thumb_wind_mdeg = travel;
  out->thumb_wind_mdeg = c->thumb_wind_mdeg;
  out->thumb_pulse_us = hand_servo_wind_mdeg_to_pulse_us(HAND_THUMB_SERVO, c->thumb_wind_mdeg);
  out->thumb_tendon_um = hand_finger_pulse_to_tendon_um(HAND_THUMB_FINGER, out->thumb_pulse_us);
}
