// Grasp matrix (Eq. 6) and its singular-value metrics against hand-derived closed forms, an
// explicit JacobiSVD of G, and finite differences for the Jet path.
#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "model/grasp/grasp_matrix.hpp"
#include "model/grasp/grasp_quality.hpp"
#include "tests/grasp_quality/test_support.hpp"

namespace foldhand::model::grasp {
namespace {

using testing::circle_contacts;
using testing::generic_contacts;
using testing::random_contacts;
using testing::random_rotation;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// All six singular values of G by an SVD of G itself, ascending, padded with zeros when 3N < 6.
Vec6 jacobi_singular_values(const GraspMatrix& g) {
  Vec6 s = Vec6::Zero();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(g);
  const Eigen::VectorXd v = svd.singularValues();  // descending
  for (Eigen::Index i = 0; i < v.size() && i < 6; ++i) s(5 - i) = v(i);
  return s;
}

TEST(GraspMatrix, BlockIsIdentityOverSkewOfLeverArm) {
  const Eigen::Vector3d c(0.01, -0.02, 0.03), o(0.002, 0.001, -0.004), f(0.3, -1.2, 0.7);
  const Eigen::Matrix<double, 6, 3> b = grasp_matrix_block<double>(c, o);
  const Vec6 w = b * f;
  // Independent: the wrench of force f at c about o is [f; (c − o) × f].
  EXPECT_LT((w.head<3>() - f).norm(), 1e-15);
  EXPECT_LT((w.tail<3>() - (c - o).cross(f)).norm(), 1e-15);
}

TEST(GraspMatrix, GramClosedFormMatchesExplicitProduct) {
  std::mt19937_64 rng(7);
  for (int n : {1, 2, 3, 6, 10}) {
    const ContactSet cs = random_contacts(rng, n, 0.04);
    const Eigen::Vector3d o(0.01, -0.005, 0.02);
    const GraspMatrix g = grasp_matrix(cs, o);
    ASSERT_EQ(g.rows(), 6);
    ASSERT_EQ(g.cols(), 3 * n);
    const Matrix6<double> explicit_gram = g * g.transpose();
    EXPECT_LT((grasp_gram(cs, o) - explicit_gram).norm(), 1e-14) << n;
    const std::vector<Eigen::Vector3d> p = contact_positions(cs);
    EXPECT_LT((grasp_gram<double>(std::span<const Eigen::Vector3d>(p), o) - explicit_gram).norm(),
              1e-14);
  }
}

// Three contacts 120° apart on a circle of radius r (z = 0), centre o at the circle's centre.
// r_i = r(cos a_i, sin a_i, 0): s = Σ r_i = 0, so G Gᵀ = diag(3·I₃, M) with
// M = Σ(|r_i|² I − r_i r_iᵀ) = 3r² I − r² diag(Σcos², Σsin², 0) = 3r² I − r² diag(3/2, 3/2, 0)
//   = r² diag(3/2, 3/2, 3).
// σ = {r√(3/2), r√(3/2), r√3, √3, √3, √3}; VM = 3^{3/2} · (3/2) r² · √3 r = 13.5 r³.
TEST(GraspMatrixMetrics, ThreeContactsOnACircleClosedForm) {
  const double r = 0.04;
  const ContactSet cs = circle_contacts(3, r);
  const GraspMatrixMetrics m = grasp_matrix_metrics(cs, Eigen::Vector3d::Zero());
  Vec6 expected;
  expected << r * std::sqrt(1.5), r * std::sqrt(1.5), r * std::sqrt(3.0), std::sqrt(3.0),
      std::sqrt(3.0), std::sqrt(3.0);
  EXPECT_LT((m.singular_values - expected).norm(), 1e-12);
  EXPECT_NEAR(m.ssv, r * std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(m.vm, 13.5 * r * r * r, 1e-15);
  EXPECT_NEAR(m.isotropy, r * std::sqrt(1.5) / std::sqrt(3.0), 1e-12);
}

// Same circle, centre lifted to o = (0, 0, h): r_i = (r cos a_i, r sin a_i, −h), s = (0, 0, −3h),
// M = diag(3r²/2 + 3h², 3r²/2 + 3h², 3r²). The coupling −S(s) = 3h·S(e_z) pairs f_x with τ_y and
// f_y with τ_x, each pair with the 2×2 block [[3, ∓3h], [∓3h, 3r²/2 + 3h²]]; f_z (λ = 3) and τ_z
// (λ = 3r²) stay alone. Each pair: λ± = (a + d)/2 ± √(((a − d)/2)² + 9h²), λ+·λ− = 9r²/2, so
// VM² = 3 · 3r² · (9r²/2)² — the same 13.5 r³ as with o at the centre.
TEST(GraspMatrixMetrics, OffsetCentreCouplingClosedForm) {
  const double r = 0.035, h = 0.02;
  const ContactSet cs = circle_contacts(3, r);
  const GraspMatrixMetrics m = grasp_matrix_metrics(cs, Eigen::Vector3d(0, 0, h));
  const double a = 3.0, d = 1.5 * r * r + 3.0 * h * h;
  const double mid = 0.5 * (a + d), rad = std::sqrt(0.25 * (a - d) * (a - d) + 9.0 * h * h);
  std::vector<double> lambda = {3.0, 3.0 * r * r, mid - rad, mid - rad, mid + rad, mid + rad};
  std::sort(lambda.begin(), lambda.end());
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(m.singular_values(i), std::sqrt(lambda[i]), 1e-12) << i;
  EXPECT_NEAR(m.vm, 13.5 * r * r * r, 1e-15);
}

// Regular tetrahedron of circumradius R centred on o: v ∈ R/√3·{(1,1,1), (1,−1,−1), (−1,1,−1),
// (−1,−1,1)}; Σ v vᵀ = (R²/3)·4 I (off-diagonal sign products cancel), Σ|v|² = 4R², so
// M = 4R² I − (4R²/3) I = (8/3) R² I and s = 0: σ = {R√(8/3) ×3, 2 ×3}, VM = 8 (8/3)^{3/2} R³.
TEST(GraspMatrixMetrics, TetrahedronClosedForm) {
  const double rr = 0.03;
  const double k = rr / std::sqrt(3.0);
  ContactSet cs;
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, -1, -1),
                                   Eigen::Vector3d(-1, 1, -1), Eigen::Vector3d(-1, -1, 1)})
    cs.push_back({k * v, -v.normalized()});
  const GraspMatrixMetrics m = grasp_matrix_metrics(cs, Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.singular_values(i), rr * std::sqrt(8.0 / 3.0), 1e-12);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(m.singular_values(i), 2.0, 1e-12);
  EXPECT_NEAR(m.vm, 8.0 * std::pow(8.0 / 3.0, 1.5) * rr * rr * rr, 1e-15);
}

