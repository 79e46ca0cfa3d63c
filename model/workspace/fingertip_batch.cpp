#include "model/workspace/fingertip_batch.hpp"

#include "model/kinematics/forward_kinematics.hpp"
#include "model/workspace/libmvec.hpp"

namespace foldhand::model::inline workspace {
namespace {

constexpr int S = kPostureStride;

// Entry d of four consecutive postures.
__attribute__((target("avx2,fma"))) inline __m256d lane(const double* q, int d) {
  return _mm256_set_pd(q[3 * S + d], q[2 * S + d], q[S + d], q[d]);
}

// Four postures: every step is fingertip_position's, lane by lane (mul and add, no FMA, in its
// order), so only the trig differs.
__attribute__((target("avx2,fma"))) void four_tips(const FingerChain& c, const double* q,
                                                   Eigen::Vector3d* out) {
  __m256d y = _mm256_setzero_pd(), z = _mm256_setzero_pd(), theta = _mm256_setzero_pd();
  for (int k = 0; k < c.n; ++k) {
    theta = _mm256_add_pd(theta, lane(q, 2 + k));
    const __m256d len = _mm256_set1_pd(c.length[static_cast<size_t>(k)]);
    y = _mm256_add_pd(y, _mm256_mul_pd(len, _ZGVdN4v_cos(theta)));
    z = _mm256_add_pd(z, _mm256_mul_pd(len, _ZGVdN4v_sin(theta)));
  }
  // Rodrigues (detail::axis_rotate) on pf = (0, y, z): v·c + (k × v)·s + k·((k·v)·(1 − c)).
  const __m256d beta = lane(q, 1);
  const __m256d cb = _ZGVdN4v_cos(beta), sb = _ZGVdN4v_sin(beta);
  const __m256d kx = _mm256_set1_pd(c.base_axis.x()), ky = _mm256_set1_pd(c.base_axis.y()),
                kz = _mm256_set1_pd(c.base_axis.z()), zero = _mm256_setzero_pd();
  const __m256d vc0 = _mm256_mul_pd(zero, cb), vc1 = _mm256_mul_pd(y, cb),
                vc2 = _mm256_mul_pd(z, cb);
  const __m256d x0 = _mm256_sub_pd(_mm256_mul_pd(ky, z), _mm256_mul_pd(kz, y));
  const __m256d x1 = _mm256_sub_pd(_mm256_mul_pd(kz, zero), _mm256_mul_pd(kx, z));
  const __m256d x2 = _mm256_sub_pd(_mm256_mul_pd(kx, y), _mm256_mul_pd(ky, zero));
  const __m256d dot = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(kx, zero), _mm256_mul_pd(ky, y)),
                                    _mm256_mul_pd(kz, z));
  const __m256d w = _mm256_mul_pd(dot, _mm256_sub_pd(_mm256_set1_pd(1.0), cb));
  const __m256d pb0 =
      _mm256_add_pd(_mm256_add_pd(vc0, _mm256_mul_pd(x0, sb)), _mm256_mul_pd(kx, w));
  const __m256d pb1 =
      _mm256_add_pd(_mm256_add_pd(vc1, _mm256_mul_pd(x1, sb)), _mm256_mul_pd(ky, w));
  const __m256d pb2 =
      _mm256_add_pd(_mm256_add_pd(vc2, _mm256_mul_pd(x2, sb)), _mm256_mul_pd(kz, w));
  // pm = m + M·pb, each row (M_i0·pb0 + M_i1·pb1) + M_i2·pb2 as Eigen sums it.
  __m256d pm[3];
  for (int r = 0; r < 3; ++r) {
    const Eigen::Matrix3d& M = c.mount_rotation;
    const __m256d row = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(M(r, 0)), pb0),
                                                    _mm256_mul_pd(_mm256_set1_pd(M(r, 1)), pb1)),
                                      _mm256_mul_pd(_mm256_set1_pd(M(r, 2)), pb2));
    pm[r] = _mm256_add_pd(_mm256_set1_pd(c.mount_position[r]), row);
  }
  // detail::palm_rotate: Rz(−side·φ).
  __m256d px = pm[0], py = pm[1];
  if (c.side != 0) {
    const __m256d a = _mm256_mul_pd(_mm256_set1_pd(static_cast<double>(c.side)), lane(q, 0));
    const __m256d ca = _ZGVdN4v_cos(a), sa = _ZGVdN4v_sin(a);
    const __m256d nsa = _mm256_xor_pd(sa, _mm256_set1_pd(-0.0));
    px = _mm256_add_pd(_mm256_mul_pd(ca, pm[0]), _mm256_mul_pd(sa, pm[1]));
    py = _mm256_add_pd(_mm256_mul_pd(nsa, pm[0]), _mm256_mul_pd(ca, pm[1]));
  }
  alignas(32) double bx[4], by[4], bz[4];
  _mm256_store_pd(bx, px);
  _mm256_store_pd(by, py);
  _mm256_store_pd(bz, pm[2]);
  for (int j = 0; j < 4; ++j) out[j] = Eigen::Vector3d(bx[j], by[j], bz[j]);
}

bool cpu_has_avx2_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}

}  // namespace

bool fingertip_batch_vectorised() {
  return cpu_has_avx2_fma();
}

void fingertip_positions(const FingerChain& chain, const double* q, size_t count,
                         Eigen::Vector3d* out) {
  size_t i = 0;
  if (cpu_has_avx2_fma()) {
    for (; i + 4 <= count; i += 4) four_tips(chain, q + i * kPostureStride, out + i);
  }
  for (; i < count; ++i) out[i] = fingertip_position(chain, q + i * kPostureStride);
}

}  // namespace foldhand::model::inline workspace
