#pragma once
// Item 1 of inhand_simulation.hpp: the grasp search with the palm adducted. Of the tripod
// postures that touch the sphere with all three pads, those balanced within the friction cones
// (the grasp criterion of model/grasp/grasp_feasibility.hpp, used by the grasp workspace) are
// ranked nearest the middle of every joint's range first. The earlier Ipopt formulation demanded
// a squeeze balanced by normal forces alone, which the default thumb (pointing along +y like the
// other fingers) reaches only curled past 180°; it also normalised the free-path step t2 − t,
// which vanishes when a dorsal spring has no stiffness (kd = 0 → division by zero → Ipopt's
// Invalid_Number_Detected). The search is a small deterministic grid and has neither.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "model/hand/hand.hpp"
#include "model/inhand/contact_law.hpp"
#include "model/inhand/finger_model.hpp"
#include "model/inhand/inhand_simulation.hpp"

namespace foldhand::model::inhand {

struct GraspCandidate {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::array<double, kF> beta{};
  std::array<std::array<double, kMaxPhalanges>, kF> theta{};
  double tension = 0;  // thumb tendon tension on its free closing path
  double score = 0;    // Σ (normalised distance from mid-range)² + w Σ (1 − n_i·u_i)²
};

struct GraspSearch {
  std::vector<GraspCandidate> candidates;  // balanced, best score first
  GraspSearchCounts counts;                // how many placements passed each criterion
};

// The search at frame angles `phi` (the adducted palm) for the sphere of radius P.r.
GraspSearch search_grasps(const Hand& hand, const Fingers& fingers,
                          const std::array<double, kF>& phi, const ContactParams& P,
                          const InHandOptions& opt);

// Sphere of radius r through three points: the two centres, or none when the points are
// collinear or their circumcircle is wider than the sphere. A circumcircle wider by at most
// `slack` gives one centre, the circumcentre (the sphere then misses the points by < slack).
int sphere_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   double r, Eigen::Vector3d out[2], double slack = 0);

// The index and middle normal-force pair (f_1, f_2) in [lo, hi] that leaves the most friction to
// spare, for the thumb's force f_0 = f_set. With three contacts the object's six balance rows
// A τ = −Σ f_k N_k (N_k the normal force's unit wrench, columns of A each contact's two tangent
// directions and their torques about o, torque rows ÷ L) determine the tangential forces: τ(f) =
// f_0 a_0 + f_1 a_1 + f_2 a_2 is affine in the pair, so the worst cone margin
//   m(f) = min_k (μ f_k − ‖τ_k(f)‖)
// is concave (a minimum of affine functions minus norms of affine ones) and its maximum over the
// box is found by nested golden sections (the inner maximum is concave in f_1 too). False when A
// is singular (σ_min < 1e-9 σ_max: the tangential forces are not determined by the pair).
// `t` the contact points (thumb, index, middle), `u` their inward unit normals, `o` the centre.
bool widest_margin_pair(const std::array<Eigen::Vector3d, kF>& t,
                        const std::array<Eigen::Vector3d, kF>& u, const Eigen::Vector3d& o,
                        double f_set, double mu, double lo, double hi, Eigen::Vector2d& out);

}  // namespace foldhand::model::inhand
