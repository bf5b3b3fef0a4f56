// The batch kernel of batch_evaluator.hpp and the evaluator's members: one
// template over the scalar S (double, long double, float128, Mpfr,
// Rational), m + 1 = M1 (a compile-time size, or 0 for "set at run time"),
// the highest derivative KK ≤ 2 and the work space's capacity Cap ≥ m + 1
// (kernel_common.hpp).
//
// The mathematics is evaluate()'s (evaluator.hpp); what changes is how much
// of it is computed. In 1D with the scaled basis P(z) = (1, z, …, z^m),
// z_j = (x − x_j)/ρ, the Gram matrix of (2.8) is a Hankel matrix,
//     M^(0)_ab = Σ_j φ_j z_j^(a+b),
// and by Lemma 3.2 and Leibniz's rule so are its derivatives,
//     M^(k)_ab = ρ^(−k) Σ_j d^k/dz^k [φ z^(a+b)](z_j)
//              = ρ^(−k) Σ_t C(k,t) (n)_t ν_(k−t, n−t),   n = a + b,
// with the window moments ν_(i,n) = Σ_j φ^(i)(z_j) z_j^n and (n)_t the falling
// factorial. So a point costs (K+1)(2m+1) multiply-adds per neighbour for all
// of M, M', M'' instead of (K+1)(K+2)/2 outer products of size (m+1)².
// Likewise (3.24) needs α^(s)ᵀ P^(t)(z_j) = q_s^(t)(z_j) for the polynomial
// q_s(z) = Σ_a α^(s)_a z^a, one Horner sweep of degree m − t, so
//     d^k N_j^ρ/dx^k = Σ_s C(k,s) ρ^(s−k) Σ_t C(k−s,t) φ^(k−s−t)(z_j) q_s^(t)(z_j).
// T^(k) is evaluate()'s: the product form of right_hand_side.hpp.
// α^(k) = M⁻¹ [T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s)] (proof of Lemma 3.6) with
// an unpivoted LDLᵀ of the symmetric positive definite M^(0) (Remark 2.3),
// Eigen's partial-pivoting LU if a pivot is not positive (round-off only: in
// exact arithmetic every pivot of a regular M^(0) is positive).
//
// Each phase is written once, for every scalar (phases.hpp): hardware floats
// run it in blocks of four neighbours and four points (for the vector units),
// MPFR and rationals in one lane with in-place arithmetic (inplace.hpp).
// Rationals take the window and moments, and (3.24), on one common
// denominator instead (exact_moments.hpp: the same values, exactly, with one
// gcd per value). Work space lives in one object per chunk of points: no
// heap allocation per point or, for MPFR and GMP, per operation.
#pragma once

#include "arith/errors.hpp"
#include "arith/parallel.hpp"
#include "core/batch_evaluator.hpp"
#include "core/exact_moments.hpp"
#include "core/phases.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace enrich::core {

