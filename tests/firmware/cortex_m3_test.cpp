// The self-test program (firmware_params/example/selftest.c) built against a generated header
// for the Cortex-M3 and run under qemu-system-arm with semihosting must print exactly what the
// host build prints; the host's numbers are then checked against the double-precision model:
// every ADC code against the calibration curve, the PD steps against the one PD reference
// (model/control/thumb_pd.hpp), the servo/tendon maps against the servo geometry, the palm lookup
// against palm_fold_table.
#include <map>

#include "firmware_fixture.hpp"
#include "firmware_params/c_identifier.hpp"
#include "firmware_params/firmware_params.hpp"
#include "model/control/thumb_pd.hpp"

namespace foldhand::firmware::testing {
namespace {

struct QemuRun {
  std::string dir;
  FirmwareInputs inputs;
  GeneratedHeader header;
  std::string host, host_cxx, arm;  // program outputs
  int arm_rc = -1;
  std::string log;
};

// Lines of one tag, as integer vectors.
std::vector<std::vector<long long>> lines(const std::string& out, char tag) {
  std::vector<std::vector<long long>> v;
  std::istringstream in(out);
  std::string l;
  while (std::getline(in, l)) {
    if (l.size() < 2 || l[0] != tag || l[1] != ' ') continue;
    std::istringstream f(l.substr(2));
    std::vector<long long> row;
    long long x;
    while (f >> x) row.push_back(x);
    v.push_back(row);
  }
  return v;
}

class CortexM3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    r_ = new QemuRun;
    QemuRun& r = *r_;
    r.dir = scratch_dir("qemu");
    r.inputs = make_inputs(model::default_hand());
    r.header = generate_hand_params_header(r.inputs, HeaderOptions{});
    write_text(r.dir + "/hand_params.h", r.header.text);
    const std::string E = "'" + kExampleDir + "'";
    const std::string srcs = E + "/selftest.c " + E + "/control_step.c ";
    const std::string inc = " -I. -I" + E + " ";
    std::string log;
    const std::string cd = "cd '" + r.dir + "' && ";
    // Host, as C (under UBSan: any signed overflow or invalid shift aborts) and as C++.
    if (run(cd + "gcc -std=c99 -O2 -fsanitize=undefined -fno-sanitize-recover=undefined " +
                kStrict + inc + srcs + E +
                "/platform_host.c -o selftest_host && ./selftest_host > host.txt",
            &log) != 0)
      r.log += "host build/run failed:\n" + log;
    if (run(cd + "g++ -x c++ -std=c++17 -O2 " + kStrict + inc + srcs + E +
                "/platform_host.c -o selftest_cxx && ./selftest_cxx > host_cxx.txt",
            &log) != 0)
      r.log += "host C++ build/run failed:\n" + log;
    // Cortex-M3 image: no C library, our own vector table and linker script (STM32F103C8 sizes).
    if (run(cd + kArmCc + " -O2 -ffreestanding -nostdlib -nostartfiles -T " + E + "/cm3.ld" + inc +
                srcs + E + "/platform_semihost.c -lgcc -o selftest.elf",
            &log) != 0)
      r.log += "Cortex-M3 build failed:\n" + log;
    r.arm_rc = run(cd + "timeout 60 qemu-system-arm -M lm3s6965evb -display none -monitor none "
                        "-serial none -chardev file,id=sh,path=arm.txt "
                        "-semihosting-config enable=on,target=native,chardev=sh "
                        "-kernel selftest.elf",
                   &log);
    if (r.arm_rc != 0) r.log += "qemu failed:\n" + log;
    r.host = read_text(r.dir + "/host.txt");
    r.host_cxx = read_text(r.dir + "/host_cxx.txt");
    r.arm = read_text(r.dir + "/arm.txt");
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(r_->dir);
    delete r_;
  }
  static QemuRun* r_;
};
QemuRun* CortexM3::r_ = nullptr;

TEST_F(CortexM3, QemuOutputEqualsHostBitForBit) {
  ASSERT_TRUE(r_->log.empty()) << r_->log;
  EXPECT_EQ(r_->arm_rc, 0);
  ASSERT_GT(r_->host.size(), 100000u);
  EXPECT_EQ(r_->host.substr(r_->host.size() - 4), "END\n");
  EXPECT_TRUE(r_->arm == r_->host) << "Cortex-M3 and host outputs differ";
  EXPECT_TRUE(r_->host_cxx == r_->host) << "C++ and C host outputs differ";
  // The hash the firmware reports is the generator's.
  EXPECT_EQ(r_->arm.substr(0, 13), "H " + std::to_string(kHeaderSchemaVersion) + " " +
                                       r_->header.source_hash.substr(0, 8) + "\n");
}

