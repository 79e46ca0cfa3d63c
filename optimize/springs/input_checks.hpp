#pragma once
// Option checks shared by the torsion and extension spring calculators: a refused value names the
// command-line option it came from.
#include <cstdio>
#include <string>

#include "model/io/input_error.hpp"
#include "model/io/text_format.hpp"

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

}  // namespace foldhand::optimize::springs::detail