namespace detail {

/// α^(k), k = 0..K, of point q into out.alpha.
template <class S, int Cap>
void keep_alpha(BatchOf<S>& out, std::size_t q, int m1, const S (&alpha)[max_derivative + 1][Cap]) {
  for (int k = 0; k <= out.K; ++k)
    for (int a = 0; a < m1; ++a) out.alpha[out.alpha_index(q, k, a)] = alpha[k][a];
}

/// With BatchOptions::details: M^(k), T^(k) and T_bound of point q into out.
template <bool General, class S, int KK, int Cap>
void keep_details(BatchOf<S>& out, std::size_t q, const Slot<S, KK, Cap>& sl) {
  for (int k = 0; k <= out.K; ++k)
    for (int a = 0; a < sl.m1; ++a) {
      for (int b = 0; b < sl.m1; ++b) out.gram[out.gram_index(q, k, a, b)] = sl.template M<General>(k, a, b);
      out.T[out.alpha_index(q, k, a)] = sl.T[k][a];
      out.T_bound[out.alpha_index(q, k, a)] = sl.T_bound[k][a];
    }
}

/// N_bound of point q (BatchOf): Σ_s C(k,s) ρ^(s−k) |α^(s)|ᵀ |G_j^(k−s)|
/// with G_j^(r) = d^r[P φ]/dz^r (z_j) = Σ_t C(r,t) φ^(r−t)(z_j) P^(t)(z_j)
/// (Leibniz; P^(t)_a = (a)_t z^(a−t)). Only
/// evaluate()'s one-point call asks for it: plain arithmetic is enough. In
/// the general basis G_j is the slot's.
template <bool General, class S, int KK, int Cap>
void keep_shape_bounds(BatchOf<S>& out, std::size_t q, const Slot<S, KK, Cap>& sl, int m, const Work<S, Cap>& W) {
  using std::abs;
  std::vector<S> power(static_cast<std::size_t>(m + 1)), G(static_cast<std::size_t>((KK + 1) * (m + 1)));
  for (int j = 0; j < sl.n; ++j) {
    const S& z = sl.V.z[static_cast<std::size_t>(j)];
    power[0] = 1;
    if constexpr (!General)
      for (int a = 1; a <= m; ++a) power[static_cast<std::size_t>(a)] = power[static_cast<std::size_t>(a - 1)] * z;
    for (int r = 0; r <= KK; ++r)
      for (int a = 0; a <= m; ++a) {
        S g(0);
        if constexpr (General)
          g = sl.G[sl.at(j, r, a)];
        else
          for (int t = 0; t <= std::min(r, a); ++t)
            g += S(binom(r, t) * falling(a, t)) * sl.V.phi_at(j, r - t) * power[static_cast<std::size_t>(a - t)];
        G[static_cast<std::size_t>(r * (m + 1) + a)] = abs(g);
      }
    for (int k = 0; k <= KK; ++k) {
      S bound(0);
      for (int s = 0; s <= k; ++s) {
        S dot(0);
        for (int a = 0; a <= m; ++a) dot += abs(sl.alpha[s][a]) * G[static_cast<std::size_t>((k - s) * (m + 1) + a)];
        bound += W.coef[k][s] * dot;
      }
      out.N_bound[out.shape_index(q, j, k)] = bound;
    }
  }
}

/// C(k,s), C(k,s) ρ^(s−k) of (3.24) and the Hankel coefficients C(k,s) (n)_s
/// of Lemma 3.2 into the work space.
template <class S, int KK, int Cap>
void init_coefficients(Work<S, Cap>& W, const S& rho, int n_moments) {
  W.rho_pow[0] = 1;
  for (int k = 1; k <= KK; ++k) InPlace<S>::mul(W.rho_pow[k], W.rho_pow[k - 1], rho);
  for (int k = 0; k <= KK; ++k)
    for (int s = 0; s <= k; ++s) {
      W.binomial[k][s] = binom(k, s);
      InPlace<S>::div(W.coef[k][s], W.binomial[k][s], W.rho_pow[k - s]);
      for (int nn = 0; nn < n_moments; ++nn) W.hankel_coef[k][s][nn] = nn < s ? 0 : binom(k, s) * falling(nn, s);
    }
}

/// I_x^ρ = [lo(), lo() + n) and the element of x: advanced from the previous
/// point while the points ascend (the predicates of Particles::neighbours and
/// FeMesh::element_of), by binary search otherwise.
template <class S>
class PointLocator {
 public:
  PointLocator(const Problem<S>& pb, int stride)
      : pb_(pb), xp_(pb.particles.positions()), vertices_(pb.mesh.vertices()), stride_(stride) {}

