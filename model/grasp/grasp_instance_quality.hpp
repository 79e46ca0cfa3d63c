#pragma once
// All metrics of one grasp instance: the grasp-matrix metrics (SSV, VM, isotropy; Eq. 6–8,
// model/grasp/grasp_quality.hpp) and, optionally, the Ferrari–Canny ε and force closure of the
// grasp wrench space (model/grasp/grasp_wrench_space.hpp). Apart from grasp_quality.hpp because
// ε needs Qhull's 6-D hull: this part belongs to the solvers library, the matrix metrics to the
// core (CMakeLists.txt, "Model libraries").
#include <Eigen/Core>

#include "model/grasp/contact.hpp"
#include "model/grasp/grasp_quality.hpp"
#include "model/grasp/grasp_wrench_space.hpp"

namespace foldhand::model::grasp {

// Default Coulomb coefficient for the quality command and for callers without their own: 0.5, a
// conservative value for a silicone-rubber skin (Smooth-Sil class, Shore A 60) on dry rigid
// objects, whose measured μ is typically 0.5–1 and higher; a low μ makes ε pessimistic, not
// optimistic.
inline constexpr double kDefaultFrictionCoefficient = 0.5;

struct GraspQualityOptions {
  WrenchSpaceOptions wrench{kDefaultFrictionCoefficient, 8, 0.0};
  bool compute_epsilon = true;  // ε needs a 6-D hull: ≈0.5–15 ms vs ≈2–3 µs for the rest
};

struct GraspQuality {
  Eigen::Matrix<double, 6, 1> singular_values = Eigen::Matrix<double, 6, 1>::Zero();
  double ssv = 0;
  double vm = 0;
  double isotropy = 0;
  double epsilon = 0;          // 0 unless computed and force closure
  bool force_closure = false;  // false when ε was not computed
  bool epsilon_computed = false;
  double torque_length_m = 0;  // L used by ε
  HullStatus hull_status = HullStatus::kDegenerate;
};

// All metrics of one grasp instance. Throws std::invalid_argument for a zero normal, μ < 0 or
// K < 3 (only when ε is computed: G ignores the normals).
GraspQuality evaluate_grasp_quality(const ContactSet& contacts, const Eigen::Vector3d& center,
                                    const GraspQualityOptions& options = {});

}  // namespace foldhand::model::grasp
