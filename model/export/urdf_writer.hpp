#pragma once
// URDF (ROS's robot description) of a hand: links with box visuals, collisions and inertias,
// revolute joints with their limits, fixed links for each fingertip and pad. URDF has no springs
// or tendons: those stay in the header comment (and in the MJCF export).
#include <string>

#include "model/export/hand_description.hpp"

namespace foldhand::model::exporting {

// `provenance` goes into the header comment (tool version, hand file and its sha256).
std::string write_urdf(const HandDescription& d, const std::string& provenance);

}  // namespace foldhand::model::exporting
