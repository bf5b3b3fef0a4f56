// MLS on a d-dimensional point cloud at one point x, generic in the scalar:
// the d-dimensional form of (2.4)–(2.8) in plain MLS, with the gradient and
// the Hessian of N_j (true derivatives) and the diffuse (GMLS) operator
// coefficients for them.
//
// The centre of the basis is frozen at x̄ = x: P_j = P((x̄ − x_j)/ρ) and, for
// y near x̄, M(y) = Σ_j w((y − x_j)/ρ) P_j P_jᵀ and T(y) = P((x̄ − y)/ρ), so
// that M(y) α(y) = T(y) is the reproduction Σ_j q(x_j) N_j(y) = q(y) (2.6)
// of q(ξ) = P((x̄ − ξ)/ρ), and N_j(y) = w_j(y) P_jᵀ α(y) (2.4). N_j does not
// depend on the centre, so the y-derivatives at y = x̄ are the true ones:
//   M ∂_i α = ∂_i T − ∂_i M α,
//   M ∂_ik α = ∂_ik T − ∂_i M ∂_k α − ∂_k M ∂_i α − ∂_ik M α,
//   ∂_i N_j = ∂_i w_j P_jᵀ α + w_j P_jᵀ ∂_i α, and so on (Leibniz).
// Everything is computed in z-units (ρ^|s| ∂^s) and scaled by ρ^−|s| at the
// end: ρ ∂_i T = −e_(z_i), ρ² ∂_ik T = (1 + δ_ik) e_(z_i z_k). The diffuse
// coefficients take only the right-hand side: c_j^(s) = w_j P_jᵀ M⁻¹ ∂^s T.
// M is solved by GramSolver's partial-pivoting LU: exact in rationals, and
// its backward error Pᵀ|L̂||Û| enters the round-off allowance of (2.5).
#pragma once

#include "core/cloud_search.hpp"
#include "core/cloud_window_tables.hpp"
#include "core/gram_solver.hpp"
#include "model/cloud.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace enrich {

/// The particles whose support holds x (the support test decided in S's
/// arithmetic, as in 1D), ascending, into `out`: the candidates of the k-d
/// tree `search` (built over `cloud`), each tested in S. `candidates` and
/// `found` are scratch that keeps its capacity.
template <class S>
void cloud_neighbours(const Cloud<S>& cloud, const CloudSearch& search, const S* x, std::vector<int>& out,
                      std::vector<int>& candidates, CloudSearch::Found& found) {
  const int d = cloud.d;
  double xd[max_dimension];
  for (int i = 0; i < d; ++i) xd[i] = to_double(x[i]);
  const double circumradius = to_double(cloud.rho) * (cloud.window.form() == WindowForm::tensor ? std::sqrt(double(d)) : 1.0);
  search.candidates(xd, circumradius, candidates, found);
  out.clear();
  S z[max_dimension];
  for (const int j : candidates) {
    const S* p = cloud.point(j);
    for (int i = 0; i < d; ++i) z[i] = (x[i] - p[i]) / cloud.rho;
    if (cloud.window.contains(z, d)) out.push_back(j);
  }
}
template <class S>
std::vector<int> cloud_neighbours(const Cloud<S>& cloud, const CloudSearch& search, const S* x) {
  std::vector<int> out, candidates;
  CloudSearch::Found found;
  cloud_neighbours(cloud, search, x, out, candidates, found);
  return out;
}

template <class S>
class CloudEvaluator {
 public:
  /// K ≤ 2 derivative orders of N_j; `diffuse` also keeps the GMLS
  /// coefficients of the same slots, for the orders ≤ m (a polynomial of
  /// degree m has no higher derivatives to reproduce).
  CloudEvaluator(const Cloud<S>& cloud, int K, bool diffuse = false)
      : own_search_(CloudSearch::of(cloud)), cloud_(cloud), search_(*own_search_), windows_(cloud.window),
        basis_(cloud.basis()), K_(K), diffuse_(diffuse) {
    set_up();
  }
  CloudEvaluator(const CloudEvaluator&) = delete;  // it may refer to its own tree
  CloudEvaluator& operator=(const CloudEvaluator&) = delete;

