#include "model/grasp/grasp_instance_quality.hpp"

namespace foldhand::model::grasp {

GraspQuality evaluate_grasp_quality(const ContactSet& contacts, const Eigen::Vector3d& center,
                                    const GraspQualityOptions& options) {
  GraspQuality q;
  const GraspMatrixMetrics m = grasp_matrix_metrics(contacts, center);
  q.singular_values = m.singular_values;
  q.ssv = m.ssv;
  q.vm = m.vm;
  q.isotropy = m.isotropy;
  if (options.compute_epsilon) {
    const FerrariCanny fc = ferrari_canny(contacts, center, options.wrench);
    q.epsilon = fc.epsilon;
    q.force_closure = fc.force_closure;
    q.epsilon_computed = true;
    q.torque_length_m = fc.torque_length_m;
    q.hull_status = fc.hull_status;
  }
  return q;
}

}  // namespace foldhand::model::grasp
