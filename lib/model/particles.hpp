// Particles x_j (numbered 0.. in ascending order) with a constant dilation ρ,
// and the neighbour set I_x^ρ = { j : |x − x_j| ≤ ρ } of Hypothesis 2.1; or
// with per-particle dilations ρ_j (EFG/RKPM codes), where particle j's window
// is φ((x − x_j)/ρ_j) and ρ is the largest ρ_j: I_x^ρ is then the range of
// particles within the widest support, and those outside their own have φ = 0;
// or with a per-target support (GMLS codes) ε(x) = c · d_k(x), the distance
// from x to its k-th nearest particle times c: at x the particles are those
// of one dilation ρ = ε(x) moving with x at the slope dε/dx (at_target).
#pragma once

#include <algorithm>
#include <iterator>
#include <optional>
#include <utility>
#include <vector>

namespace enrich {

/// The k-th nearest point of the ascending xs to x (1 ≤ k ≤ size): its
/// distance d_k(x), in S (the points taken outward from x, the distances
/// compared as S computes them), and the one-sided slopes of d_k at x. The
/// distance of a point left of x grows with x (slope +1), of one right of x
/// falls (−1); where the points at x − d and x + d are both there, d_k has a
/// kink and the slope from each side is that of the point that stays k-th on
/// that side. The one implementation of d_k: per-target supports, the
/// dilation rule and the regularity advice.
template <class S>
struct KthNearest {
  S distance;
  int slope_right;  ///< d⁺ d_k/dx
  int slope_left;   ///< d⁻ d_k/dx
  bool kink() const { return slope_right != slope_left; }
};

template <class S>
KthNearest<S> kth_nearest(const std::vector<S>& xs, const S& x, int k) {
  const auto start = std::lower_bound(xs.begin(), xs.end(), x);
  auto right = start, left = start;
  S d(0);
  bool last_left = false;
  for (int taken = 0; taken < k; ++taken) {
    last_left = right == xs.end() || (left != xs.begin() && x - *std::prev(left) <= *right - x);
    d = last_left ? S(x - *--left) : S(*right++ - x);
  }
  if (d == S(0)) return {d, 1, -1};  // x is the k-th point itself (k = 1): |x − x_j| grows both ways
  const int own = last_left ? 1 : -1;
  // A point at each of x ∓ d: ties are taken left first, so the k-th is the
  // left one with its partner still to come, or the right one after it.
  const bool tie = last_left ? right != xs.end() && *right - x == d : left != start && x - *left == d;
  if (!tie) return {d, own, own};
  // Just right of x the right-hand point is the nearer, just left of x the left-hand one.
  return last_left ? KthNearest<S>{d, -1, 1} : KthNearest<S>{d, 1, -1};
}

template <class S>
S kth_nearest_distance(const std::vector<S>& xs, const S& x, int k) {
  return kth_nearest(xs, x, k).distance;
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
            std::optional<TargetSupport<S>> target = std::nullopt, S support_slope = S(0))
      : x_(std::move(positions)), rho_(std::move(rho)), dilations_(std::move(dilations)), target_(std::move(target)),
        slope_(std::move(support_slope)) {}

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
  S support_at(const S& x) const { return support_near(x).distance; }
  /// ε(x) with its one-sided slopes c · d^± d_k/dx.
  KthNearest<S> support_near(const S& x) const {
    auto at = kth_nearest(x_, x, target_->neighbour);
    at.distance = S(target_->factor * at.distance);
    return at;
  }
  /// At the target x: the same particles with the one dilation ε(x), and
  /// the slope dε/dx from the right (support_slope), through which the
  /// windows' x-derivatives see ε vary. The basis stays scaled by ε(x).
  Particles at_target(const S& x) const {
    Particles local(x_, S(0));
    local.move_to_target(*this, x);
    return local;
  }
  /// Moves an at_target problem's support to the target x of `global` (the
  /// same positions), without copying them.
  void move_to_target(const Particles& global, const S& x) {
    const auto at = global.support_near(x);
    rho_ = at.distance;
    slope_ = S(global.target_->factor * at.slope_right);
  }
  /// dε/dx from the right at the point of an at_target problem; 0 for a
  /// support that does not move with x.
  const S& support_slope() const { return slope_; }

  /// I_x^ρ as the index range [first, last). Two binary searches, O(log n).
  /// The predicates are the membership test itself, x − x_j ≤ ρ and
  /// x_j − x ≤ ρ, evaluated in S; rounding is monotone, so they stay
  /// monotone in j and the range is exactly the set the test selects.
  std::pair<int, int> neighbours(const S& x) const { return neighbours(x, rho_); }
  /// The particles within `radius` of x, by the same test.
  std::pair<int, int> neighbours(const S& x, const S& radius) const {
    auto first = std::partition_point(x_.begin(), x_.end(),
                                      [&](const S& xj) { return x - xj > radius; });
    auto last = std::partition_point(first, x_.end(),
                                     [&](const S& xj) { return xj - x <= radius; });
    return {static_cast<int>(first - x_.begin()), static_cast<int>(last - x_.begin())};
  }

 private:
  std::vector<S> x_;
  S rho_;
  std::vector<S> dilations_;
  std::optional<TargetSupport<S>> target_;
  S slope_;
};

}  // namespace enrich