  /// n = card I_x^ρ and the element of x; x must outlive the next call.
  std::pair<int, int> operator()(const S& x) {
    const S& rho = pb_.particles.rho();
    const int np = static_cast<int>(xp_.size()), nv = static_cast<int>(vertices_.size());
    if (previous_ && x >= *previous_) {
      auto outside_left = [&](int j) {
        InPlace<S>::sub(u_, x, xp_[static_cast<std::size_t>(j)]);
        return u_ > rho;
      };
      auto inside_right = [&](int j) {
        InPlace<S>::sub(u_, xp_[static_cast<std::size_t>(j)], x);
        return u_ <= rho;
      };
      while (lo_ < np && outside_left(lo_)) ++lo_;
      hi_ = std::max(hi_, lo_);
      while (hi_ < np && inside_right(hi_)) ++hi_;
      while (below_ < nv && vertices_[static_cast<std::size_t>(below_)] <= x) ++below_;
    } else {
      std::tie(lo_, hi_) = pb_.particles.neighbours(x);
      below_ = static_cast<int>(std::upper_bound(vertices_.begin(), vertices_.end(), x) - vertices_.begin());
    }
    previous_ = &x;
    const int n = hi_ - lo_;
    if (n > stride_) throw std::logic_error("fast batch: more neighbours than the stride");
    return {n, std::clamp(below_ - 1, 0, pb_.mesh.elements() - 1)};
  }
  int lo() const { return lo_; }

