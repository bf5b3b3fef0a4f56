// Particles x_j (numbered 0.. in ascending order) with a constant dilation ρ,
// and the neighbour set I_x^ρ = { j : |x − x_j| ≤ ρ } of Hypothesis 2.1; or
// with per-particle dilations ρ_j (EFG/RKPM codes), where particle j's window
// is φ((x − x_j)/ρ_j) and ρ is the largest ρ_j: I_x^ρ is then the range of
// particles within the widest support, and those outside their own have φ = 0;
// or with a per-target support (GMLS codes) ε(x) = c · d_k(x), the distance
// from x to its k-th nearest particle times c: at x the particles are those
// of one dilation ρ = ε(x) (at_target).
#pragma once

#include <algorithm>
#include <iterator>
#include <optional>
#include <utility>
#include <vector>

namespace enrich {

/// The distance from x to its k-th nearest point of the ascending xs (1 ≤ k ≤
/// size), in S: the points taken outward from x, the distances compared as S
/// computes them. The one implementation of d_k: per-target supports,
/// the dilation rule and the regularity advice.
template <class S>
S kth_nearest_distance(const std::vector<S>& xs, const S& x, int k) {
  auto right = std::lower_bound(xs.begin(), xs.end(), x);
  auto left = right;
  S d(0);
  for (int taken = 0; taken < k; ++taken) {
    const bool take_left = right == xs.end() || (left != xs.begin() && x - *std::prev(left) <= *right - x);
    d = take_left ? S(x - *--left) : S(*right++ - x);
  }
  return d;
}

/// ε(x) = factor · d_k(x), k = neighbour.
template <class S>
struct TargetSupport {
  S factor;
  int neighbour;
};

template <class S>
class Particles {
 public:
  Particles(std::vector<S> positions, S rho, std::vector<S> dilations = {},
            std::optional<TargetSupport<S>> target = std::nullopt)
      : x_(std::move(positions)), rho_(std::move(rho)), dilations_(std::move(dilations)), target_(std::move(target)) {}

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
  bool per_target() const { return target_.has_value(); }
  const std::optional<TargetSupport<S>>& target() const { return target_; }

  /// ε(x) = c · d_k(x) in S.
  S support_at(const S& x) const { return S(target_->factor * kth_nearest_distance(x_, x, target_->neighbour)); }
  /// At the target x: the same particles with the one dilation ε(x).
  Particles at_target(const S& x) const { return Particles(x_, support_at(x)); }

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
  std::optional<TargetSupport<S>> target_;
};

}  // namespace enrich
