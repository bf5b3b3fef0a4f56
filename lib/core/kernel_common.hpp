// Sizes and small integer factors shared by the batch kernel's parts.
#pragma once

#include "arith/integer_factors.hpp"  // binom, falling
#include "core/batch_evaluator.hpp"

namespace enrich::core::detail {

// The work space's fixed sizes: m + 1 ≤ Cap, moments z^0 … z^(2m), 2m + 1 ≤
// 2 Cap − 1. Two capacities, chosen per problem (batch_kernel.hpp, run):
// the small one keeps the MPFR and rational work spaces, created per chunk
// of points and per evaluate() call, as small as the common m needs.
inline constexpr int capacity = 13;                       // m ≤ 12
inline constexpr int large_capacity = max_consistency + 1;  // m ≤ max_consistency

/// v ← c·v for a small integer c, skipped when c = 1.
template <class S>
void scale(S& v, long c) {
  if (c != 1) v *= c;
}

}  // namespace enrich::core::detail
