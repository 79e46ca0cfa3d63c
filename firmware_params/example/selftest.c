/* Self-test of the generated header, built twice from the same source: for the Cortex-M3 (run
 * under qemu-system-arm with semihosting) and for the host. Both print the same lines; the test
 * (tests/firmware) requires the two outputs to be identical byte for byte and checks the host's
 * numbers against the double-precision model (the host C build runs under UBSan, which turns
 * any signed overflow or bad shift in the header's arithmetic into a failure).
 *
 * Lines:  H <schema> <hash32>
 *         F <sensor> <adc> <force_mn>          every code 0…4095, then 4096 and 65535
 *         P <k> <force_mn> <increment_mdeg>    PD steps on a random walk of forces
 *         S <servo> <pulse_us> <wind_mdeg> <pulse_back_us>
 *         T <finger> <pulse_us> <tendon_um> <pulse_back_us>
 *         A <frame> <pulse_us> <angle_mdeg>    palm table (when HAND_PALM_AVAILABLE)
 *         B <frame> <angle_mdeg> <pulse_us>
 *         X ...                                 extreme arguments (clamping, no overflow)
 *         C <k> <flags> <increment_mdeg> <wind_mdeg> <pulse_us> <tendon_um>   control steps
 *         END                                                                                 */
#include <stdint.h>

#include "control_step.h"
#include "hand_params.h"
#include "platform.h"

static char buf[512];
static unsigned len;

static void flush(void) {
  buf[len] = 0;
  if (len) platform_write(buf);
  len = 0;
}
static void put_char(char ch) {
  if (len + 2 >= sizeof buf) flush();
  buf[len++] = ch;
}
static void put_str(const char* s) {
  while (*s) put_char(*s++);
}
static void put_int(int64_t v) {
  char tmp[24];
  int n = 0;
  uint64_t m = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
  if (v < 0) put_char('-');
  do {
    tmp[n++] = (char)('0' + (int)(m % 10u));
    m /= 10u;
  } while (m);
  while (n) put_char(tmp[--n]);
}
static void put_hex32(uint32_t v) {
  int i;
  for (i = 28; i >= 0; i -= 4) put_char("0123456789abcdef"[(v >> i) & 15u]);
}
static void line(char tag, int n, const int64_t* v) {
  int i;
  put_char(tag);
  for (i = 0; i < n; ++i) {
    put_char(' ');
    put_int(v[i]);
  }
  put_char('\n');
}

static uint32_t lcg_state = 12345u;
static uint32_t lcg(void) {
  lcg_state = lcg_state * 1664525u + 1013904223u;
  return lcg_state >> 8;
}

