#pragma once
// Geometry of the fan-shaped folding palm (Sec. II.B, Fig. 4c, Eq. 9), templated on the scalar.
//
// Frame j's tendon hole sits at radius l1 from the base axis, at height layer_j·d, at the signed
// angle σ_j = side_j·(ψ_j + φ_j) from +y towards +x (ψ_j the hole angle at φ = 0). A palm tendon
// runs in straight segments between consecutive holes of its route and traverses one plate of
// thickness b at every hole after the first:
//   L = Σ_k |h_k − h_{k−1}| + (m − 1)·b       (m holes on the route).
// With ψ = 0, the route {middle, index, thumb} and φ_index = 0 this is Eq. 9 exactly; for
// φ_index ≠ 0 the printed Eq. 9 writes l1²·sin²φ1 where the geometry has l1²·(sin φ1 − sin φ2)²
// (README, "Palm"); we keep the geometry.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/kinematics/rotation.hpp"

namespace foldhand::model::inline palm {

struct PalmGeometry {
  struct Frame {
    std::string name;
    int side = 0;
    int layer = 0;
    double hole_angle = 0;
    double min = 0, max = 0;  // abduction stops
  };
  struct Spring {
    int inner = -1, outer = -1;  // frame indices
    double rate = 0;             // N·m/rad
    double unloaded = 0;         // relative angle φ_outer − φ_inner at zero torque
  };
  struct Tendon {
    std::string name;
    std::vector<int> route;  // frame indices, from the fixed frame outwards
  };
  double l1 = 0, d = 0, b = 0;
  double pulley_radius = 0;
  double servo_travel = 0;  // palm servo's angular travel (rad)
  std::vector<Frame> frames;
  std::vector<Spring> springs;
  std::vector<Tendon> tendons;
  std::vector<int> moving;  // frames with side ≠ 0: the equilibrium's unknowns, in frame order
};

// Throws std::invalid_argument on names that do not resolve (the hand loader validates first).
PalmGeometry make_palm_geometry(const Hand& hand);

// Hole centre of frame j at abduction φ (palm base frame).
template <typename T>
Vec3<T> hole_position(const PalmGeometry& g, int j, const T& phi) {
  using std::cos;
  using std::sin;
  const auto& f = g.frames[static_cast<size_t>(j)];
  const T sigma = f.side == 0 ? T(f.hole_angle) : T(double(f.side)) * (T(f.hole_angle) + phi);
  return Vec3<T>(T(g.l1) * sin(sigma), T(g.l1) * cos(sigma), T(f.layer * g.d));
}

// Length of palm tendon t for frame angles `phi` (one per frame, the fixed frame's ignored).
template <typename T>
T tendon_length(const PalmGeometry& g, int t, const T* phi) {
  using std::sqrt;
  const auto& route = g.tendons[static_cast<size_t>(t)].route;
  T length = T(0);
  Vec3<T> prev = hole_position(g, route[0], phi[route[0]]);
  for (size_t k = 1; k < route.size(); ++k) {
    const Vec3<T> h = hole_position(g, route[k], phi[route[k]]);
    const Vec3<T> dh = h - prev;
    length = length + sqrt(dh.squaredNorm()) + T(g.b);
    prev = h;
  }
  return length;
}

// Elastic energy of the palm springs: Σ ½ k (u − (φ_outer − φ_inner))².
template <typename T>
T palm_spring_energy(const PalmGeometry& g, const T* phi) {
  T e = T(0);
  for (const auto& s : g.springs) {
    const T rel = phi[s.outer] - phi[s.inner];
    const T w = T(s.unloaded) - rel;
    e = e + T(0.5 * s.rate) * w * w;
  }
  return e;
}

// Eq. 9 as printed: thumb-side tendon length through the middle, index and thumb holes.
inline double eq9_printed_length(double phi2, double phi1, double d, double l1, double b) {
  const double s1 = std::sin(phi1), s2 = std::sin(phi2);
  const double c1 = std::cos(phi1), c2 = std::cos(phi2);
  return std::sqrt(d * d + l1 * l1 * s1 * s1 + l1 * l1 * (c2 - c1) * (c2 - c1)) +
         std::sqrt(d * d + l1 * l1 * s2 * s2 + l1 * l1 * (1 - c2) * (1 - c2)) + 2 * b;
}

}  // namespace foldhand::model::inline palm