  /// The same with the k-d tree of another engine's instance of the same
  /// cloud (the tree is built over the coordinates in double: one serves all).
  CloudEvaluator(const Cloud<S>& cloud, const CloudSearch& search, int K, bool diffuse = false)
      : cloud_(cloud), search_(search), windows_(cloud.window), basis_(cloud.basis()), K_(K), diffuse_(diffuse) {
    set_up();
  }

  /// Evaluates at x (d entries). Returns false where M(x) is singular in S's
  /// arithmetic, or in floating point numerically singular (rcond ≤ L ε);
  /// then only neighbours(), gram() and the windows are set.
  bool reinit(const S* x) {
    const int d = cloud_.d, L = basis_.size();
    for (int i = 0; i < d; ++i) x_[i] = x[i];
    cloud_neighbours(cloud_, search_, x, neighbours_, candidates_, found_);
    const int n = static_cast<int>(neighbours_.size());
    if (P_.rows() != n) {
      P_.resize(n, L);
      W_.resize(n, slots_);
      shapes_z_.resize(n, slots_);
      product_.resize(n);
    }
    abs_ready_ = false;
    S z[max_dimension];
    for (int q = 0; q < n; ++q) {
      const S* p = cloud_.point(neighbours_[static_cast<std::size_t>(q)]);
      for (int i = 0; i < d; ++i) z[i] = (x[i] - p[i]) / cloud_.rho;
      windows_.values(z, d, K_, wv_.data());
      basis_.values(z, pv_.data());
      for (int a = 0; a < L; ++a) P_(q, a) = pv_[static_cast<std::size_t>(a)];
      for (int s = 0; s < slots_; ++s) W_(q, s) = wv_[static_cast<std::size_t>(s)];
    }
    // M^(s) = Σ_j ∂^s w_j P_j P_jᵀ (z-units).
    for (int s = 0; s < slots_; ++s) {
      Matrix<S>& G = gram_[static_cast<std::size_t>(s)];
      G.setZero();
      for (int q = 0; q < n; ++q) {
        const S w = W_(q, s);
        if (w == S(0)) continue;
        for (int a = 0; a < L; ++a) {
          const S wa = w * P_(q, a);
          for (int b = a; b < L; ++b) G(a, b) += wa * P_(q, b);
        }
      }
      for (int a = 0; a < L; ++a)  // the lower triangle, by symmetry
        for (int b = 0; b < a; ++b) G(a, b) = G(b, a);
    }
    solver_.compute(gram_[0]);
    singular_ = solver_.info() != Eigen::Success;
    // A floating M(x) whose reciprocal condition (Eigen's estimate from the
    // LU) is below L ε is singular as far as S can tell: its α would carry
    // no correct digit, so the point is refused, not evaluated.
    if constexpr (!is_exact_v<S>)
      if (!singular_) singular_ = !(solver_.rcond() > S(L) * ScalarTraits<S>::epsilon());
    if (singular_) return false;
    // α^(s): the recursion above, each right-hand side once.
    for (int s = 0; s < slots_; ++s) {
      residual_ = rhs_[static_cast<std::size_t>(s)];
      for (const auto& [u, t] : terms_[static_cast<std::size_t>(s)])
        residual_.noalias() -= gram_[static_cast<std::size_t>(u)] * alpha_[static_cast<std::size_t>(t)];
      alpha_[static_cast<std::size_t>(s)] = solver_.solve(residual_);
    }
    // ∂^s N_j = Σ over the terms (u, t) of s and (0, s): ∂^u w_j P_jᵀ α^(t).
    shapes_z_.setZero();
    for (int s = 0; s < slots_; ++s) {
      product_.noalias() = P_ * alpha_[static_cast<std::size_t>(s)];
      for (int q = 0; q < n; ++q) shapes_z_(q, s) += W_(q, 0) * product_(q);
      for (const auto& [u, t] : terms_[static_cast<std::size_t>(s)]) {
        product_.noalias() = P_ * alpha_[static_cast<std::size_t>(t)];
        for (int q = 0; q < n; ++q) shapes_z_(q, s) += W_(q, u) * product_(q);
      }
    }
    if (diffuse_) {
      diffuse_z_.resize(n, slots_);
      for (int s = 0; s < slots_; ++s) {
        residual_ = solver_.solve(rhs_[static_cast<std::size_t>(s)]);
        product_.noalias() = P_ * residual_;
        for (int q = 0; q < n; ++q) diffuse_z_(q, s) = W_(q, 0) * product_(q);
      }
    }
    return true;
  }

