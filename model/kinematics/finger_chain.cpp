#include "model/kinematics/finger_chain.hpp"

#include <stdexcept>

#include "model/kinematics/rotation.hpp"

namespace foldhand::model::inline kinematics {

FingerChain make_finger_chain(const Hand& hand, int finger) {
  const Finger& f = hand.fingers.at(static_cast<size_t>(finger));
  FingerChain c;
  c.name = f.name;
  c.frame = hand.frame_index(f.frame);
  if (c.frame < 0) throw std::invalid_argument("finger '" + f.name + "': unknown frame " + f.frame);
  c.side = hand.palm.frames[static_cast<size_t>(c.frame)].side;
  if (f.phalanges.empty() || f.phalanges.size() > static_cast<size_t>(kMaxPhalanges)) {
    throw std::invalid_argument("finger '" + f.name + "': 1 to " + std::to_string(kMaxPhalanges) +
                                " phalanges supported");
  }
  c.mount_position = f.mount.position_m;
  c.mount_rotation = rot_rpy(f.mount.rpy_rad);
  c.base_axis = f.base.axis.normalized();
  c.base_min = f.base.min_rad;
  c.base_max = f.base.max_rad;
  c.n = static_cast<int>(f.phalanges.size());
  for (int k = 0; k < c.n; ++k) {
    const Phalanx& p = f.phalanges[static_cast<size_t>(k)];
    c.length[k] = p.length_m;
    c.thickness[k] = p.thickness_m;
    c.contact_at[k] = p.contact_at;
    c.joint_min[k] = p.joint_min_rad;
    c.joint_max[k] = p.joint_max_rad;
  }
  return c;
}

}  // namespace foldhand::model::inline kinematics
