#pragma once
// sin and cos of many angles at once (issue 18): the grasp analysis's finger poses take 2 + n
// sin/cos pairs per finger and posture, and scalar libm calls cannot vectorise. Four angles per
// AVX2 register through glibc's vector maths library (libmvec, within 4 ulp, its documented
// bound; the workspace's fingertips use it too, fingertip_batch.hpp), the remainder and CPUs
// without AVX2 through std::sin and std::cos. So results may differ from the scalar ones in the
// last bits, and between machines with and without AVX2; on one machine a seed gives one result.
#include <cstddef>

namespace foldhand::model::inline workspace {

// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n (up to the last bits, above).
void sincos_batch(const double* x, size_t n, double* s, double* c);

// True when sincos_batch uses the vector path on this CPU.
bool sincos_batch_vectorised();

}  // namespace foldhand::model::inline workspace
