#pragma once
// Fingertips of many postures at once, the Monte Carlo workspace's inner loop (issue 18, aim 1).
//
// The same operations as fingertip_position (model/kinematics/forward_kinematics.hpp), in the
// same order, on four postures per AVX2 register, with sin and cos from glibc's vector maths
// library (libmvec, within 4 ulp: its documented bound). The sin/cos pairs are ¾ of a fingertip's
// cost in scalar code, and scalar libm calls cannot vectorise. So the points differ from
// fingertip_position's only by the trig's last bits (≤ 1e-15 m, tests/model/
// fingertip_batch_test.cpp). On a CPU without AVX2 and FMA this is fingertip_position itself:
// the same seed gives the same points on one machine, and may differ in the last bits between
// machines with and without AVX2.
#include <Eigen/Core>
#include <cstddef>

#include "model/kinematics/finger_chain.hpp"

namespace foldhand::model::inline workspace {

// Entries per posture in the q array of fingertip_positions: FingerChain::dofs() at most.
inline constexpr int kPostureStride = kMaxPhalanges + 2;

// out[i] = fingertip_position(chain, q + i·kPostureStride) for i < count, up to the trig's last
// bits (see above).
void fingertip_positions(const FingerChain& chain, const double* q, size_t count,
                         Eigen::Vector3d* out);

// True when fingertip_positions uses the vector path on this CPU (reported by the benchmark).
bool fingertip_batch_vectorised();

}  // namespace foldhand::model::inline workspace