int selftest_main(void) {
  int64_t v[6];
  int32_t k;
  uint8_t s;
  put_str("H ");
  put_int(HAND_PARAMS_SCHEMA_VERSION);
  put_char(' ');
  put_hex32(HAND_PARAMS_SOURCE_HASH32);
  put_char('\n');

  for (s = 0; s < HAND_SENSOR_COUNT; ++s) {
    int32_t adc;
    for (adc = 0; adc <= 4097; ++adc) {
      const uint16_t code = (uint16_t)(adc <= 4096 ? adc : 65535);
      v[0] = s;
      v[1] = code;
      v[2] = hand_adc_to_force_mn(s, code);
      line('F', 3, v);
    }
  }

  {
    hand_thumb_pd_state pd;
    hand_thumb_pd_init(&pd);
    int32_t walk = HAND_THUMB_FORCE_SETPOINT_MN;
    for (k = 0; k < 300; ++k) {
      /* A random walk around the setpoint (±150 mN per step) with a jump every 25 steps, so both
       * the unclamped law and the clamp are exercised. */
      int32_t f;
      walk += (int32_t)(lcg() % 301u) - 150;
      if (k % 25 == 12) walk += (k % 50 == 12) ? 3000 : -3000;
      if (walk < -500) walk = -500;
      if (walk > 8000) walk = 8000;
      f = walk;
      if (k % 50 == 17) f = HAND_FORCE_SATURATED_MN;
      if (k % 50 == 31) f = HAND_FORCE_INVALID_SENSOR_MN;
      if (k % 50 == 40) f = HAND_THUMB_FORCE_SETPOINT_MN;
      v[0] = k;
      v[1] = f;
      v[2] = hand_thumb_pd_step(&pd, f);
      line('P', 3, v);
    }
  }

  for (s = 0; s < HAND_SERVO_COUNT; ++s) {
    int32_t p;
    for (p = hand_servo_pulse_min_us[s] - 20; p <= hand_servo_pulse_max_us[s] + 20; p += 7) {
      v[0] = s;
      v[1] = p;
      v[2] = hand_servo_pulse_to_wind_mdeg(s, p);
      v[3] = hand_servo_wind_mdeg_to_pulse_us(s, (int32_t)v[2]);
      line('S', 4, v);
    }
    /* Arguments far outside the range must clamp, not overflow. */
    v[0] = s;
    v[1] =
        hand_servo_pulse_to_wind_mdeg(s, INT32_MIN) + hand_servo_pulse_to_wind_mdeg(s, INT32_MAX);
    v[2] = hand_servo_wind_mdeg_to_pulse_us(s, INT32_MIN);
    v[3] = hand_servo_wind_mdeg_to_pulse_us(s, INT32_MAX);
    v[4] = hand_finger_tendon_um_to_pulse_us(0, INT32_MIN) +
           hand_finger_pulse_to_tendon_um(0, INT32_MAX);
    line('X', 5, v);
  }
  for (s = 0; s < HAND_FINGER_COUNT; ++s) {
    const uint8_t sv = hand_finger_servo[s];
    int32_t p;
    for (p = hand_servo_pulse_min_us[sv] - 20; p <= hand_servo_pulse_max_us[sv] + 20; p += 7) {
      v[0] = s;
      v[1] = p;
      v[2] = hand_finger_pulse_to_tendon_um(s, p);
      v[3] = hand_finger_tendon_um_to_pulse_us(s, (int32_t)v[2]);
      line('T', 4, v);
    }
  }
#if HAND_PALM_AVAILABLE
  for (s = 0; s < HAND_PALM_FRAME_COUNT; ++s) {
    const uint8_t sv = HAND_PALM_SERVO;
    int32_t p, a;
    for (p = hand_servo_pulse_min_us[sv] - 20; p <= hand_servo_pulse_max_us[sv] + 20; p += 5) {
      v[0] = s;
      v[1] = p;
      v[2] = hand_palm_frame_angle_at_pulse_mdeg(s, p);
      line('A', 3, v);
    }
    v[0] = s;
    v[1] = hand_palm_frame_angle_at_pulse_mdeg(s, INT32_MIN);
    v[2] = hand_palm_frame_angle_at_pulse_mdeg(s, INT32_MAX);
    v[3] = hand_palm_pulse_for_frame_angle_us(s, INT32_MIN);
    v[4] = hand_palm_pulse_for_frame_angle_us(s, INT32_MAX);
    line('X', 5, v);
    for (a = -1000; a <= 50000; a += 250) {
      v[0] = s;
      v[1] = a;
      v[2] = hand_palm_pulse_for_frame_angle_us(s, a);
      line('B', 3, v);
    }
  }
#endif

  {
    hand_controller c;
    hand_control_output out;
    uint16_t adc[HAND_SENSOR_COUNT];
    hand_controller_init(&c, 30000);
    for (k = 0; k < 200; ++k) {
      for (s = 0; s < HAND_SENSOR_COUNT; ++s) adc[s] = (uint16_t)(lcg() % 700u);
      /* The thumb reading sweeps slowly with noise; now and then a saturated sample. */
      adc[HAND_THUMB_SENSOR] = (uint16_t)((k * 23) % 2600 + lcg() % 40u);
      if (k % 37 == 5) adc[HAND_THUMB_SENSOR] = 4095;
      hand_control_step(&c, adc, &out);
      v[0] = k;
      v[1] = out.flags;
      v[2] = out.thumb_increment_mdeg;
      v[3] = out.thumb_wind_mdeg;
      v[4] = out.thumb_pulse_us;
      v[5] = out.thumb_tendon_um;
      line('C', 6, v);
    }
  }
  put_str("END\n");
  flush();
  return 0;
}
