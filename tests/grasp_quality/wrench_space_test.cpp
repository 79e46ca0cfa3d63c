// Ferrari–Canny ε and force closure against an independent brute-force facet enumeration, the
// support-function bound, analytic properties (rigid-motion and scale invariance, monotonicity in
// μ) and textbook force-closure cases.
#include <gtest/gtest.h>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "model/grasp/convex_hull_6d.hpp"
#include "model/grasp/grasp_instance_quality.hpp"
#include "model/grasp/grasp_wrench_space.hpp"
#include "tests/grasp_quality/test_support.hpp"

namespace foldhand::model::grasp {
namespace {

using testing::circle_contacts;
using testing::generic_contacts;
using testing::random_rotation;
using Points = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Brute-force ε without Qhull: every facet of a full-dimensional polytope in R⁶ is a supporting
// hyperplane through 6 affinely independent points, and every such hyperplane is a facet's. So
// enumerate all 6-subsets, take the hyperplane through them (normal = generalised cross product of
// the 5 difference vectors, by cofactors), keep it if all points lie on one side, and take the
// smallest origin distance. Returns 0 when the origin is not strictly inside (or no facet exists).
double brute_force_epsilon(const Points& w) {
  const int m = static_cast<int>(w.cols());
  const double tol = 1e-10 * w.colwise().norm().maxCoeff();
  double best = std::numeric_limits<double>::infinity();
  bool any = false;
  int idx[6];
  std::function<void(int, int)> rec = [&](int start, int depth) {
    if (depth == 6) {
      Eigen::Matrix<double, 5, 6> d;
      for (int k = 1; k < 6; ++k) d.row(k - 1) = (w.col(idx[k]) - w.col(idx[0])).transpose();
      Eigen::Matrix<double, 6, 1> n;
      for (int j = 0; j < 6; ++j) {
        Eigen::Matrix<double, 5, 5> minor;
        for (int c = 0, cc = 0; c < 6; ++c)
          if (c != j) minor.col(cc++) = d.col(c);
        n(j) = ((j % 2) ? -1.0 : 1.0) * minor.determinant();
      }
      const double nn = n.norm();
      if (nn < 1e-12 * std::pow(d.norm(), 5)) return;  // affinely dependent subset
      n /= nn;
      const double b = n.dot(w.col(idx[0]));
      const Eigen::VectorXd s = (n.transpose() * w).transpose().array() - b;
      double sign;
      if (s.maxCoeff() <= tol)
        sign = 1.0;  // n is outward
      else if (s.minCoeff() >= -tol)
        sign = -1.0;
      else
        return;  // points on both sides: not a supporting hyperplane
      any = true;
      best = std::min(best, sign * b);  // signed distance of the origin inside this facet
      return;
    }
    for (int i = start; i <= m - (6 - depth); ++i) {
      idx[depth] = i;
      rec(i + 1, depth + 1);
    }
  };
  rec(0, 0);
  return (any && best > tol) ? best : 0.0;
}

// The support function h(d) = max_j d·w_j bounds the inscribed-ball radius from above.
double sampled_support_minimum(const Points& w, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    Eigen::Matrix<double, 6, 1> d;
    for (int i = 0; i < 6; ++i) d(i) = g(rng);
    d.normalize();
    best = std::min(best, (d.transpose() * w).maxCoeff());
  }
  return best;
}

TEST(FerrariCanny, ThreeFrictionalContactsOnADiscAreForceClosure) {
  const ContactSet cs = circle_contacts(3, 0.04);
  WrenchSpaceOptions opt;
  opt.mu = 0.5;
  const FerrariCanny fc = ferrari_canny(cs, Eigen::Vector3d::Zero(), opt);
  EXPECT_TRUE(fc.force_closure);
  EXPECT_EQ(fc.hull_status, HullStatus::kOk);
  EXPECT_GT(fc.epsilon, 0.0);
  EXPECT_DOUBLE_EQ(fc.torque_length_m, 0.04);
  EXPECT_NEAR(fc.epsilon, brute_force_epsilon(primitive_wrenches(cs, Eigen::Vector3d::Zero(), opt)),
              1e-9);
}

TEST(FerrariCanny, TwoFrictionlessAntipodalContactsAreNotForceClosure) {
  const ContactSet cs = {{Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(-1, 0, 0)},
                         {Eigen::Vector3d(-0.03, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  WrenchSpaceOptions opt;
  opt.mu = 0.0;
  ::testing::internal::CaptureStderr();
  const FerrariCanny fc = ferrari_canny(cs, Eigen::Vector3d::Zero(), opt);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_FALSE(fc.force_closure);
  EXPECT_EQ(fc.epsilon, 0.0);
  EXPECT_EQ(fc.hull_status, HullStatus::kDegenerate);
}

TEST(FerrariCanny, TwoFrictionalPointContactsCannotResistTwistAboutTheirLine) {
  // 16 wrenches span R⁶, but none has a moment about the x axis: the hull is flat (5-D).
  const ContactSet cs = {{Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(-1, 0, 0)},
                         {Eigen::Vector3d(-0.03, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  ::testing::internal::CaptureStderr();
  const FerrariCanny fc = ferrari_canny(cs, Eigen::Vector3d::Zero(), {0.8, 8, 0});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_FALSE(fc.force_closure);
  EXPECT_EQ(fc.epsilon, 0.0);
  EXPECT_NE(fc.hull_status, HullStatus::kOk);
}

TEST(FerrariCanny, SameSideContactsSpanButDoNotEncloseTheOrigin) {
  // Four contacts whose normals all have a +z component: the wrenches span R⁶ (the normals differ,
  // μ > 0) but every one has f_z > 0, so the origin lies outside the hull.
  const std::array<Eigen::Vector3d, 4> p = {
      Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 0.02, 0), Eigen::Vector3d(-0.02, 0, 0.005),
      Eigen::Vector3d(0, -0.02, 0)};
  const std::array<Eigen::Vector3d, 4> n = {Eigen::Vector3d(0.3, 0, 1), Eigen::Vector3d(0, 0.3, 1),
                                            Eigen::Vector3d(-0.3, 0, 1),
                                            Eigen::Vector3d(0, -0.3, 1)};
  ContactSet cs;
  for (int i = 0; i < 4; ++i) cs.push_back({p[i], n[i].normalized()});
  const FerrariCanny fc = ferrari_canny(cs, contact_centroid(cs), {0.5, 4, 0});
  EXPECT_EQ(fc.hull_status, HullStatus::kOk);
  EXPECT_FALSE(fc.force_closure);
  EXPECT_EQ(fc.epsilon, 0.0);
  EXPECT_EQ(brute_force_epsilon(primitive_wrenches(cs, contact_centroid(cs), {0.5, 4, 0})), 0.0);
}

TEST(FerrariCanny, EqualNormalsGiveAFlatWrenchSpace) {
  // With unit normal force per contact every wrench has f·n = 1 when all normals are equal: the
  // L1 wrench space lies in that hyperplane, so Qhull reports it degenerate — not force closure.
  ContactSet cs;
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 0.02, 0),
                                   Eigen::Vector3d(-0.02, 0, 0.005), Eigen::Vector3d(0, -0.02, 0)})
    cs.push_back({q, Eigen::Vector3d::UnitZ()});
  ::testing::internal::CaptureStderr();
  const FerrariCanny fc = ferrari_canny(cs, contact_centroid(cs), {0.5, 8, 0});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(fc.hull_status, HullStatus::kDegenerate);
  EXPECT_FALSE(fc.force_closure);
}

TEST(FerrariCanny, MatchesBruteForceFacetEnumeration) {
  const ContactSet cs = generic_contacts();
  const Eigen::Vector3d o = contact_centroid(cs);
  for (double mu : {0.3, 0.5, 1.0}) {
    const WrenchSpaceOptions opt{mu, 8, 0};
    const FerrariCanny fc = ferrari_canny(cs, o, opt);
    ASSERT_TRUE(fc.force_closure) << mu;
    const Points w = primitive_wrenches(cs, o, opt);
    EXPECT_NEAR(fc.epsilon, brute_force_epsilon(w), 1e-9 * fc.epsilon + 1e-12) << mu;
    // And the support-function upper bound holds for random directions.
    EXPECT_LE(fc.epsilon, sampled_support_minimum(w, 20000, 3) + 1e-12);
  }
  // Four contacts, 4-edge cones, an explicit torque length.
  ContactSet four = cs;
  four.push_back({Eigen::Vector3d(0.002, -0.001, 0.029), Eigen::Vector3d(0.1, 0, -1).normalized()});
  const WrenchSpaceOptions opt{0.4, 4, 0.05};
  const FerrariCanny fc = ferrari_canny(four, contact_centroid(four), opt);
  ASSERT_TRUE(fc.force_closure);
  EXPECT_NEAR(fc.epsilon,
              brute_force_epsilon(primitive_wrenches(four, contact_centroid(four), opt)),
              1e-9 * fc.epsilon);
}

TEST(FerrariCanny, InvariantUnderRigidMotion) {
  const ContactSet cs = generic_contacts();
  const Eigen::Vector3d o = contact_centroid(cs) + Eigen::Vector3d(0.002, -0.001, 0.001);
  const FerrariCanny ref = ferrari_canny(cs, o, {0.6, 8, 0});
  ASSERT_TRUE(ref.force_closure);
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d rot = random_rotation(rng);
    const Eigen::Vector3d t = Eigen::Vector3d::Random();
    ContactSet moved;
    for (const Contact& c : cs) moved.push_back({rot * c.position_m + t, rot * c.normal});
    const FerrariCanny fc = ferrari_canny(moved, rot * o + t, {0.6, 8, 0});
    EXPECT_TRUE(fc.force_closure);
    EXPECT_NEAR(fc.epsilon, ref.epsilon, 1e-9 * ref.epsilon) << trial;
  }
}

TEST(FerrariCanny, ScaleFreeWithDefaultTorqueLength) {
  // Torques are divided by L = max |c − o|, so scaling the whole set leaves every wrench as is.
  const ContactSet cs = generic_contacts();
  ContactSet big;
  for (const Contact& c : cs) big.push_back({7.5 * c.position_m, c.normal});
  const FerrariCanny a = ferrari_canny(cs, contact_centroid(cs), {0.5, 8, 0});
  const FerrariCanny b = ferrari_canny(big, contact_centroid(big), {0.5, 8, 0});
  EXPECT_NEAR(a.epsilon, b.epsilon, 1e-9 * a.epsilon);
  EXPECT_NEAR(b.torque_length_m, 7.5 * a.torque_length_m, 1e-12);
}

TEST(FerrariCanny, NonDecreasingInFriction) {
  // Each μ₁-edge n + μ₁d = (μ₁/μ₂)(n + μ₂d) + (1 − μ₁/μ₂)·n, and n is the mean of the μ₂ edges,
  // so the μ₁ wrench space lies inside the μ₂ one: ε cannot fall as μ grows.
  const ContactSet cs = circle_contacts(3, 0.03);
  double prev = 0;
  for (double mu : {0.1, 0.2, 0.4, 0.7, 1.0, 1.5}) {
    const FerrariCanny fc = ferrari_canny(cs, Eigen::Vector3d::Zero(), {mu, 8, 0});
    EXPECT_TRUE(fc.force_closure) << mu;
    EXPECT_GE(fc.epsilon, prev - 1e-12) << mu;
    prev = fc.epsilon;
  }
}

TEST(FerrariCanny, RejectsInvalidParametersAndNormals) {
  const ContactSet cs = circle_contacts(3, 0.03);
  EXPECT_THROW(ferrari_canny(cs, Eigen::Vector3d::Zero(), {-0.1, 8, 0}), std::invalid_argument);
  EXPECT_THROW(ferrari_canny(cs, Eigen::Vector3d::Zero(), {0.5, 2, 0}), std::invalid_argument);
  ContactSet bad = cs;
  bad[1].normal.setZero();
  EXPECT_THROW(ferrari_canny(bad, Eigen::Vector3d::Zero(), {0.5, 8, 0}), std::invalid_argument);
}

TEST(ConvexHull6d, UnitCrossPolytopeDistance) {
  // conv{±e_i} in R⁶: facets x·s = 1 for sign vectors s, distance 1/√6 from the origin.
  Points p(6, 12);
  p.setZero();
  for (int i = 0; i < 6; ++i) {
    p(i, 2 * i) = 1;
    p(i, 2 * i + 1) = -1;
  }
  const OriginHullDistance h = origin_to_hull_6d(p, 1e-12);
  EXPECT_EQ(h.status, HullStatus::kOk);
  EXPECT_TRUE(h.origin_strictly_inside);
  EXPECT_NEAR(h.signed_distance, 1.0 / std::sqrt(6.0), 1e-12);
  EXPECT_EQ(h.facets, 64);  // 2⁶ simplicial facets
  // Shifted by 2 along e_1 the origin is outside: negative distance.
  Points q = p;
  q.row(0).array() += 2.0;
  const OriginHullDistance hq = origin_to_hull_6d(q, 1e-12);
  EXPECT_EQ(hq.status, HullStatus::kOk);
  EXPECT_FALSE(hq.origin_strictly_inside);
  EXPECT_LT(hq.signed_distance, 0.0);
}

TEST(ConvexHull6d, FlatInputIsReportedNotThrownAndSilent) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0, 1);
  Points p(6, 40);
  for (int c = 0; c < 40; ++c)
    for (int r = 0; r < 6; ++r) p(r, c) = r == 5 ? 0.0 : g(rng);  // in the hyperplane x₆ = 0
  ::testing::internal::CaptureStderr();
  const OriginHullDistance h = origin_to_hull_6d(p, 1e-12);
  const OriginHullDistance few = origin_to_hull_6d(p.leftCols(5), 1e-12);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(h.status, HullStatus::kDegenerate);
  EXPECT_FALSE(h.origin_strictly_inside);
  EXPECT_EQ(few.status, HullStatus::kDegenerate);
}

TEST(GraspQuality, EvaluateCombinesMatrixMetricsAndEpsilon) {
  const ContactSet cs = generic_contacts();
  const Eigen::Vector3d o = contact_centroid(cs);
  const GraspQuality q = evaluate_grasp_quality(cs, o);
  const GraspMatrixMetrics m = grasp_matrix_metrics(cs, o);
  const FerrariCanny fc = ferrari_canny(cs, o, {kDefaultFrictionCoefficient, 8, 0});
  EXPECT_EQ(q.ssv, m.ssv);
  EXPECT_EQ(q.vm, m.vm);
  EXPECT_EQ(q.epsilon, fc.epsilon);
  EXPECT_TRUE(q.force_closure);
  EXPECT_TRUE(q.epsilon_computed);
  GraspQualityOptions no_eps;
  no_eps.compute_epsilon = false;
  const GraspQuality q2 = evaluate_grasp_quality(cs, o, no_eps);
  EXPECT_FALSE(q2.epsilon_computed);
  EXPECT_FALSE(q2.force_closure);
  EXPECT_EQ(q2.epsilon, 0.0);
}

}  // namespace
}  // namespace foldhand::model::grasp
