// Small exact integer factors of the Leibniz and Hankel sums: C(n, k) and the
// falling factorial (n)_t = n (n − 1) ⋯ (n − t + 1), for the small n the
// engine meets (n ≤ 2m + K, m ≤ the scene limit).
#pragma once

namespace enrich {

inline long binom(int n, int k) {
  long c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

inline long falling(int n, int t) {
  long f = 1;
  for (int i = 0; i < t; ++i) f *= n - i;
  return f;
}

}  // namespace enrich