TEST(GraspMatrixMetrics, CollinearContactsHaveZeroVolumeAndSsv) {
  // Every contact wrench has zero moment about the contacts' line, so G has a left null vector.
  const Eigen::Vector3d p0(0.012, -0.004, 0.021), u = Eigen::Vector3d(1, 2, 3).normalized();
  ContactSet cs;
  for (double t : {-0.03, -0.01, 0.02, 0.05}) cs.push_back({p0 + t * u, Eigen::Vector3d::UnitX()});
  for (const Eigen::Vector3d& o : {Eigen::Vector3d(0.01, -0.02, 0.005), contact_centroid(cs)}) {
    const GraspMatrixMetrics m = grasp_matrix_metrics(cs, o);
    EXPECT_LE(m.vm, 1e-12);
    EXPECT_LE(m.ssv, 1e-12);
    EXPECT_GT(m.singular_values(1), 1e-3);  // only one direction is lost
  }
}

TEST(GraspMatrixMetrics, FewerThanThreeContactsAreRankDeficient) {
  ContactSet one = {{Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(-1, 0, 0)}};
  const GraspMatrixMetrics m1 = grasp_matrix_metrics(one, Eigen::Vector3d::Zero());
  EXPECT_EQ(m1.ssv, 0.0);
  EXPECT_EQ(m1.vm, 0.0);
  EXPECT_EQ(m1.singular_values(2), 0.0);
  EXPECT_GT(m1.singular_values(3), 0.9);  // rank 3
  ContactSet two = {{Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(-1, 0, 0)},
                    {Eigen::Vector3d(-0.02, 0.01, 0), Eigen::Vector3d(1, 0, 0)}};
  const GraspMatrixMetrics m2 = grasp_matrix_metrics(two, Eigen::Vector3d(0, 0.003, 0.001));
  EXPECT_EQ(m2.ssv, 0.0);
  EXPECT_EQ(m2.vm, 0.0);
  EXPECT_GT(m2.singular_values(1), 1e-3);  // rank 5
  const GraspMatrixMetrics m0 = grasp_matrix_metrics({}, Eigen::Vector3d::Zero());
  EXPECT_EQ(m0.ssv, 0.0);
  EXPECT_EQ(m0.isotropy, 0.0);
}