 private:
  const Problem<S>& pb_;
  const std::vector<S>& xp_;
  const std::vector<S>& vertices_;
  int stride_;
  int lo_ = 0, hi_ = 0, below_ = 0;  // `below_` vertices are ≤ x
  const S* previous_ = nullptr;
  S u_;
};

/// The exact engine's moments on one common denominator (exact_moments.hpp);
/// nothing for the other scalars.
struct NoExactMoments {
  NoExactMoments(const Window&, int) {}
};
template <class S, int KK, int Cap>
using ExactMomentsOf = std::conditional_t<is_exact_v<S>, ExactMoments<KK, Cap>, NoExactMoments>;

/// The windows are not φ((x − x_j)/ρ) of one fixed ρ: per-particle
/// dilations, or a support that moves with x (at K ≥ 1). The exact engine's
/// integer moments (one common fixed ρ) then give way to the generic phases.
template <class S>
bool windows_vary(const Problem<S>& pb, int K) {
  return pb.particles.per_particle() || (K > 0 && pb.particles.support_slope() != 0);
}

/// A point's first phase into its slot (its n = card I_x^ρ neighbours from
/// sl.lo): z_j, φ^(i)(z_j) and the window
/// moments ν_(i,n) = Σ_j φ^(i)(z_j) z_j^n, then, where M(x) is regular,
/// M^(k) (Lemma 3.2, or the general basis's products) and T^(k). A singular
/// M(x) (Remark 2.3) is a status, not an exception: the slot is not solved
/// and gives no values.
template <class S, int M1, int KK, int Cap, bool General>
void prepare_slot(Slot<S, KK, Cap>& sl, const S& x, int n, int e, const Problem<S>& pb, const BatchOptions& opt,
                  const WindowTables<S>& window, RightHandSide<S, KK>& rhs, ExactMomentsOf<S, KK, Cap>& exact_moments,
                  Work<S, Cap>& W) {
  const int n_moments = M1 > 0 ? 2 * M1 - 1 : 2 * pb.m + 1;  // a compile-time size where M1 is
  const S& rho = pb.particles.rho();
  const S* near = &pb.particles.positions()[static_cast<std::size_t>(sl.lo)];
  // Per-particle dilations: the neighbours' ρ_j; a per-target support
  // moving with x: its slope, which enters the windows' derivatives.
  const S* dil = pb.particles.per_particle() ? &pb.particles.dilations()[static_cast<std::size_t>(sl.lo)] : nullptr;
  const S* slope = KK > 0 && pb.particles.support_slope() != 0 ? &pb.particles.support_slope() : nullptr;
  bool done = false;
  if constexpr (is_exact_v<S> && !General)
    if (!windows_vary(pb, KK)) {
      sl.positive = exact_moments(x, near, rho, n, n_moments, sl.V.z.data(), sl.V.phi.data(), sl.V.padded, sl.hankel);
      done = true;
    }
  if (!done) {
    sl.positive = window_values<S, KK>(window, x, near, rho, dil, slope, n, sl.V, W);
    if constexpr (!General) moments<S, KK, (M1 > 0 ? 2 * M1 - 1 : 0)>(n, n_moments, sl.V, W, sl.hankel);
  }
  sl.singular = sl.positive < pb.m + 1;
  if (sl.singular) return;
  if constexpr (General)
    general_gram(opt.basis, x, near, rho, sl, W);
  else
    hankel_derivatives<S, KK>(sl.hankel, n_moments, W);  // M^(k), Lemma 3.2
  if (opt.error_bound || opt.details)
    remainder_terms<S, KK, true>(pb, x, e, rhs, sl.T, sl.T_bound);
  else
    remainder_terms<S, KK>(pb, x, e, rhs, sl.T, sl.T_bound);
}

/// A solved point's values into out: N_j^ρ(k) by (3.24) with q_s^(t)(z_j)
/// by Horner over β_(s,t),a = (a+t)_t α^(s)_(a+t), α and the details if
/// asked, and in hardware floats the running-error bound η, with
/// needs_engine where η > `allowed`.
template <class S, int M1, int KK, int Cap, bool General>
void finish_point(BatchOf<S>& out, std::size_t q, const Slot<S, KK, Cap>& sl, bool pivoted, int stride, int m_run,
                  const S& rho, [[maybe_unused]] bool generic_windows, const BatchOptions& opt, const S& allowed,
                  ExactMomentsOf<S, KK, Cap>& exact_moments, Work<S, Cap>& W) {
  const int m1 = M1 > 0 ? M1 : m_run + 1, m = m1 - 1;  // compile-time sizes where M1 is
  out.first[q] = sl.lo;
  out.singular[q] = sl.singular;
  if (opt.details) out.positive[q] = sl.positive;
  if (sl.singular) {
    out.count[q] = 0;
    out.pivoted[q] = 0;
    if (opt.error_bound) {
      out.eta[q] = 0;
      out.needs_engine[q] = 0;
    }
    return;
  }
  out.count[q] = sl.n;
  out.pivoted[q] = pivoted;
  S* Nq = out.N.data() + q * static_cast<std::size_t>(stride) * (KK + 1);
  if constexpr (!General) derivative_coefficients(sl, W, m1);
  if constexpr (General)
    shapes_general(sl, W, Nq);
  else if constexpr (is_exact_v<S>) {
    if (generic_windows)
      shapes<S, KK, M1>(sl, m, W, Nq);
    else
      exact_moments.shapes([&](int s, int t) { return t == 0 ? sl.alpha[s] : W.beta[s][t]; }, m, rho, sl.n, Nq);
  } else {
    shapes<S, KK, M1>(sl, m, W, Nq);
  }
  if (opt.alpha) keep_alpha(out, q, m1, sl.alpha);
  if (opt.details) {
    keep_details<General>(out, q, sl);
    keep_shape_bounds<General>(out, q, sl, m, W);
  }
  if constexpr (std::is_floating_point_v<S>)
    if (opt.error_bound) {
      // The cheaper bound first where it pays: at K = 0, and at K ≥ 1
      // where m + 1 is a compile-time size, whose matrix products with
      // M⁻¹ unroll; at run-time sizes it costs nearly as much as
      // error_bound, so there error_bound alone. The decisions are the
      // same either way (tests/test_fast_batch.cpp; costs in
      // data/reports/perf/callgrind.md).
      S res[KK + 1][Cap];
      residual_bounds<General>(sl, W, m1, res);
      out.eta[q] = std::numeric_limits<S>::infinity();
      if constexpr (KK == 0 || M1 > 0) out.eta[q] = cheap_error_bound<General, M1>(sl, W, m, Nq, res);
      if (!(out.eta[q] <= allowed)) out.eta[q] = error_bound<General, M1>(sl, W, m, Nq, res);
      out.needs_engine[q] = !(out.eta[q] <= allowed);
    }
}

/// The chain for the points [begin, end) of xs into out (already sized),
/// with a work space for m + 1 ≤ Cap: blocks of lanes_of<S> points, each
/// phase once (phases.hpp). General: a basis other than the scaled one.
/// With opt.error_bound, needs_engine is set where η > `allowed` (in ε).
template <class S, int M1, int KK, int Cap, bool General>
void kernel(const Problem<S>& pb, const WindowTables<S>& window, int stride, const BatchOptions& opt, const S& allowed,
            const S* xs, std::size_t begin, std::size_t end, BatchOf<S>& out) {
  constexpr int L = lanes_of<S>;
  const int m1 = M1 > 0 ? M1 : pb.m + 1, n_moments = 2 * m1 - 1;
  Work<S, Cap> W;
  RightHandSide<S, KK> rhs(pb.p(), pb.m, KK, opt.basis, pb.mode, opt.diffuse);  // T^(k)
  ExactMomentsOf<S, KK, Cap> exact_moments(pb.window, stride);
  init_coefficients<S, KK>(W, pb.particles.rho(), n_moments);
  PointLocator<S> locate(pb, stride);
  std::vector<Slot<S, KK, Cap>> slots;
  const auto lanes_used = std::min<std::size_t>(L, end - begin);  // one point: one slot (evaluate_one)
  for (std::size_t l = 0; l < lanes_used; ++l) slots.emplace_back(stride, m1, General);
  for (std::size_t qb = begin; qb < end; qb += L) {
    const int count = static_cast<int>(std::min<std::size_t>(L, end - qb));
    for (int l = 0; l < count; ++l) {
      const S& x = xs[qb + static_cast<std::size_t>(l)];
      Slot<S, KK, Cap>& sl = slots[static_cast<std::size_t>(l)];
      const auto [n, e] = locate(x);
      sl.lo = locate.lo();
      sl.n = n;
      prepare_slot<S, M1, KK, Cap, General>(sl, x, n, e, pb, opt, window, rhs, exact_moments, W);
    }
    // α^(k) = M⁻¹ [T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s)], the block's points side by side.
    bool pivoted[L];
    solve_slots<S, M1, KK, Cap, General>(pivoted, slots, count, m1, W, opt.error_bound, opt.factorisation);
    for (int l = 0; l < count; ++l)
      finish_point<S, M1, KK, Cap, General>(out, qb + static_cast<std::size_t>(l), slots[static_cast<std::size_t>(l)],
                                            pivoted[l], stride, m1 - 1, pb.particles.rho(),
                                            windows_vary(pb, KK), opt, allowed, exact_moments, W);
  }
}

template <class S, int M1, int Cap, bool General = false>
void run_K(int K, const Problem<S>& pb, const WindowTables<S>& w, int stride, const BatchOptions& opt, const S& allowed,
           const S* xs, std::size_t b, std::size_t e, BatchOf<S>& out) {
  switch (K) {
    case 0: return kernel<S, M1, 0, Cap, General>(pb, w, stride, opt, allowed, xs, b, e, out);
    case 1: return kernel<S, M1, 1, Cap, General>(pb, w, stride, opt, allowed, xs, b, e, out);
    default: return kernel<S, M1, 2, Cap, General>(pb, w, stride, opt, allowed, xs, b, e, out);
  }
}

/// Compile-time sizes where the compiler can use them (floating hardware
/// types, m = 2, 3, 4, the scaled basis); one run-time-size kernel
/// otherwise, with the small work space for m ≤ 12 and the large one above.
template <class S>
void run(int K, const Problem<S>& pb, const WindowTables<S>& w, int stride, const BatchOptions& opt, const S& allowed,
         const S* xs, std::size_t b, std::size_t e, BatchOf<S>& out) {
  if (opt.basis != Basis::scaled || opt.outer_products) {
    if (pb.m + 1 <= capacity) return run_K<S, 0, capacity, true>(K, pb, w, stride, opt, allowed, xs, b, e, out);
    return run_K<S, 0, large_capacity, true>(K, pb, w, stride, opt, allowed, xs, b, e, out);
  }
  if constexpr (std::is_floating_point_v<S>) {
    switch (pb.m + 1) {
      case 3: return run_K<S, 3, capacity>(K, pb, w, stride, opt, allowed, xs, b, e, out);
      case 4: return run_K<S, 4, capacity>(K, pb, w, stride, opt, allowed, xs, b, e, out);
      case 5: return run_K<S, 5, capacity>(K, pb, w, stride, opt, allowed, xs, b, e, out);
      default: break;
    }
  }
  if (pb.m + 1 <= capacity) return run_K<S, 0, capacity>(K, pb, w, stride, opt, allowed, xs, b, e, out);
  run_K<S, 0, large_capacity>(K, pb, w, stride, opt, allowed, xs, b, e, out);
}

/// Whether a batch in S has a wider batch to redo its uncertified points
/// in (Wider<S>, extended_precision.hpp: double → long double → float128).
template <class S>
inline constexpr bool has_wider = !std::is_void_v<typename Wider<S>::type>;

/// A problem converted exactly into W = Wider<S> (the element nodes and
/// particles as the S engine has them, as the point evaluator widens) and its batch
/// with the error bound on, keeping a point within the same absolute
/// allowance as the S batch: `allowed` S-ε in W's ε. That batch has its own
/// twin where W has a wider type (long double → float128), which has no
/// bound: float128 is the last resort, kept as the point evaluator keeps it.
template <class S>
struct WideTwin {
  using W = typename Wider<S>::type;
  static Problem<W> convert(const Problem<S>& pb) {
    auto wide = [](const std::vector<S>& v) {
      std::vector<W> w;
      w.reserve(v.size());
      for (const S& x : v) w.push_back(W(x));
      return w;
    };
    return Problem<W>{FeMesh<W>(wide(pb.mesh.vertices()), pb.p(), wide(pb.mesh.nodes())),
                      Particles<W>(wide(pb.particles.positions()), W(pb.particles.rho()), wide(pb.particles.dilations()),
                                   std::nullopt, W(pb.particles.support_slope())),
                      pb.window, pb.m, pb.mode};
  }
  /// S's ε in W's ε (a power of 2: exact).
  static W ratio() { return W(ScalarTraits<S>::epsilon()) / ScalarTraits<W>::epsilon(); }
  WideTwin(const Problem<S>& narrow, int K, const BatchOptions& o, const PrecisionPolicy& policy, const S& allowed)
      : pb(convert(narrow)),
        batch(pb, K,
              BatchOptions((o.alpha ? update_alpha : update_shapes) | update_error_bound,
                           EvalOptions{o.basis, o.factorisation, o.outer_products, o.diffuse}),
              policy, W(allowed) * ratio()) {}
  Problem<W> pb;
  BatchEvaluatorOf<W> batch;
};

}  // namespace detail

