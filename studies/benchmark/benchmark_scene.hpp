#pragma once
// The benchmark's MuJoCo scene as MJCF text: the hand that `foldhand hand export --format mjcf`
// writes, cut into its parts, with a table, the free object and the kinematic arm that carries
// the hand palm down (Sec. IV.A). Internal to studies/benchmark (grasp_benchmark.cpp).
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "studies/benchmark/grasp_benchmark.hpp"

namespace foldhand::studies::benchmark {

// The exported hand MJCF cut into the pieces the scene reuses.
struct HandParts {
  std::string header;     // the provenance comment
  std::string defaults;   // <default> … </default>
  std::string palm_body;  // the contents of <worldbody>
  std::string rest;       // <tendon>, <equality>, <actuator> (without </mujoco>)
};

// Throws std::runtime_error when the text is not laid out as the exporter writes it.
HandParts split_hand_mjcf(const std::string& mjcf);

// The object's half extent along the vertical, as it lies on the table.
double half_height(const BenchmarkObject& o);

// The object's orientation at rest on the table, turned by `yaw` (rad) about the vertical.
Eigen::Quaterniond object_rest_quat(const BenchmarkObject& o, double yaw);

// The scene: table, object (free) at its pose, the kinematic arm carrying the hand palm down;
// `key_qpos` (if not empty) becomes the keyframe "start"; `comment` goes into the header comment.
std::string scene_xml(const HandParts& hp, const BenchmarkObject& o, double mu,
                      const GraspProtocol& p, const Eigen::Vector3d& object_pos,
                      const Eigen::Quaterniond& object_quat, const std::string& comment,
                      const std::vector<double>& key_qpos);

}  // namespace foldhand::studies::benchmark
