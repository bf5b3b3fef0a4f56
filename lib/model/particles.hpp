// Particles x_j (numbered 0.. in ascending order) with a constant dilation ρ,
// and the neighbour set I_x^ρ = { j : |x − x_j| ≤ ρ } of Hypothesis 2.1.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

namespace enrich {

template <class S>
class Particles {
 public:
  Particles(std::vector<S> positions, S rho) : x_(std::move(positions)), rho_(std::move(rho)) {}

  int count() const { return static_cast<int>(x_.size()); }
  const S& rho() const { return rho_; }
  const S& position(int j) const { return x_[static_cast<std::size_t>(j)]; }
  const std::vector<S>& positions() const { return x_; }

  /// I_x^ρ as the index range [first, last). Two binary searches, O(log n).
  /// The predicates are the membership test itself, x − x_j ≤ ρ and
  /// x_j − x ≤ ρ, evaluated in S; rounding is monotone, so they stay
  /// monotone in j and the range is exactly the set the test selects.
  std::pair<int, int> neighbours(const S& x) const {
    auto first = std::partition_point(x_.begin(), x_.end(),
                                      [&](const S& xj) { return x - xj > rho_; });
    auto last = std::partition_point(first, x_.end(),
                                     [&](const S& xj) { return xj - x <= rho_; });
    return {static_cast<int>(first - x_.begin()), static_cast<int>(last - x_.begin())};
  }

 private:
  std::vector<S> x_;
  S rho_;
};

}  // namespace enrich
