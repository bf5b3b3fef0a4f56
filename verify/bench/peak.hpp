// This machine's floating-point peak for one thread, measured with a small
// loop of independent fused multiply-adds (AVX2 + FMA when the CPU has them,
// else SSE2 multiplies and adds): the reference for the double engine's
// fraction of peak (issue 7). Twelve independent accumulators hide the FMA
// latency; each FMA on 4 lanes counts 8 flops.
#pragma once

#include <ctime>
#include <immintrin.h>

namespace enrich::bench {

namespace detail {
__attribute__((target("avx2,fma"))) inline double fma_loop_avx2(long iterations) {
  __m256d acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = _mm256_set1_pd(1.0 + 1e-3 * i);
  const __m256d a = _mm256_set1_pd(0.999999), b = _mm256_set1_pd(1e-7);
  for (long it = 0; it < iterations; ++it)
    for (int i = 0; i < 12; ++i) acc[i] = _mm256_fmadd_pd(acc[i], a, b);
  __m256d s = acc[0];
  for (int i = 1; i < 12; ++i) s = _mm256_add_pd(s, acc[i]);
  double out[4];
  _mm256_storeu_pd(out, s);
  return out[0] + out[1] + out[2] + out[3];
}

inline double mul_add_loop_sse2(long iterations) {
  __m128d acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = _mm_set1_pd(1.0 + 1e-3 * i);
  const __m128d a = _mm_set1_pd(0.999999), b = _mm_set1_pd(1e-7);
  for (long it = 0; it < iterations; ++it)
    for (int i = 0; i < 12; ++i) acc[i] = _mm_add_pd(_mm_mul_pd(acc[i], a), b);
  __m128d s = acc[0];
  for (int i = 1; i < 12; ++i) s = _mm_add_pd(s, acc[i]);
  double out[2];
  _mm_storeu_pd(out, s);
  return out[0] + out[1];
}
}  // namespace detail

inline bool has_fma() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }
inline const char* fma_peak_kind() { return has_fma() ? "AVX2 FMA, 4 lanes" : "SSE2 mul + add, 2 lanes"; }

inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Flops per CPU second of this thread (as the single-thread rows are timed)
/// of the loop above; `iterations` × 12 vector operations.
inline double fma_peak_flops(long iterations) {
  const double t0 = thread_cpu_seconds();
  volatile double sink = has_fma() ? detail::fma_loop_avx2(iterations) : detail::mul_add_loop_sse2(iterations);
  (void)sink;
  const double seconds = thread_cpu_seconds() - t0;
  return 12.0 * static_cast<double>(iterations) * (has_fma() ? 8.0 : 4.0) / seconds;
}

}  // namespace enrich::bench
