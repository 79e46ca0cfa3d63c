#pragma once
// Option checks shared by the torsion and extension spring calculators: a refused value names the
// command-line option it came from.
#include <cmath>
#include <cstdio>
#include <string>

#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"
#include "optimize/springs/torsion.hpp"

namespace foldhand::optimize::springs::detail {

inline std::string fmt(double v) {
  return io::fmt("%g", v);
}

inline void require(bool ok, const char* key, const std::string& msg) {
  if (!ok) throw InputError("command line", 0, key, msg);
}

// Plausibility caps of a wound spring (well beyond any hand's springs and the hand file's own
// bounds, model/hand/hand-file.md): they keep d⁴ and the stresses far from overflow.
inline constexpr double kMaxWireM = 50e-3, kMaxOuterDiameterM = 1.0, kMaxCoils = 1e4;

inline void require_spring_size(double d, double od, double coils, const char* wire_key,
                                const char* od_key, const char* coils_key) {
  require(d <= kMaxWireM, wire_key, "wire diameter must be ≤ 50 mm (got " + fmt(d * 1e3) + " mm)");
  require(od <= kMaxOuterDiameterM, od_key,
          "outer diameter must be ≤ 1000 mm (got " + fmt(od * 1e3) + " mm)");
  require(coils <= kMaxCoils, coils_key, "coil count must be ≤ 10000 (got " + fmt(coils) + ")");
}

// The wound body of any helical spring: wire d > 0, outer diameter above d, a spring index a
// coiler can wind (require_spring_index, torsion.hpp), a positive coil count, within the caps.
inline void require_coil_body(double d, double od, double coils, double min_index,
                              const char* wire_key, const char* od_key, const char* coils_key) {
  require(std::isfinite(d) && d > 0, wire_key,
          "wire diameter must be > 0 (got " + fmt(d * 1e3) + " mm)");
  require(std::isfinite(od) && od > d, od_key,
          "outer diameter must exceed the wire diameter (got OD " + fmt(od * 1e3) + " mm, d " +
              fmt(d * 1e3) + " mm)");
  // C = 1 makes the Wahl factor singular; no coiler winds below C ≈ 4 (torsion.hpp).
  require_spring_index(d, od, min_index, od_key);
  require(std::isfinite(coils) && coils > 0, coils_key,
          "coil count must be > 0 (got " + fmt(coils) + ")");
  require_spring_size(d, od, coils, wire_key, od_key, coils_key);
}

}  // namespace foldhand::optimize::springs::detail
