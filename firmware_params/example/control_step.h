/* A firmware-side control-loop step built on the generated hand_params.h: read the fingertip
 * ADC codes, convert them to force, run the thumb force PD (Sec. III.C of the paper), enforce the
 * fingertip force limit, and produce the thumb servo pulse. Pure logic, no hardware access: the
 * firmware's timer interrupt calls hand_control_step once per HAND_THUMB_LOOP_PERIOD_US with the
 * latest ADC samples and writes thumb_pulse_us to the thumb servo's PWM compare register. */
#ifndef HAND_EXAMPLE_CONTROL_STEP_H
#define HAND_EXAMPLE_CONTROL_STEP_H

#include <stdint.h>

#include "hand_params.h"

#define HAND_CONTROL_FLAG_SATURATED 1u  /* thumb sensor saturated */
#define HAND_CONTROL_FLAG_OVER_LIMIT 2u /* some fingertip at or above the force limit */
/* the step released the thumb instead of running the PD */
#define HAND_CONTROL_FLAG_BACKED_OFF 4u

typedef struct hand_controller {
  hand_thumb_pd_state pd;
  int32_t thumb_wind_mdeg; /* commanded winding of the thumb servo, [0, travel] */
} hand_controller;

typedef struct hand_control_output {
  int32_t force_mn[HAND_SENSOR_COUNT];
  int32_t thumb_increment_mdeg;
  int32_t thumb_wind_mdeg;
  int32_t thumb_pulse_us;
  int32_t thumb_tendon_um;
  uint32_t flags;
} hand_control_output;

void hand_controller_init(hand_controller* c, int32_t thumb_wind_mdeg);
void hand_control_step(hand_controller* c, const uint16_t adc[HAND_SENSOR_COUNT],
                       hand_control_output* out);

#endif