  const Cloud<S>& cloud() const { return cloud_; }
  const CloudSearch& search() const { return search_; }
  const MultiIndices& basis() const { return basis_; }
  int slots() const { return slots_; }
  bool singular() const { return singular_; }
  const std::vector<int>& neighbours() const { return neighbours_; }
  /// The point of the last reinit (d entries).
  const S* point() const { return x_; }
  /// M^(s) (z-units), the LU of M^(0) and T^(s) (z-units).
  const Matrix<S>& gram(int s = 0) const { return gram_[static_cast<std::size_t>(s)]; }
  const GramSolver<S>& gram_solver() const { return solver_; }
  const Vector<S>& rhs(int s) const { return rhs_[static_cast<std::size_t>(s)]; }
  /// The neighbours' window derivatives (z-units), a row per neighbour, and
  /// their P(z_j), a row per neighbour.
  const Matrix<S>& windows() const { return W_; }
  const Matrix<S>& basis_values() const { return P_; }
  /// α^(s) (z-units): M α^(s) = T^(s) − Σ_(u,t) M^(u) α^(t) over recursion_terms(s).
  const Vector<S>& alpha(int s) const { return alpha_[static_cast<std::size_t>(s)]; }

  /// ∂^s N_j (x-units) of neighbour q, and the diffuse coefficient c_q^(s).
  S shape(int q, int s) const { return shapes_z_(q, s) / rho_power(s); }
  S diffuse(int q, int s) const {
    if (!diffuse_) throw std::logic_error("CloudEvaluator was set up without diffuse coefficients");
    if (slot_order(cloud_.d, s) > cloud_.m)
      throw std::logic_error("no diffuse coefficients of order " + std::to_string(slot_order(cloud_.d, s)) + " for m = " + std::to_string(cloud_.m));
    return diffuse_z_(q, s) / rho_power(s);
  }

  /// The consistency (2.5) in z-units at slot s: max_a |Σ_j ρ^|s| ∂^s N_j
  /// P_a(z_j) − ρ^|s| ∂^s T_a|, computed in S (exactly 0 in rationals), with
  /// `diffuse` the same sums for the GMLS coefficients (Σ_j c_j P(z_j) = ∂^s T).
  S consistency_residual(int s, bool of_diffuse = false) const {
    using std::abs;
    S worst(0);
    for (int a = 0; a < basis_.size(); ++a)
      worst = std::max(worst, S(abs(consistency_sum(s, a, of_diffuse) - rhs_[static_cast<std::size_t>(s)](a))));
    return worst;
  }
  /// Entry a of that sum: Σ_j ρ^|s| ∂^s N_j P_a(z_j) (or of the c_j^(s)), in S.
  S consistency_sum(int s, int a, bool of_diffuse = false) const {
    const Matrix<S>& N = of_diffuse ? diffuse_z_ : shapes_z_;
    S sum(0);
    for (int q = 0; q < N.rows(); ++q) sum += N(q, s) * P_(q, a);
    return sum;
  }