TEST_F(CortexM3, ImageFitsTheStm32f103c8) {
  std::string log;
  ASSERT_EQ(run("arm-none-eabi-size -A '" + r_->dir + "/selftest.elf'", &log), 0) << log;
  // The linker script has the STM32F103C8's 64 KB flash and 20 KB RAM: it linked, so it fits.
  EXPECT_NE(log.find(".isr_vector"), std::string::npos) << log;
}

// All 4096 codes of every sensor against the double-precision calibration: max error ≤ 0.5 % FS;
// codes at or above saturation give the saturation code.
TEST_F(CortexM3, ForceConversionWithinHalfPercentOfFullScale) {
  ASSERT_TRUE(r_->log.empty()) << r_->log;
  const auto F = lines(r_->host, 'F');
  const auto& hand = r_->inputs.hand;
  ASSERT_EQ(F.size(), hand.sensors.size() * 4098);
  std::map<int, double> worst;
  for (const auto& row : F) {
    ASSERT_EQ(row.size(), 3u);
    const int s = static_cast<int>(row[0]);
    const int adc = static_cast<int>(row[1]);
    const calibrate::SensorCalibration& cal = *r_->inputs.calibration.find(hand.sensors[s].name);
    if (adc >= cal.adc_saturation) {
      EXPECT_EQ(row[2], 2147483647LL) << "sensor " << s << " code " << adc;
      continue;
    }
    // The header never returns a negative force: the curve clamped at 0 N is the reference.
    const double ref = std::max(0.0, cal.force_n(std::clamp(adc, cal.adc_min, cal.adc_max)));
    const double err = std::abs(row[2] / 1000.0 - ref) / cal.full_scale_n * 100.0;
    worst[s] = std::max(worst[s], err);
  }
  for (size_t s = 0; s < hand.sensors.size(); ++s) {
    EXPECT_LE(worst[s], 0.5) << hand.sensors[s].name;
    // The generator's own figure is the same measurement.
    EXPECT_NEAR(worst[s], r_->header.force_tables[s].max_error_percent_fs, 1e-9);
    std::cout << "[ table    ] " << hand.sensors[s].name << " ("
              << r_->inputs.calibration.sensors[s].model << "): max error " << worst[s]
              << " % FS\n";
  }
}

// The one PD reference (model/control/thumb_pd.hpp, which the in-hand simulator runs) against the
// header's integer step: with the header's quantised gains in mN and mdeg the two may differ by
// the rounding of two Q16 products (≤ 1 mdeg); with the hand's own gains in N and deg, by the gain
// quantisation (2^-17 per unit of |e| and |Δe|) and the setpoint's rounding to whole mN on top.
TEST_F(CortexM3, PdStepsMatchThePdReference) {
  ASSERT_TRUE(r_->log.empty()) << r_->log;
  const auto P = lines(r_->host, 'P');
  ASSERT_EQ(P.size(), 300u);
  namespace ctl = model::control;
  const ThumbControl t = *compute_firmware_params(r_->inputs, HeaderOptions{}).thumb;
  ctl::ThumbPd quantised;
  quantised.setpoint = t.force_setpoint_mn;
  quantised.kp = t.kp_mdeg_per_mn_q16 / 65536.0;
  quantised.period_s = t.loop_period_us * 1e-6;
  quantised.kd = t.kd_per_step_mdeg_per_mn_q16 / 65536.0 * quantised.period_s;
  quantised.output_clamp = t.output_clamp_mdeg;
  quantised.error_limit = t.error_limit_mn;
  ctl::ThumbPd exact = ctl::thumb_pd_from_control(r_->inputs.hand.control);
  exact.error_limit = t.error_limit_mn / 1000.0;
  ctl::ThumbPdState<double> sq, se;
  double prev_e = 0;
  int saturated = 0, clamped = 0, inside = 0;
  for (const auto& row : P) {
    const long long force = row[1];
    if (force == -2147483648LL) {  // invalid reading: no output, state kept
      EXPECT_EQ(row[2], 0);
      continue;
    }
    const bool first = !sq.primed;
    const double u = ctl::thumb_pd_step(quantised, double(force), sq);
    const double u_exact = 1000 * ctl::thumb_pd_step(exact, force / 1000.0, se);
    EXPECT_LE(std::abs(row[2] - u), 1.0) << "step " << row[0];
    const double e = sq.prev_error, de = first ? 0 : e - prev_e;
    prev_e = e;
    const double slack = 1.0 + (std::abs(e) + std::abs(de)) / 131072 +
                         exact.kp * std::abs(exact.setpoint * 1000 - t.force_setpoint_mn);
    EXPECT_LE(std::abs(row[2] - u_exact), slack) << "step " << row[0];
    if (force == 2147483647LL) ++saturated;
    if (std::abs(u) >= t.output_clamp_mdeg)
      ++clamped;
    else
      ++inside;
  }
  EXPECT_GT(saturated, 0);
  EXPECT_GT(clamped, 0);
  EXPECT_GT(inside, 50) << "the sequence should exercise the unclamped law";
}

