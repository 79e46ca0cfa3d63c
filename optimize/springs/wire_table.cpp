#include "optimize/springs/wire_table.hpp"

#include <array>

namespace foldhand::optimize::springs {

std::span<const double> standard_wire_diameters_m() {
  static constexpr std::array<double, 23> kWires = {
      0.10e-3, 0.12e-3, 0.16e-3, 0.20e-3, 0.25e-3, 0.30e-3, 0.35e-3, 0.40e-3,
      0.45e-3, 0.50e-3, 0.55e-3, 0.60e-3, 0.65e-3, 0.70e-3, 0.80e-3, 0.90e-3,
      1.00e-3, 1.10e-3, 1.20e-3, 1.40e-3, 1.60e-3, 1.80e-3, 2.00e-3};
  return kWires;
}

}  // namespace foldhand::optimize::springs
