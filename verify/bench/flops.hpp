// Floating-point operations per point of the batched double path
// (lib/fast/batch_evaluator.cpp), counted from its loops (a multiply-add
// counts 2; comparisons, abs and sign flips count 0): an estimate to set
// beside the measured rate and the FMA peak (issue 7), not a hardware count.
#pragma once

namespace enrich::bench {

/// m1 = m + 1 terms, p the FE order, n the mean card I_x^ρ, K the derivative order.
inline double fast_flops_per_point(int m, int p, double n, int K) {
  const double m1 = m + 1, pairs = (K + 1) * (K + 2) / 2.0, dmax = m - p - 1;
  const double per_neighbour = 2                       // z = (x − x_j)/ρ
                               + 1 + 8.0 * (K + 1)     // t and Horner for φ^(k)
                               + (m - 1) + (K + 1) * m1  // powers and P^(t)
                               + pairs * (1 + 2 * m1)    // G_j^(s)
                               + pairs * (m1 + 2 * m1 * m1)  // M^(k) updates
                               + pairs * (2 + 2 * m1);   // N_j^ρ(k) dot products
  double per_point = m1 * m1 * m1 / 3 + m1              // Cholesky (and its square roots)
                     + (K + 1) * 2 * m1 * m1            // two triangular solves per k
                     + K * m1 * m1                      // M^(k) /= ρ^k
                     + (p + 1) * (2 + 2 * dmax) + 3 * m;  // S_{r,0} in product form
  for (int k = 1; k <= K; ++k) per_point += k * (2 * m1 * m1 + m1);  // recursion rhs
  if (K >= 1)  // N_i^h derivatives and the direct sums of T^(k)
    per_point += (p + 1) * p * (2.0 * K + 3) + (p + 1) * (2 + (m - 1) + (K + 1) * m1 + K * (K + 3) / 2.0 * (3 + 2 * m1));
  return n * per_neighbour + per_point;
}

}  // namespace enrich::bench