TEST(GraspMatrixMetrics, EigenRouteMatchesJacobiSvd) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 3 + trial % 8;
    const ContactSet cs = random_contacts(rng, n, 0.03);
    const Eigen::Vector3d o = 0.01 * Eigen::Vector3d::Random();
    const GraspMatrixMetrics m = grasp_matrix_metrics(cs, o);
    const Vec6 ref = jacobi_singular_values(grasp_matrix(cs, o));
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(m.singular_values(i), ref(i), 1e-10 * ref(5)) << i;
    EXPECT_NEAR(m.vm, ref.prod(), 1e-9 * ref.prod()) << trial;  // VM = Π σᵢ
    EXPECT_NEAR(m.isotropy, ref(0) / ref(5), 1e-9);
  }
}

TEST(GraspMatrixMetrics, VolumeIndependentOfCentreSsvIsNot) {
  const ContactSet cs = generic_contacts();
  const GraspMatrixMetrics a = grasp_matrix_metrics(cs, contact_centroid(cs));
  const GraspMatrixMetrics b = grasp_matrix_metrics(cs, Eigen::Vector3d(0.1, -0.06, 0.04));
  EXPECT_NEAR(a.vm, b.vm, 1e-12 * a.vm);
  // Also by SVD: √det(G Gᵀ) for both centres (G(o') = T·G(o), det T = 1).
  EXPECT_NEAR(jacobi_singular_values(grasp_matrix(cs, Eigen::Vector3d(0.1, -0.06, 0.04))).prod(),
              a.vm, 1e-9 * a.vm);
  EXPECT_GT(std::abs(a.ssv - b.ssv), 1e-3 * a.ssv);  // 0.7 % here
}

TEST(GraspMatrixMetrics, InvariantUnderRigidMotion) {
  std::mt19937_64 rng(5);
  const ContactSet cs = random_contacts(rng, 7, 0.03);
  const Eigen::Vector3d o(0.004, 0.002, -0.001);
  const Eigen::Matrix3d rot = random_rotation(rng);
  const Eigen::Vector3d t(0.3, -0.2, 0.5);
  ContactSet moved;
  for (const Contact& c : cs) moved.push_back({rot * c.position_m + t, rot * c.normal});
  const GraspMatrixMetrics a = grasp_matrix_metrics(cs, o);
  const GraspMatrixMetrics b = grasp_matrix_metrics(moved, rot * o + t);
  EXPECT_LT((a.singular_values - b.singular_values).norm(), 1e-12);
  EXPECT_NEAR(a.vm, b.vm, 1e-10 * a.vm);
}