template <class S>
void BatchEvaluatorOf<S>::check_limits(const Problem<S>& pb, int K, int diffuse) {
  const int m_min = pb.mls() ? 1 : 2;  // enriched: m > p ≥ 1
  if (pb.m < m_min || pb.m > max_consistency)
    throw BadInput("consistency", std::to_string(pb.m),
                   pb.mls() ? "the evaluation core takes 1 ≤ m ≤ 30 in MLS mode" : "the evaluation core takes 2 ≤ m ≤ 30");
  if (K < 0 || K > std::min(max_derivative, pb.window.derivative_limit()))
    throw BadInput("derivatives", std::to_string(K), "the evaluation core takes K ≤ min(2, smoothness of the window)");
  if (pb.p() > max_fe_order) throw BadInput("order", std::to_string(pb.p()), "the evaluation core takes p ≤ 12");
  if (diffuse < 0) return;
  if (!pb.mls())
    throw BadInput("diffuse", std::to_string(diffuse),
                   "diffuse operator coefficients are those of plain MLS (enrichment.mode = \"mls\")");
  if (diffuse > pb.m)
    throw BadInput("diffuse", std::to_string(diffuse), "exceeds the consistency m = " + std::to_string(pb.m));
  if (K != 0) throw BadInput("derivatives", std::to_string(K), "a diffuse operator is evaluated with K = 0");
}

