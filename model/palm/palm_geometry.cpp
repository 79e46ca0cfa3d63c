#include "model/palm/palm_geometry.hpp"

#include <stdexcept>

namespace foldhand::model::inline palm {

PalmGeometry make_palm_geometry(const Hand& hand) {
  PalmGeometry g;
  const Palm& p = hand.palm;
  g.l1 = p.hole_radius_l1_m;
  g.d = p.layer_offset_d_m;
  g.b = p.plate_thickness_b_m;
  g.pulley_radius = p.pulley_radius_m;
  const int servo = hand.servo_index(p.servo);
  g.servo_travel = servo >= 0 ? hand.servos[static_cast<size_t>(servo)].travel_rad : 0.0;
  for (size_t j = 0; j < p.frames.size(); ++j) {
    const PalmFrame& f = p.frames[j];
    g.frames.push_back(
        {f.name, f.side, f.layer, f.hole_angle_rad, f.abduction_min_rad, f.abduction_max_rad});
    if (f.side != 0) g.moving.push_back(static_cast<int>(j));
  }
  auto frame = [&](const std::string& name) {
    const int i = hand.frame_index(name);
    if (i < 0) throw std::invalid_argument("palm: unknown frame '" + name + "'");
    return i;
  };
  for (const PalmSpring& s : p.springs) {
    g.springs.push_back(
        {frame(s.inner), frame(s.outer), s.spring.rate_nm_per_rad, s.spring.unloaded_angle_rad});
  }
  for (const PalmTendon& t : p.tendons) {
    PalmGeometry::Tendon td;
    td.name = t.name;
    for (const auto& n : t.route) td.route.push_back(frame(n));
    if (td.route.size() < 2)
      throw std::invalid_argument("palm tendon '" + t.name + "': route too short");
    g.tendons.push_back(td);
  }
  return g;
}

}  // namespace foldhand::model::inline palm
