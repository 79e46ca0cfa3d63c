/* hand_params_runtime.h: the integer helpers of hand_params.h, the header `foldhand firmware`
 * generates (firmware_params/README.md).
 *
 * Firmware does not include this file. The generator embeds it when it is built (CMake turns it
 * into a string, firmware_params/runtime/embed_text.cmake) and copies each section below, byte for
 * byte, into the generated header right after the tables and macros that section reads, so
 * hand_params.h stays one self-contained file. The tests compile every section through generated
 * headers: C99 and C11 (gcc, UBSan), C++11/17/20 (g++), and C99 for the Cortex-M3
 * (arm-none-eabi-gcc, run under qemu) (tests/firmware/).
 *
 * A section runs from the line after its marker comment "@section NAME" to the line before the
 * next marker; blank lines at either end belong to it. The generator refuses to start without
 * every section it needs. Everything here is integer arithmetic: the STM32F103 has no FPU.
 */
/* clang-format off */
#error "hand_params_runtime.h is copied into the generated hand_params.h: include that instead"
/* @section fixed_point: after the provenance macros */

/* Compile-time checks: C11 _Static_assert, C++11 static_assert, and for C99 a negative-size
 * array typedef (one per line, so the names never collide). */
#define HAND_CAT_(a, b) a##b
#define HAND_CAT(a, b) HAND_CAT_(a, b)
#if defined(__cplusplus) && __cplusplus >= 201103L
#define HAND_STATIC_ASSERT(cond, msg) static_assert(cond, msg)
#elif defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define HAND_STATIC_ASSERT(cond, msg) _Static_assert(cond, msg)
#else
#define HAND_STATIC_ASSERT(cond, msg) \
  typedef char HAND_CAT(hand_static_assert_line_, __LINE__)[(cond) ? 1 : -1]
#endif

/* ---- Fixed point ------------------------------------------------------------------------- */
#define HAND_Q16_ONE 65536
/* a_q16 * x / 2^16, rounded half away from zero; |x| < 2^32. Sign-magnitude, so the result does
 * not depend on how a compiler shifts negative numbers. */
static inline int64_t hand_q16_mul(int32_t a_q16, int64_t x) {
  const int64_t p = (int64_t)a_q16 * x;
  const uint64_t m = ((p < 0 ? (uint64_t)0 - (uint64_t)p : (uint64_t)p) + 32768u) >> 16;
  return p < 0 ? -(int64_t)m : (int64_t)m;
}

/* @section sensors: after the force tables and the per-sensor arrays */

/* Force in mN for an ADC code of `sensor`; HAND_FORCE_SATURATED_MN when saturated,
 * HAND_FORCE_INVALID_SENSOR_MN for an unknown sensor. */
static inline int32_t hand_adc_to_force_mn(uint8_t sensor, uint16_t adc) {
  const int32_t* table;
  uint32_t a, d, i, f, shift, step;
  if (sensor >= HAND_SENSOR_COUNT) return HAND_FORCE_INVALID_SENSOR_MN;
  if (adc >= hand_sensor_adc_saturation_counts[sensor]) return HAND_FORCE_SATURATED_MN;
  table = hand_force_tables_mn[sensor];
  a = adc;
  if (a < hand_sensor_adc_min_counts[sensor]) a = hand_sensor_adc_min_counts[sensor];
  if (a > hand_sensor_adc_max_counts[sensor]) a = hand_sensor_adc_max_counts[sensor];
  shift = hand_sensor_table_shift[sensor];
  d = a - hand_sensor_adc_min_counts[sensor];
  i = d >> shift;
  f = d & ((UINT32_C(1) << shift) - 1u);
  if (i >= (uint32_t)(HAND_FORCE_TABLE_POINTS - 1)) return table[HAND_FORCE_TABLE_POINTS - 1];
  step = (uint32_t)(table[i + 1] - table[i]); /* >= 0: the table is monotone */
  return table[i] + (int32_t)((step * f) >> shift);
}

/* @section servos: after the per-servo arrays */

