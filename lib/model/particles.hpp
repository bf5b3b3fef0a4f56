// Particles x_j (numbered 0.. in ascending order) with a constant dilation ρ,
// and the neighbour set I_x^ρ = { j : |x − x_j| ≤ ρ } of Hypothesis 2.1; or
// with per-particle dilations ρ_j (EFG/RKPM codes), where particle j's window
// is φ((x − x_j)/ρ_j) and ρ is the largest ρ_j: I_x^ρ is then the range of
// particles within the widest support, and those outside their own have φ = 0.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

namespace enrich {

template <class S>
class Particles {
 public:
  Particles(std::vector<S> positions, S rho, std::vector<S> dilations = {})
      : x_(std::move(positions)), rho_(std::move(rho)), dilations_(std::move(dilations)) {}

  int count() const { return static_cast<int>(x_.size()); }
  /// ρ, or the largest ρ_j: the basis scale and the widest support.
  const S& rho() const { return rho_; }
  const S& position(int j) const { return x_[static_cast<std::size_t>(j)]; }
  const std::vector<S>& positions() const { return x_; }
  bool per_particle() const { return !dilations_.empty(); }
  /// ρ_j (ρ without per-particle dilations).
  const S& dilation(int j) const { return per_particle() ? dilations_[static_cast<std::size_t>(j)] : rho_; }
  /// Every ρ_j; empty without per-particle dilations.
  const std::vector<S>& dilations() const { return dilations_; }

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
  std::vector<S> dilations_;
};

}  // namespace enrich
