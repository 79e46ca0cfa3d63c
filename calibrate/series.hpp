#pragma once
// One sensor's calibration record after reading (and, for two-stream logs, alignment): the
// tester's force against the sensor's ADC code at common times, with the labels preprocessing adds.
#include <string>
#include <vector>

namespace foldhand::calibrate {
inline constexpr int kLoadingLabel = 1;
inline constexpr int kUnloadingLabel = -1;
}  // namespace foldhand::calibrate

namespace foldhand::calibrate {

struct SensorSeries {
  std::string sensor;
  std::vector<std::string> sources;  // files the samples came from
  std::vector<double> time_s;        // tester clock
  std::vector<double> force_n;
  std::vector<double> adc;
  // Set by preprocess():
  std::vector<int> branch;      // +1 loading, −1 unloading (see models.hpp Branch)
  std::vector<int> cycle;       // 0-based load cycle
  std::vector<char> saturated;  // code at full scale or at the amplifier rail
  std::vector<char> used;       // not saturated and not in an excluded conditioning cycle
  int saturation_code = 0;      // codes ≥ this are saturated
  int cycles = 0;

  size_t size() const { return force_n.size(); }
};

}  // namespace foldhand::calibrate