using Jet3 = ceres::Jet<double, 3>;

std::vector<Vector3<Jet3>> jet_positions(const ContactSet& cs, int seeded) {
  std::vector<Vector3<Jet3>> p;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    Vector3<Jet3> v;
    for (int k = 0; k < 3; ++k)
      v(k) =
          static_cast<int>(i) == seeded ? Jet3(cs[i].position_m(k), k) : Jet3(cs[i].position_m(k));
    p.push_back(v);
  }
  return p;
}

TEST(GraspMatrixJet, JetAgreesWithDoubleAndHasAnalyticDerivative) {
  const ContactSet cs = generic_contacts();
  const Eigen::Vector3d o(0.001, 0.002, -0.003);
  const std::vector<Vector3<Jet3>> p = jet_positions(cs, 1);
  const Vector3<Jet3> oj = o.cast<Jet3>();
  const GraspMatrixT<Jet3> gj = grasp_matrix<Jet3>(std::span<const Vector3<Jet3>>(p), oj);
  const GraspMatrix gd = grasp_matrix(cs, o);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) {
      EXPECT_EQ(gj(r, c).a, gd(r, c));
      // ∂G/∂c_{1,k}: only contact 1's torque rows move, by S(e_k) (independent of the values).
      for (int k = 0; k < 3; ++k) {
        const double expected =
            (r >= 3 && c / 3 == 1) ? skew<double>(Eigen::Vector3d::Unit(k))(r - 3, c % 3) : 0.0;
        EXPECT_EQ(gj(r, c).v(k), expected) << r << "," << c << "," << k;
      }
    }
}

TEST(GraspMatrixJet, SsvDerivativeMatchesFiniteDifferences) {
  // Centre = contact centroid computed in Jet too, so the derivative also flows through o.
  const ContactSet cs = generic_contacts();
  const std::vector<Vector3<Jet3>> p = jet_positions(cs, 0);
  Vector3<Jet3> oj = Vector3<Jet3>::Zero();
  for (const auto& v : p) oj += v;
  oj /= Jet3(3.0);
  const Jet3 ssv = smallest_singular_value<Jet3>(std::span<const Vector3<Jet3>>(p), oj);
  const double ssv0 = grasp_matrix_metrics(cs, contact_centroid(cs)).ssv;
  EXPECT_NEAR(ssv.a, ssv0, 1e-14);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    ContactSet plus = cs, minus = cs;
    plus[0].position_m(k) += h;
    minus[0].position_m(k) -= h;
    const double fd = (grasp_matrix_metrics(plus, contact_centroid(plus)).ssv -
                       grasp_matrix_metrics(minus, contact_centroid(minus)).ssv) /
                      (2 * h);
    EXPECT_NEAR(ssv.v(k), fd, 1e-6 * std::max(1.0, std::abs(fd))) << k;
    EXPECT_GT(std::abs(fd), 1e-3);  // the check is not vacuous
  }
}

TEST(GraspMatrixJet, VolumeSquaredDerivativeMatchesFiniteDifferences) {
  const ContactSet cs = generic_contacts();
  const std::vector<Vector3<Jet3>> p = jet_positions(cs, 2);
  const Jet3 vm2 = volume_measure_squared<Jet3>(std::span<const Vector3<Jet3>>(p));
  const double vm = volume_measure(cs);
  EXPECT_NEAR(vm2.a, vm * vm, 1e-12 * vm * vm);
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    ContactSet plus = cs, minus = cs;
    plus[2].position_m(k) += h;
    minus[2].position_m(k) -= h;
    const double fd =
        (std::pow(volume_measure(plus), 2) - std::pow(volume_measure(minus), 2)) / (2 * h);
    EXPECT_NEAR(vm2.v(k), fd, 1e-6 * std::abs(fd) + 1e-18) << k;
  }
}

}  // namespace
}  // namespace foldhand::model::grasp