  /// (2.5) at every slot, and for the GMLS coefficients of the orders ≤ m
  /// when they are kept: the worst residual, the largest allowance, and
  /// whether every residual is within its own allowance.
  struct Consistency {
    S residual, allowance;
    bool holds;
  };
  Consistency consistency() const {
    Consistency c{S(0), S(0), true};
    for (int s = 0; s < slots_; ++s)
      for (const bool of_diffuse : {false, true}) {
        if (of_diffuse && (!diffuse_ || slot_order(cloud_.d, s) > cloud_.m)) continue;
        const S r = consistency_residual(s, of_diffuse), a = consistency_allowance(s, of_diffuse);
        c.holds = c.holds && r <= a;
        c.residual = std::max(c.residual, r);
        c.allowance = std::max(c.allowance, a);
      }
    return c;
  }

  /// A bound on consistency_residual(s) from the rounding errors of this
  /// computation (0 in rationals). With γ(c) = cε/(1 − cε), the computed
  /// M̂ = Σ ŵ_j P̂_j P̂_jᵀ + E, |E| ≤ γ(n + 2) A, A = Σ|ŵ_j||P̂_j||P̂_j|ᵀ (the
  /// P̂_j are the evaluated monomials the residual is taken with); the LU
  /// solve's (M̂ + F) α̂ = r̂, |F| ≤ γ(3L) Pᵀ|L̂||Û| (Higham, Thm 9.4); each
  /// product ŵ P̂ᵀα̂ with γ(L + 1); r̂ = T − Σ M̂^(u) α̂^(t) with γ(L + 4); the
  /// residual's own sum with γ(n + 1). The residual then obeys, entry by
  /// entry, |R| ≤ γ(c) (Pᵀ|L̂||Û| |α̂^(s)| + Σ_(u,t) A^(u)|α̂^(t)| + |T^(s)|
  /// + Σ_j |N̂_j^(s)||P̂_j|) with c = 3L + n + 2L + 8, and twice that covers
  /// the rounding of the bound's own evaluation.
  S consistency_allowance(int s, bool of_diffuse = false) const {
    using std::abs;
    if constexpr (is_exact_v<S>) {
      return S(0);
    } else {
      const int L = basis_.size(), n = static_cast<int>(neighbours_.size());
      const S eps = ScalarTraits<S>::epsilon();
      const S c = S(3 * L + n + 2 * L + 8) * eps;
      const S gamma = c / (S(1) - c);
      const Matrix<S>& N = of_diffuse ? diffuse_z_ : shapes_z_;
      const Vector<S> a_s = of_diffuse ? Vector<S>(solver_.solve(rhs_[static_cast<std::size_t>(s)]))
                                       : alpha_[static_cast<std::size_t>(s)];
      const std::vector<Matrix<S>>& abs_gram = absolute_grams();
      Vector<S> bound = solver_.backward_scale() * a_s.cwiseAbs() + abs_gram[0] * a_s.cwiseAbs() +
                        rhs_[static_cast<std::size_t>(s)].cwiseAbs();
      if (!of_diffuse)
        for (const auto& [u, t] : terms_[static_cast<std::size_t>(s)])
          bound += abs_gram[static_cast<std::size_t>(u)] * alpha_[static_cast<std::size_t>(t)].cwiseAbs();
      for (int q = 0; q < n; ++q)
        for (int a = 0; a < L; ++a) bound(a) += abs(N(q, s)) * S(abs(P_(q, a)));
      return S(2) * gamma * bound.maxCoeff();
    }
  }

  /// ρ^|s|, the factor between slot s's z-units and x-units.
  S rho_power(int s) const {
    const int o = slot_order(cloud_.d, s);
    return o == 0 ? S(1) : o == 1 ? cloud_.rho : S(cloud_.rho * cloud_.rho);
  }

  /// The terms (u, t), u ≥ 1, of slot s's Leibniz sum: ∂^s(w α) minus the
  /// term w ∂^s α: (i, 0) for a gradient slot; (i, k), (k, i), (ik, 0) for a
  /// Hessian slot.
  const std::vector<std::pair<int, int>>& recursion_terms(int s) const { return terms_.at(static_cast<std::size_t>(s)); }