template <class S>
BatchEvaluatorOf<S>::BatchEvaluatorOf(const Problem<S>& pb, int K, BatchOptions options, PrecisionPolicy policy)
    : BatchEvaluatorOf(pb, K, options, policy, S(policy.threshold)) {}

template <class S>
BatchEvaluatorOf<S>::BatchEvaluatorOf(const Problem<S>& pb, int K, BatchOptions options, PrecisionPolicy policy,
                                      const S& allowed)
    : pb_(pb), K_(K), options_(options), allowed_(allowed), tables_(window_tables(pb.window)) {
  if constexpr (!std::is_floating_point_v<S>) options_.error_bound = false;  // no wider engine to hand over to
  check_limits(pb, K, options.diffuse);
  if (pb.particles.per_target())
    throw BadInput("particles.target_factor", "(per-target support)",
                   "a support chosen per target is evaluated point by point (enrich eval, run, golden; Python's "
                   "evaluate); this command sweeps many points with one support");
  // The widest I_x^ρ: particles in a closed interval of length 2ρ, widened by
  // 8ε relative for the rounding of the membership tests (checked per point;
  // exactly 2ρ in rationals).
  const auto& xp = pb.particles.positions();
  const S width = 2 * pb.particles.rho() * (1 + 8 * ScalarTraits<S>::epsilon());
  int widest = 0;
  for (std::size_t i = 0, j = 0; i < xp.size(); ++i) {
    j = std::max(j, i);
    while (j < xp.size() && xp[j] - xp[i] <= width) ++j;
    widest = std::max(widest, static_cast<int>(j - i));
  }
  stride_ = widest + 1;
  if constexpr (detail::has_wider<S>)
    if (options_.error_bound && policy.widens())
      wide_ = std::make_shared<const detail::WideTwin<S>>(pb, K, options_, policy, allowed_);
}

