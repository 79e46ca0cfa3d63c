#pragma once
// Per-instance grasp quality from the grasp matrix G (Eq. 6) and the grasp wrench space:
//
//  - SSV = σ_min(G): the smallest of the six singular values σ₁ ≤ … ≤ σ₆ of G, where σᵢ = √λᵢ(G Gᵀ)
//    — so with 3N < 6 columns the missing ones count as zero. Lower bound of the wrench the
//    contacts resist per unit contact force (Li & Sastry; Roa & Suárez 2015 "Q_MSV").
//  - VM = √det(G Gᵀ) = Π σᵢ, the volume of the wrench ellipsoid (Roa & Suárez's Q_VEW). Zero with
//    fewer than three non-collinear contacts.
//  - isotropy = σ_min / σ_max (0 for an empty set).
//  - Ferrari–Canny ε and force closure: model/grasp/grasp_wrench_space.hpp, and all metrics of
//    one instance together in model/grasp/grasp_instance_quality.hpp (they need the 6-D hull, so
//    they live in the solvers library; this header is the core's: Eigen and Ceres' Jet only).
//
// Numerics (why the methods differ):
//  - The σᵢ come from a 6×6 self-adjoint eigen-solve of G Gᵀ (accumulated in O(N) by grasp_gram)
//    rather than an SVD of the 6×3N matrix. Measured (bench_grasp_quality, this 2-core machine)
//    it costs about the same as an explicit G + JacobiSVD for 6–10 contacts (≈2–3 µs per
//    instance, VM included), but it is O(N), allocation-free and carries Jet derivatives
//    (singular_values_from_gram), which the SVD route does not. The price is absolute
//    accuracy ~ε_mach·λ_max on λ, i.e. ~√(ε_mach)·σ_max on a σ near zero. Eigenvalues below
//    kGramRankTolerance·λ_max (σ/σ_max < 2.9e-7) are numerically zero and flushed to 0, so a
//    rank-deficient G reports SSV = 0 instead of rounding noise. Tests check the σᵢ against
//    Eigen::JacobiSVD of G.
//  - VM would inherit that √ noise (≈1e-9 for a collinear set instead of 0), so it is computed
//    from an exact factorisation instead. With q_i = c_i − c̄ (c̄ the centroid),
//        det(G Gᵀ) = N³ · det(J),   J = Σ S(q_i)ᵀ S(q_i) = Σ (|q_i|² I − q_i q_iᵀ)
//    (Schur complement of the N·I block; J is the parallel-axis inertia tensor about c̄). det J =
//    det(AᵀA) for A = [S(q_1); …; S(q_N)], = (Π R_jj)² for A's Householder QR, which is backward
//    stable: VM = N^{3/2} |R₀₀ R₁₁ R₂₂| vanishes to ~ε_mach·|q|³ for collinear contacts. It also
//    shows that VM does not depend on the chosen centre o (G(o') = T·G(o) with det T = 1).
#include <ceres/jet.h>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <span>
#include <type_traits>

#include "model/grasp/contact.hpp"
#include "model/grasp/grasp_matrix.hpp"

namespace foldhand::model::grasp {

// Relative threshold on the eigenvalues of G Gᵀ below which they are treated as zero.
inline constexpr double kGramRankTolerance = 64.0 * 6.0 * std::numeric_limits<double>::epsilon();

// The value part of a scalar (the double itself, or a Jet's real part).
inline double scalar_value(double x) {
  return x;
}
template <typename S, int N>
double scalar_value(const ceres::Jet<S, N>& x) {
  return scalar_value(x.a);
}

// The six singular values of G, ascending, from its Gram matrix G Gᵀ.
//
// For a Jet scalar the eigenvectors uᵢ are computed on the value part and each λᵢ = uᵢᵀ (G Gᵀ) uᵢ
// is formed in Jet arithmetic: by first-order perturbation theory (Hellmann–Feynman) this carries
// the exact derivative of a simple eigenvalue. At repeated eigenvalues σᵢ are not differentiable
// and the derivative is that of one branch.
template <typename T>
Eigen::Matrix<T, 6, 1> singular_values_from_gram(const Matrix6<T>& gram) {
  Eigen::Matrix<T, 6, 1> sigma;
  if constexpr (std::is_same_v<T, double>) {
    const Eigen::SelfAdjointEigenSolver<Matrix6<double>> es(gram, Eigen::EigenvaluesOnly);
    const Eigen::Matrix<double, 6, 1> lambda = es.eigenvalues();
    const double floor = kGramRankTolerance * std::max(lambda(5), 0.0);
    for (int i = 0; i < 6; ++i) sigma(i) = lambda(i) > floor ? std::sqrt(lambda(i)) : 0.0;
  } else {
    Matrix6<double> value;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) value(r, c) = scalar_value(gram(r, c));
    const Eigen::SelfAdjointEigenSolver<Matrix6<double>> es(value, Eigen::ComputeEigenvectors);
    const double floor = kGramRankTolerance * std::max(es.eigenvalues()(5), 0.0);
    for (int i = 0; i < 6; ++i) {
      if (!(es.eigenvalues()(i) > floor)) {
        sigma(i) = T(0.0);
        continue;
      }
      const Eigen::Matrix<T, 6, 1> u = es.eigenvectors().col(i).template cast<T>();
      using std::sqrt;
      sigma(i) = sqrt(u.dot(gram * u));
    }
  }
  return sigma;
}

// SSV = σ_min(G) for any scalar type (see singular_values_from_gram).
template <typename T>
T smallest_singular_value(std::span<const Vector3<T>> positions, const Vector3<T>& center) {
  return singular_values_from_gram<T>(grasp_gram<T>(positions, center))(0);
}

// det(G Gᵀ) = VM² as a polynomial in the positions (any scalar type; centre-independent, so no
// centre argument). Smooth everywhere, unlike VM itself at VM = 0: the form an optimiser's
// derivative wants. For accuracy near zero in double use volume_measure().
template <typename T>
T volume_measure_squared(std::span<const Vector3<T>> positions) {
  const std::size_t n = positions.size();
  if (n == 0) return T(0.0);
  Vector3<T> mean = Vector3<T>::Zero();
  for (const Vector3<T>& c : positions) mean += c;
  mean /= T(static_cast<double>(n));
  Eigen::Matrix<T, 3, 3> j = Eigen::Matrix<T, 3, 3>::Zero();
  for (const Vector3<T>& c : positions) {
    const Vector3<T> q = c - mean;
    j -= q * q.transpose();
    j.diagonal().array() += q.squaredNorm();
  }
  const double nd = static_cast<double>(n);
  return T(nd * nd * nd) * j.determinant();
}

// VM = √det(G Gᵀ) by the QR route in the file comment; independent of the centre.
double volume_measure(const ContactSet& contacts);
double volume_measure(std::span<const Eigen::Vector3d> positions);

// The metrics that need only G.
struct GraspMatrixMetrics {
  Eigen::Matrix<double, 6, 1> singular_values = Eigen::Matrix<double, 6, 1>::Zero();  // ascending
  double ssv = 0;
  double vm = 0;
  double isotropy = 0;
};

GraspMatrixMetrics grasp_matrix_metrics(const ContactSet& contacts, const Eigen::Vector3d& center);

}  // namespace foldhand::model::grasp
