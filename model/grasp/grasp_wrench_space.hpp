#pragma once
// The L1 grasp wrench space and the Ferrari–Canny ε metric (Ferrari & Canny 1992; the GraspIt!
// "epsilon" quality; MODEL-NOTES §2).
//
// Each contact i applies a unit normal force inside a Coulomb cone of half-angle atan μ, linearised
// as a pyramid of K edges (K = 8 by default, as GraspIt! does):
//
//     f_ik = n_i + μ (cos θ_k t_i + sin θ_k b_i),   θ_k = 2πk/K,
//
// with n_i the unit normal into the object and (t_i, b_i) a tangent basis. Each edge gives the
// primitive wrench w_ik = [f_ik; (c_i − o) × f_ik / L]. Torques are divided by a characteristic
// length L so that forces and torques share units (N): GraspIt! uses the object's maximum radius;
// here L is a parameter, by default the largest contact distance from the centre, max |c_i − o|.
//
// The L1 grasp wrench space is conv{w_ik} (sum of the contacts' normal forces ≤ 1). The grasp is
// force closure when the origin is strictly inside it, and then ε is the radius of the largest
// origin-centred ball inside: the smallest distance from the origin to a hull facet. Otherwise
// ε = 0 and force_closure = false — also when the hull is lower-dimensional (e.g. two contacts,
// or frictionless contacts too few to span R⁶).
//
// Tangent basis: t_i is the lever arm's component orthogonal to n_i, t_i ∝ r_i − (r_i·n_i) n_i
// with r_i = c_i − o, and b_i = n_i × t_i. This choice moves with the contact set, so ε is
// invariant under a rigid motion of contacts and centre together. When the lever arm is (nearly)
// parallel to the normal, t_i falls back to Eigen's unitOrthogonal(n_i), which does not rotate
// with the set: there the pyramid's orientation about n_i is arbitrary (but deterministic).
#include <Eigen/Core>

#include "model/grasp/contact.hpp"
#include "model/grasp/convex_hull_6d.hpp"

namespace foldhand::model::grasp {

struct WrenchSpaceOptions {
  double mu = 0.5;     // Coulomb friction coefficient (≥ 0); μ = 0 gives frictionless contacts
  int cone_edges = 8;  // K ≥ 3 edges of the linearised cone
  double torque_length_m = 0;  // L; ≤ 0 selects the default max |c_i − o|
};

// L as `options` resolve it for this contact set: torque_length_m if positive, else
// max |c_i − o| (1 m if every contact sits at the centre, so that the scaling stays finite).
double resolve_torque_length(const ContactSet& contacts, const Eigen::Vector3d& center,
                             const WrenchSpaceOptions& options);

// The primitive wrenches, one column per (contact, edge), contact-major. With μ = 0 each contact
// contributes its single normal wrench. Normals are normalised here; throws std::invalid_argument
// for a zero or non-finite normal, μ < 0 or K < 3.
Eigen::Matrix<double, 6, Eigen::Dynamic> primitive_wrenches(const ContactSet& contacts,
                                                            const Eigen::Vector3d& center,
                                                            const WrenchSpaceOptions& options);

struct FerrariCanny {
  double epsilon = 0;  // N (torques scaled by 1/L); 0 unless force closure
  bool force_closure = false;
  double torque_length_m = 0;  // the L used
  HullStatus hull_status = HullStatus::kDegenerate;
  int hull_facets = 0;
};

// ε and force closure. The origin counts as strictly inside when its distance to every facet
// exceeds 1e-9 × the largest primitive wrench norm (a relative tolerance: Qhull's own roundoff is
// ~1e-15 of the coordinates' scale, so 1e-9 separates "on a facet" from "inside" robustly).
FerrariCanny ferrari_canny(const ContactSet& contacts, const Eigen::Vector3d& center,
                           const WrenchSpaceOptions& options = {});

}  // namespace foldhand::model::grasp