template <class S>
void BatchEvaluatorOf<S>::widen(std::span<const S> x, BatchOf<S>& out) const {
  if constexpr (detail::has_wider<S>) {
    using W = typename Wider<S>::type;
    std::vector<std::size_t> flagged;
    std::vector<W> xw;
    for (std::size_t q = 0; q < x.size(); ++q)
      if (out.needs_engine[q]) {
        flagged.push_back(q);
        xw.push_back(W(x[q]));
      }
    if (flagged.empty()) return;
    BatchOf<W> wide;
    wide_->batch.evaluate(xw, wide, 1);  // which widens its own uncertified points further
    // W's values rounded back (float128 through long double, as the point evaluator rounds them).
    using Via = std::conditional_t<std::is_same_v<W, Quad>, long double, W>;
    auto down = [](const W& v) { return static_cast<S>(static_cast<Via>(v)); };
    const int m1 = pb_.m + 1;
    for (std::size_t i = 0; i < flagged.size(); ++i) {
      const std::size_t q = flagged[i];
      // A point whose I_x^ρ moves in the wider arithmetic goes to the engine.
      if (wide.needs_engine[i] || wide.singular[i] || wide.first[i] != out.first[q] || wide.count[i] != out.count[q])
        continue;
      for (int j = 0; j < out.count[q]; ++j)
        for (int k = 0; k <= K_; ++k) out.N[out.shape_index(q, j, k)] = down(wide.shape(i, j, k));
      if (options_.alpha)
        for (int k = 0; k <= K_; ++k)
          for (int a = 0; a < m1; ++a) out.alpha[out.alpha_index(q, k, a)] = down(wide.alpha_of(i, k, a));
      // η in S's ε; float128 has no bound (NaN), as the point evaluator keeps its values without one.
      if constexpr (std::is_floating_point_v<W>)
        out.eta[q] = down(wide.eta[i] / detail::WideTwin<S>::ratio());
      else
        out.eta[q] = std::numeric_limits<S>::quiet_NaN();
      out.needs_engine[q] = 0;
      out.widened[q] = 1;
    }
  }
}

