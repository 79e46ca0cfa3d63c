#pragma once
// glibc's vector maths library (libmvec, linked as `mvec`), AVX2 variants: x86_64 vector ABI
// names, 'd' = AVX2, N4 = 4 lanes, v = one vector argument; within 4 ulp (glibc's documented
// bound). Call only where the CPU has AVX2 (fingertip_batch.cpp, sincos_batch.cpp check it).
#include <immintrin.h>

extern "C" {
__attribute__((target("avx2"))) __m256d _ZGVdN4v_sin(__m256d x);
__attribute__((target("avx2"))) __m256d _ZGVdN4v_cos(__m256d x);
}
