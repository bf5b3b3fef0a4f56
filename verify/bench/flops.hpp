// Floating-point operations per point of the batched double path
// (lib/core/batch_kernel.hpp), counted from its loops (a multiply-add counts
// 2; comparisons, abs and selections count 0): an estimate to set beside the
// measured rate and the FMA peak (issue 7), not a hardware count. Useful work
// only: the padding lanes of a block of four neighbours are not counted.
#pragma once

namespace enrich::bench {

/// m the consistency, p the FE order, n the mean card I_x^ρ, K the derivative order.
inline double fast_flops_per_point(int m, int p, double n, int K) {
  const double m1 = m + 1, nm = 2 * m + 1, dmax = m - p - 1;
  double per_neighbour = 2      // z = (x − x_j)/ρ
                         + 8;   // r, t for both pieces, sign
  for (int k = 0; k <= K; ++k) per_neighbour += 2 * 2.0 * (4 - k) + 1;  // Horner on both pieces, sign
  per_neighbour += (K + 1) * nm * 2;                                   // moments: add, multiply
  for (int s = 0; s <= K; ++s)
    for (int t = 0; t <= K - s; ++t) per_neighbour += 2.0 * (m - t);   // Horner for q_s^(t)
  for (int k = 0; k <= K; ++k)
    for (int s = 0; s <= k; ++s) per_neighbour += 1 + 3.0 * (k - s) + 2;  // (3.24)
  double per_point = 3 * nm;                                   // lane sums of the moments
  for (int k = 1; k <= K; ++k) per_point += nm * (2.0 * k + 1);  // M^(k) from the moments
  per_point += m1 * m1 * m1 / 3 + m1;                          // LDLᵀ and reciprocal pivots
  per_point += (K + 1) * 2 * m1 * m1;                          // the triangular solves
  for (int k = 1; k <= K; ++k) per_point += k * (2 * m1 * m1 + 2 * m1);  // recursion right-hand sides
  per_point += (p + 1) * (2 + 2 * dmax) + 3 * m;               // S_{r,0} in product form
  if (K >= 1)  // N_i^h derivatives, the direct sums of T^(k), β_(s,t)
    per_point += (p + 1) * p * (2.0 * K + 3) + (p + 1) * (2 + (m - 1) + K * (K + 3) / 2.0 * (3 + 2 * m1)) +
                 K * (K + 1) / 2.0 * 2 * m1;
  return n * per_neighbour + per_point;
}

}  // namespace enrich::bench