template <class S>
void BatchEvaluatorOf<S>::evaluate_range(const S* x, std::size_t begin, std::size_t end, BatchOf<S>& out) const {
  detail::run<S>(K_, pb_, *tables_, stride_, options_, allowed_, x, begin, end, out);
}

namespace detail {

/// Sizes `out` for n points of (K, stride, options), growing only.
template <class S>
void prepare(BatchOf<S>& out, std::size_t n, int K, int stride, int m, const BatchOptions& options) {
  out.K = K;
  out.stride = stride;
  out.m = m;
  auto grow = [](auto& v, std::size_t size) {
    if (v.size() < size) v.resize(size);
  };
  grow(out.first, n);
  grow(out.count, n);
  grow(out.pivoted, n);
  grow(out.needs_engine, n);
  grow(out.widened, n);
  grow(out.singular, n);
  std::fill_n(out.widened.begin(), n, 0);
  if (!options.error_bound) std::fill_n(out.needs_engine.begin(), n, 0);
  if (options.error_bound) grow(out.eta, n);
  const std::size_t values = n * static_cast<std::size_t>(stride) * static_cast<std::size_t>(K + 1);
  grow(out.N, values);
  const std::size_t alphas = n * static_cast<std::size_t>(K + 1) * static_cast<std::size_t>(m + 1);
  if (options.alpha) grow(out.alpha, alphas);
  if (options.details) {
    grow(out.positive, n);
    grow(out.gram, n * static_cast<std::size_t>(K + 1) * static_cast<std::size_t>((m + 1) * (m + 1)));
    grow(out.T, alphas);
    grow(out.T_bound, alphas);
    grow(out.N_bound, values);
  }
}

}  // namespace detail

template <class S>
std::shared_ptr<const detail::WindowTables<S>> BatchEvaluatorOf<S>::window_tables(const Window& window) {
  return std::make_shared<const detail::WindowTables<S>>(window);
}

template <class S>
void BatchEvaluatorOf<S>::evaluate_one(const Problem<S>& pb, int K, BatchOptions options, const S& x,
                                       BatchOf<S>& out, const detail::WindowTables<S>* tables) {
  if constexpr (!std::is_floating_point_v<S>) options.error_bound = false;
  check_limits(pb, K, options.diffuse);
  const auto [lo, hi] = pb.particles.neighbours(x);
  const int stride = std::max(hi - lo, 1);
  detail::prepare(out, 1, K, stride, pb.m, options);
  std::optional<detail::WindowTables<S>> own;
  if (!tables) tables = &own.emplace(pb.window);
  detail::run<S>(K, pb, *tables, stride, options, S(PrecisionPolicy{}.threshold), &x, 0, 1, out);
}

template <class S>
void BatchEvaluatorOf<S>::evaluate(std::span<const S> x, BatchOf<S>& out, int threads) const {
  const std::size_t n = x.size();
  detail::prepare(out, n, K_, stride_, pb_.m, options_);
  threads = std::max(1, std::min<int>(threads, static_cast<int>(n / 64) + 1));
  if (threads == 1) {
    evaluate_range(x.data(), 0, n, out);
    if (wide_) widen(x, out);
    return;
  }
  for_each_part(n, static_cast<std::size_t>(threads),
                [&](std::size_t, std::size_t b, std::size_t e) { evaluate_range(x.data(), b, e, out); });
  if (wide_) widen(x, out);
}

}  // namespace enrich::core