/* Clamps a pulse to [PULSE_MIN, PULSE_MAX] and returns its distance (us) from the released end. */
static inline int32_t hand_servo_wind_us_(uint8_t servo, int32_t pulse_us) {
  const int32_t lo = hand_servo_pulse_min_us[servo], hi = hand_servo_pulse_max_us[servo];
  if (pulse_us < lo) pulse_us = lo;
  if (pulse_us > hi) pulse_us = hi;
  return hand_servo_direction[servo] > 0 ? pulse_us - lo : hi - pulse_us;
}
/* Pulse (us) at `wind_us` (clamped to the span) from the released end. */
static inline int32_t hand_servo_pulse_at_us_(uint8_t servo, int64_t wind_us) {
  const int32_t lo = hand_servo_pulse_min_us[servo], hi = hand_servo_pulse_max_us[servo];
  if (wind_us < 0) wind_us = 0;
  if (wind_us > hi - lo) wind_us = hi - lo;
  return hand_servo_direction[servo] > 0 ? lo + (int32_t)wind_us : hi - (int32_t)wind_us;
}
/* Winding angle (mdeg) of a servo at a pulse; 0 for an unknown servo. */
static inline int32_t hand_servo_pulse_to_wind_mdeg(uint8_t servo, int32_t pulse_us) {
  if (servo >= HAND_SERVO_COUNT) return 0;
  return (int32_t)hand_q16_mul(hand_servo_mdeg_per_us_q16[servo],
                               hand_servo_wind_us_(servo, pulse_us));
}
/* Pulse (us) for a winding angle (mdeg, clamped to the travel); 0 (no pulse) for an unknown servo. */
static inline int32_t hand_servo_wind_mdeg_to_pulse_us(uint8_t servo, int32_t wind_mdeg) {
  if (servo >= HAND_SERVO_COUNT) return 0;
  if (wind_mdeg < 0) wind_mdeg = 0;
  if (wind_mdeg > hand_servo_travel_mdeg[servo]) wind_mdeg = hand_servo_travel_mdeg[servo];
  /* us x 1000 (exact to 1/2 of its unit), then rounded to whole us: all terms are >= 0 here. */
  return hand_servo_pulse_at_us_(
      servo, ((int32_t)hand_q16_mul(hand_servo_us_per_deg_q16[servo], wind_mdeg) + 500) / 1000);
}

/* @section fingers: after the per-finger arrays */

/* Tendon travel (um) wound by a finger's servo at a pulse; 0 for an unknown finger. */
static inline int32_t hand_finger_pulse_to_tendon_um(uint8_t finger, int32_t pulse_us) {
  if (finger >= HAND_FINGER_COUNT) return 0;
  return (int32_t)hand_q16_mul(hand_finger_tendon_um_per_us_q16[finger],
                               hand_servo_wind_us_(hand_finger_servo[finger], pulse_us));
}
/* Pulse (us) winding `tendon_um` (clamped to the stroke); 0 (no pulse) for an unknown finger. */
static inline int32_t hand_finger_tendon_um_to_pulse_us(uint8_t finger, int32_t tendon_um) {
  if (finger >= HAND_FINGER_COUNT) return 0;
  if (tendon_um < 0) tendon_um = 0;
  if (tendon_um > hand_finger_tendon_stroke_um[finger])
    tendon_um = hand_finger_tendon_stroke_um[finger];
  return hand_servo_pulse_at_us_(hand_finger_servo[finger],
                                 hand_q16_mul(hand_finger_us_per_tendon_um_q16[finger], tendon_um));
}

/* @section thumb_pd: after the thumb gains and safety limits (a hand with a thumb) */

typedef struct hand_thumb_pd_state {
  int32_t prev_error_mn;
  int32_t primed; /* 0 until the first step: no derivative kick on start-up */
} hand_thumb_pd_state;

static inline void hand_thumb_pd_init(hand_thumb_pd_state* s) {
  s->prev_error_mn = 0;
  s->primed = 0;
}

/* One PD step on a thumb force reading (mN, as hand_adc_to_force_mn returns it). Returns the
 * thumb winding increment in mdeg. A saturated reading counts as a huge force (the controller
 * backs off at the clamp); an invalid one returns 0 and leaves the state untouched. Integer
 * operations only. */