 private:
  void set_up() {
    if (K_ < 0 || K_ > 2) throw std::invalid_argument("derivative order " + std::to_string(K_) + " is not 0, 1 or 2");
    if (K_ > cloud_.window.derivative_limit())
      throw std::invalid_argument("the " + cloud_.window.name() + " window is only C^" +
                                  std::to_string(cloud_.window.window().smoothness()));
    const int d = cloud_.d, L = basis_.size();
    slots_ = derivative_slots(d, K_);
    pv_.resize(static_cast<std::size_t>(L));
    wv_.resize(static_cast<std::size_t>(slots_));
    gram_.assign(static_cast<std::size_t>(slots_), Matrix<S>::Zero(L, L));
    alpha_.assign(static_cast<std::size_t>(slots_), Vector<S>::Zero(L));
    residual_ = Vector<S>::Zero(L);
    // T^(s) in z-units.
    rhs_.assign(static_cast<std::size_t>(slots_), Vector<S>::Zero(L));
    rhs_[0](0) = S(1);
    if (K_ >= 1)
      for (int i = 0; i < d; ++i)
        if (const int a = basis_.linear(i); a >= 0) rhs_[static_cast<std::size_t>(gradient_slot(i))](a) = S(-1);
    if (K_ >= 2)
      for (int i = 0; i < d; ++i)
        for (int k = i; k < d; ++k)
          if (const int a = basis_.quadratic(i, k); a >= 0)
            rhs_[static_cast<std::size_t>(hessian_slot(d, i, k))](a) = S(i == k ? 2 : 1);
    terms_.assign(static_cast<std::size_t>(slots_), {});
    for (int s = 1; s < slots_; ++s) {
      auto& t = terms_[static_cast<std::size_t>(s)];
      if (s <= d) {
        t = {{s, 0}};
        continue;
      }
      for (int i = 0; i < d; ++i)
        for (int k = i; k < d; ++k)
          if (hessian_slot(d, i, k) == s) t = {{gradient_slot(i), gradient_slot(k)}, {gradient_slot(k), gradient_slot(i)}, {s, 0}};
    }
  }

  /// A^(s) = Σ_j |∂^s w_j| |P_j||P_j|ᵀ, for the floating allowance only:
  /// made on the first request after a reinit.
  const std::vector<Matrix<S>>& absolute_grams() const {
    using std::abs;
    if (abs_ready_) return abs_gram_;
    const int L = basis_.size(), n = static_cast<int>(neighbours_.size());
    abs_gram_.assign(static_cast<std::size_t>(slots_), Matrix<S>::Zero(L, L));
    for (int s = 0; s < slots_; ++s) {
      Matrix<S>& A = abs_gram_[static_cast<std::size_t>(s)];
      for (int q = 0; q < n; ++q) {
        const S aw = abs(W_(q, s));
        if (aw == S(0)) continue;
        for (int a = 0; a < L; ++a) {
          const S awa = aw * S(abs(P_(q, a)));
          for (int b = a; b < L; ++b) A(a, b) += awa * S(abs(P_(q, b)));
        }
      }
      for (int a = 0; a < L; ++a)
        for (int b = 0; b < a; ++b) A(a, b) = A(b, a);
    }
    abs_ready_ = true;
    return abs_gram_;
  }

  std::optional<CloudSearch> own_search_;
  const Cloud<S>& cloud_;
  const CloudSearch& search_;
  CloudWindowTables<S> windows_;
  MultiIndices basis_;
  int K_, slots_ = 1;
  bool diffuse_;
  std::vector<int> neighbours_, candidates_;
  CloudSearch::Found found_;
  S x_[max_dimension];
  std::vector<S> pv_, wv_;
  Matrix<S> P_, W_, shapes_z_, diffuse_z_;
  std::vector<Matrix<S>> gram_;
  mutable std::vector<Matrix<S>> abs_gram_;
  mutable bool abs_ready_ = false;
  std::vector<Vector<S>> rhs_, alpha_;
  Vector<S> residual_, product_;
  std::vector<std::vector<std::pair<int, int>>> terms_;
  GramSolver<S> solver_;
  bool singular_ = false;
};

}  // namespace enrich
