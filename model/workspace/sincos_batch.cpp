#include "model/workspace/sincos_batch.hpp"

#include <cmath>

#include "model/workspace/libmvec.hpp"

namespace foldhand::model::inline workspace {
namespace {

bool cpu_has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

__attribute__((target("avx2"))) size_t four_at_a_time(const double* x, size_t n, double* s,
                                                      double* c) {
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d a = _mm256_loadu_pd(x + i);
    _mm256_storeu_pd(s + i, _ZGVdN4v_sin(a));
    _mm256_storeu_pd(c + i, _ZGVdN4v_cos(a));
  }
  return i;
}

}  // namespace

bool sincos_batch_vectorised() {
  return cpu_has_avx2();
}

void sincos_batch(const double* x, size_t n, double* s, double* c) {
  const size_t done = cpu_has_avx2() ? four_at_a_time(x, n, s, c) : 0;
  for (size_t i = done; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

}  // namespace foldhand::model::inline workspace
