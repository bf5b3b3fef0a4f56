// Sizes and small integer factors shared by the batch kernel's parts.
#pragma once

#include "fast/batch_evaluator.hpp"
#include "integer_factors.hpp"  // binom, falling

namespace enrich::fast::detail {

inline constexpr int capacity = max_consistency + 1;  // m + 1 ≤ 13
inline constexpr int moments = 2 * max_consistency + 1;  // z^0 … z^(2m)

/// v ← c·v for a small integer c, skipped when c = 1.
template <class S>
void scale(S& v, long c) {
  if (c != 1) v *= c;
}

}  // namespace enrich::fast::detail