static inline int32_t hand_thumb_pd_step(hand_thumb_pd_state* s, int32_t force_mn) {
  int64_t e, u;
  if (force_mn == HAND_FORCE_INVALID_SENSOR_MN) return 0;
  e = (int64_t)HAND_THUMB_FORCE_SETPOINT_MN - (int64_t)force_mn;
  if (e > HAND_THUMB_ERROR_LIMIT_MN) e = HAND_THUMB_ERROR_LIMIT_MN;
  if (e < -HAND_THUMB_ERROR_LIMIT_MN) e = -HAND_THUMB_ERROR_LIMIT_MN;
  u = hand_q16_mul(HAND_THUMB_KP_MDEG_PER_MN_Q16, e);
  if (s->primed)
    u += hand_q16_mul(HAND_THUMB_KD_PER_STEP_MDEG_PER_MN_Q16, e - (int64_t)s->prev_error_mn);
  s->prev_error_mn = (int32_t)e;
  s->primed = 1;
  if (u > HAND_THUMB_OUTPUT_CLAMP_MDEG) u = HAND_THUMB_OUTPUT_CLAMP_MDEG;
  if (u < -HAND_THUMB_OUTPUT_CLAMP_MDEG) u = -HAND_THUMB_OUTPUT_CLAMP_MDEG;
  return (int32_t)u;
}

/* @section safety: after the safety limits */
/* 1 when a fingertip reading is saturated or at/above the fingertip force limit. */
static inline int hand_force_over_limit(int32_t force_mn) {
  return force_mn >= HAND_MAX_FINGERTIP_FORCE_MN;
}

/* @section palm: after the palm fold table (only when the header carries one) */

/* Abduction (mdeg) of palm frame `frame` at palm-servo pulse `pulse_us` (clamped to the table);
 * 0 for an unknown frame. */
static inline int32_t hand_palm_frame_angle_at_pulse_mdeg(uint8_t frame, int32_t pulse_us) {
  int32_t r;
  const int32_t s = hand_palm_pulse_us[HAND_PALM_ROWS - 1] > hand_palm_pulse_us[0] ? 1 : -1;
  const int32_t first = hand_palm_pulse_us[0], last = hand_palm_pulse_us[HAND_PALM_ROWS - 1];
  if (frame >= HAND_PALM_FRAME_COUNT) return 0;
  /* Ends first, so the differences below stay small whatever the argument. */
  if (s > 0 ? pulse_us <= first : pulse_us >= first) return hand_palm_frame_angle_mdeg[frame];
  if (s > 0 ? pulse_us >= last : pulse_us <= last)
    return hand_palm_frame_angle_mdeg[(HAND_PALM_ROWS - 1) * HAND_PALM_FRAME_COUNT + frame];
  for (r = 0; r + 1 < HAND_PALM_ROWS; ++r) {
    const int32_t p0 = hand_palm_pulse_us[r], p1 = hand_palm_pulse_us[r + 1];
    if ((pulse_us - p1) * s <= 0) {
      const int32_t a0 = hand_palm_frame_angle_mdeg[r * HAND_PALM_FRAME_COUNT + frame];
      const int32_t a1 = hand_palm_frame_angle_mdeg[(r + 1) * HAND_PALM_FRAME_COUNT + frame];
      return a0 + (int32_t)(((int64_t)(a1 - a0) * (pulse_us - p0)) / (p1 - p0));
    }
  }
  return hand_palm_frame_angle_mdeg[(HAND_PALM_ROWS - 1) * HAND_PALM_FRAME_COUNT + frame];
}

/* Palm-servo pulse (us) at which frame `frame` reaches `angle_mdeg` along the table (the first
 * row segment that brackets it; clamped to the table's ends). 0 for an unknown frame. */
static inline int32_t hand_palm_pulse_for_frame_angle_us(uint8_t frame, int32_t angle_mdeg) {
  int32_t r;
  if (frame >= HAND_PALM_FRAME_COUNT) return 0;
  if (angle_mdeg <= hand_palm_frame_angle_mdeg[frame]) return hand_palm_pulse_us[0];
  for (r = 0; r + 1 < HAND_PALM_ROWS; ++r) {
    const int32_t a0 = hand_palm_frame_angle_mdeg[r * HAND_PALM_FRAME_COUNT + frame];
    const int32_t a1 = hand_palm_frame_angle_mdeg[(r + 1) * HAND_PALM_FRAME_COUNT + frame];
    if (angle_mdeg <= a1 && a1 > a0) {
      const int32_t p0 = hand_palm_pulse_us[r], p1 = hand_palm_pulse_us[r + 1];
      return p0 + (int32_t)(((int64_t)(p1 - p0) * (angle_mdeg - a0)) / (a1 - a0));
    }
  }
  return hand_palm_pulse_us[HAND_PALM_ROWS - 1];
}
/* @end */