TEST_F(CortexM3, ServoAndTendonMapsMatchTheGeometry) {
  ASSERT_TRUE(r_->log.empty()) << r_->log;
  const auto& hand = r_->inputs.hand;
  for (const auto& row : lines(r_->host, 'S')) {
    const auto& s = hand.servos[row[0]];
    const double p = std::clamp(double(row[1]), s.pulse_min_us, s.pulse_max_us);
    const double wind_us = s.direction > 0 ? p - s.pulse_min_us : s.pulse_max_us - p;
    const double mdeg = wind_us / (s.pulse_max_us - s.pulse_min_us) * s.travel_rad * 180000 / M_PI;
    EXPECT_LE(std::abs(row[2] - mdeg), 1.0) << "servo " << row[0] << " pulse " << row[1];
    EXPECT_EQ(row[3], std::llround(p)) << "round trip, servo " << row[0];
  }
  for (const auto& row : lines(r_->host, 'T')) {
    const auto& f = hand.fingers[row[0]];
    const auto& s = hand.servos[hand.servo_index(f.servo)];
    const double p = std::clamp(double(row[1]), s.pulse_min_us, s.pulse_max_us);
    const double wind_us = s.direction > 0 ? p - s.pulse_min_us : s.pulse_max_us - p;
    const double um =
        wind_us / (s.pulse_max_us - s.pulse_min_us) * s.travel_rad * f.tendon_pulley_radius_m * 1e6;
    EXPECT_LE(std::abs(row[2] - um), 1.0) << "finger " << row[0] << " pulse " << row[1];
    EXPECT_LE(std::abs(row[3] - p), 1.0) << "round trip, finger " << row[0];
  }
}

TEST_F(CortexM3, PalmLookupReproducesTheEquilibriumTable) {
  ASSERT_TRUE(r_->log.empty()) << r_->log;
  ASSERT_TRUE(r_->inputs.palm.has_value());
  const auto& hand = r_->inputs.hand;
  const auto& table = *r_->inputs.palm;
  const auto& s = hand.servos[hand.servo_index(hand.palm.servo)];
  std::map<std::pair<int, long long>, long long> at;
  for (const auto& row : lines(r_->host, 'A')) at[{int(row[0]), row[1]}] = row[2];
  int checked = 0;
  // At each row's pulse the lookup must give the row's equilibrium angles (to the rounding of the
  // pulse to whole µs times the local slope, and of the angle to 1 mdeg).
  for (const auto& row : table.rows) {
    const double du = row.servo_angle_rad / s.travel_rad * (s.pulse_max_us - s.pulse_min_us);
    const double pulse = s.direction > 0 ? s.pulse_max_us - du : s.pulse_min_us + du;
    const long long p = std::llround(pulse);
    for (size_t f = 0; f < hand.palm.frames.size(); ++f) {
      auto it = at.find({int(f), p});
      if (it == at.end()) continue;  // the self-test samples every 5 µs
      const double ref = row.frame_angles_rad[f] * 180000 / M_PI;
      EXPECT_LE(std::abs(it->second - ref), 1.0 + 250.0 * std::abs(pulse - p))
          << "frame " << f << " pulse " << p;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
  // Fully wound → adducted (every frame at its compression stop, 0).
  const long long wound = std::llround(s.direction > 0 ? s.pulse_max_us : s.pulse_min_us);
  for (size_t f = 0; f < hand.palm.frames.size(); ++f) EXPECT_EQ(at.at({int(f), wound}), 0);
}

TEST_F(CortexM3, ControlStepKeepsItsInvariants) {
  ASSERT_TRUE(r_->log.empty()) << r_->log;
  const auto C = lines(r_->host, 'C');
  ASSERT_EQ(C.size(), 200u);
  const auto& hand = r_->inputs.hand;
  const auto& s = hand.servos[hand.servo_index(hand.fingers[0].servo)];
  const double travel = s.travel_rad * 180000 / M_PI;
  long long wind = 30000;
  int backed_off = 0;
  for (const auto& row : C) {
    const long long flags = row[1], inc = row[2];
    EXPECT_LE(std::abs(inc), std::llround(hand.control.output_clamp_deg * 1000));
    if (flags & 4) {
      EXPECT_EQ(inc, -std::llround(hand.control.output_clamp_deg * 1000));
      ++backed_off;
    }
    if (flags & 1) {
      EXPECT_TRUE(flags & 4) << "a saturated thumb must back off";
    }
    wind = std::clamp<long long>(wind + inc, 0, std::llround(travel));
    EXPECT_EQ(row[3], wind);
    const double du = wind / travel * (s.pulse_max_us - s.pulse_min_us);
    const double pulse = s.direction > 0 ? s.pulse_min_us + du : s.pulse_max_us - du;
    EXPECT_LE(std::abs(row[4] - pulse), 1.0);
  }
  EXPECT_GT(backed_off, 0);
}

}  // namespace
}  // namespace foldhand::firmware::testing
