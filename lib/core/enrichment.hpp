// The particle shape functions of the enrichment, evaluated at one point x:
//   M(x) and its derivatives        (2.8), Lemma 3.2,
//   T(x) = P(0) − Σ_i P(z_i) N_i^h  (2.7), (3.21),
//   α(x) = M⁻¹ T and its derivatives by the recursion in the proof of Lemma 3.6,
//   N_j^ρ(x) and its derivatives    (2.4), (3.24),
// with z = (x − x_j)/ρ exactly as in the paper, so dz/dx = 1/ρ.
//
// One chain computes them: the batch core of core/batch_kernel.hpp called
// for one point (evaluate_core), so `run`, `eval`, `golden`, `prove`,
// `audit` and the commands' sweeps share one computation, value for value.
// Its options (core::BatchOptions) are the basis and the factorisation; the
// engine adds the widening of a point whose error bound is too large.
#pragma once

#include "arith/extended_precision.hpp"
#include "core/batch_evaluator.hpp"
#include "model/basis_kind.hpp"
#include "model/lagrange.hpp"
#include "model/problem.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace enrich {

/// M(x) is singular: fewer than m + 1 particles have φ((x − x_j)/ρ) > 0
/// (Remark 2.3 (i); in 1D distinct particles never form a degenerate
/// pattern (ii), and repeated positions are refused by the scene reader).
struct SingularGram : std::runtime_error {
  SingularGram(std::string x_text, int in_support, int positive, int needed)
      : std::runtime_error("M(x) is singular at x = " + x_text + ": " +
                           std::to_string(positive) + " particle(s) with φ > 0 (" +
                           std::to_string(in_support) + " in I_x^ρ), m + 1 = " +
                           std::to_string(needed) + " needed (Remark 2.3)"),
        in_support(in_support), positive(positive), needed(needed) {}
  int in_support, positive, needed;
};

/// Everything the engine computes at one point, for derivative orders 0..K.
template <class S>
struct PointEvaluation {
  S x;
  int K;
  LagrangeValues<S> fe;          ///< N_i^h and derivatives on the element of x
  std::vector<Matrix<S>> gram;   ///< M^(k), k = 0..K
  std::vector<Vector<S>> T;      ///< T^(k)
  std::vector<Vector<S>> T_bound;///< Σ of |terms| of T^(k) (running-error companion)
  std::vector<Vector<S>> alpha;  ///< α^(k)
  int first_particle = 0;        ///< I_x^ρ = [first_particle, first_particle + rows)
  Matrix<S> N;                   ///< N(j, k) = d^k N_j^ρ / dx^k, j over I_x^ρ
  Matrix<S> N_bound;             ///< Σ_s C(k,s) ρ^(s−k) |α^(s)|ᵀ |D^(k−s)[Pφ]|
  int positive_window = 0;       ///< particles with φ(z_j) > 0
  bool extended = false;         ///< the engine redid this point in Wider<S> (see evaluate)
};

/// What evaluate() computes in: the basis, and how α = M⁻¹ T is solved
/// (core::Factorisation; the audit measures all three, verify/README.md
/// "audit"). The engine's solve, ldlt, is kept where its running-error bound
/// η ≤ extension_threshold·ε and the whole point is redone in Wider<S> (long
/// double, then float128 if needed) elsewhere; lu and weighted_qr are S's
/// arithmetic as it comes, never widened.
struct EvalOptions {
  Basis basis = Basis::scaled;
  core::Factorisation factorisation = core::Factorisation::ldlt;
};

/// Every object of Section 2 at x ∈ [a, b] for derivative orders 0..K
/// (K ≤ min(2, smoothness of φ), m ≤ 30, p ≤ 12: the scene limits, else
/// BadInput) through the batch core (core/batch_evaluator.hpp,
/// evaluate_one) in the basis and with the factorisation of `options`:
/// M^(k) (Lemma 3.2: Hankel sequences in the scaled basis, outer products
/// in the others), T^(k) in product form (right_hand_side.hpp), α^(k) by the
/// recursion in the proof of Lemma 3.6, N_j^ρ by (3.24) and, when
/// `indicator` is given (double, long double, float128), the running-error
/// bound η in units of ε. The core reports a singular M(x) as a status;
/// here it becomes SingularGram, naming the point by `x_text`.
template <class S>
PointEvaluation<S> evaluate_core(const Problem<S>& pb, const S& x, int K, const std::string& x_text,
                                 core::BatchOptions options, S* indicator) {
  core::BatchOf<S> out;
  options.alpha = options.details = true;
  options.error_bound = indicator != nullptr;
  core::BatchEvaluatorOf<S>::evaluate_one(pb, K, options, x, out);
  const int m1 = pb.m + 1;
  if (out.singular[0]) {
    const auto [lo, hi] = pb.particles.neighbours(x);
    throw SingularGram(x_text, hi - lo, out.positive[0], m1);
  }
  PointEvaluation<S> ev{x, K, lagrange(pb.mesh, pb.mesh.element_of(x), x, K), {}, {}, {}, {}, out.first[0],
                        {}, {}, out.positive[0]};
  const int n = out.count[0];
  ev.gram.assign(K + 1, Matrix<S>(m1, m1));
  ev.T.assign(K + 1, Vector<S>(m1));
  ev.T_bound.assign(K + 1, Vector<S>(m1));
  ev.alpha.assign(K + 1, Vector<S>(m1));
  ev.N.resize(n, K + 1);
  ev.N_bound.resize(n, K + 1);
  for (int k = 0; k <= K; ++k) {
    for (int a = 0; a < m1; ++a) {
      for (int b = 0; b < m1; ++b) ev.gram[k](a, b) = out.gram[out.gram_index(0, k, a, b)];
      ev.T[k](a) = out.T[out.alpha_index(0, k, a)];
      ev.T_bound[k](a) = out.T_bound[out.alpha_index(0, k, a)];
      ev.alpha[k](a) = out.alpha[out.alpha_index(0, k, a)];
    }
    for (int j = 0; j < n; ++j) {
      ev.N(j, k) = out.N[out.shape_index(0, j, k)];
      ev.N_bound(j, k) = out.N_bound[out.shape_index(0, j, k)];
    }
  }
  if (indicator) *indicator = out.eta[0];
  return ev;
}

/// The engine's evaluation in S before any widening: the core's LDLᵀ in `basis`.
template <class S>
PointEvaluation<S> evaluate_plain(const Problem<S>& pb, const S& x, int K, const std::string& x_text, Basis basis,
                                  S* indicator) {
  return evaluate_core(pb, x, K, x_text, core::BatchOptions{.basis = basis}, indicator);
}

/// The point again in W = Wider<S>: the element of x and the neighbours
/// I_x^ρ, converted exactly into W, evaluated there and rounded back into S.
/// Rows keep the numbering of `plain` (a neighbour W finds just outside the
/// support, |x − x_j| > ρ, has N_j^ρ = 0 exactly).
template <class S>
PointEvaluation<S> evaluate_engine(const Problem<S>& pb, const S& x, int K, const std::string& x_text,
                                   Basis basis, const S& allowed);

template <class W, class S>
PointEvaluation<S> evaluate_wider(const Problem<S>& pb, const PointEvaluation<S>& plain,
                                  const std::string& x_text, Basis basis, const W& allowed) {
  const int e = plain.fe.element, n = static_cast<int>(plain.N.rows());
  std::vector<W> positions;
  for (int j = 0; j < n; ++j) positions.push_back(W(pb.particles.position(plain.first_particle + j)));
  // The element with S's own node coordinates (not recomputed in W): the
  // wider evaluation is of the same rounded problem.
  std::vector<W> nodes;
  for (int l = 0; l <= pb.p(); ++l) nodes.push_back(W(pb.mesh.node(pb.mesh.first_node(e) + l)));
  const Problem<W> local{FeMesh<W>({W(pb.mesh.vertices()[e]), W(pb.mesh.vertices()[e + 1])}, pb.p(), nodes),
                         Particles<W>(positions, W(pb.particles.rho())), pb.window, pb.m, pb.mode};
  const PointEvaluation<W> wide = evaluate_engine(local, W(plain.x), plain.K, x_text, basis, allowed);
  // Through long double when W is float128 (Boost converts float128 to the
  // built-in types); at most one extra rounding, below ε of S.
  using Via = std::conditional_t<std::is_same_v<W, Quad>, long double, W>;
  auto down = [](const auto& mat) { return mat.template cast<Via>().template cast<S>().eval(); };
  PointEvaluation<S> ev = plain;
  ev.fe.d = down(wide.fe.d);
  ev.fe.bound = down(wide.fe.bound);
  for (int k = 0; k <= plain.K; ++k) {
    ev.gram[k] = down(wide.gram[k]);
    ev.T[k] = down(wide.T[k]);
    ev.T_bound[k] = down(wide.T_bound[k]);
    ev.alpha[k] = down(wide.alpha[k]);
  }
  ev.N.setZero();
  ev.N_bound.setZero();
  ev.N.middleRows(wide.first_particle, wide.N.rows()) = down(wide.N);
  ev.N_bound.middleRows(wide.first_particle, wide.N.rows()) = down(wide.N_bound);
  ev.positive_window = wide.positive_window;
  ev.extended = true;
  return ev;
}

/// The engine's solve (ldlt): the direct evaluation in S, kept when its error bound
/// η ≤ `allowed` (in units of S's ε), else the point again in Wider<S>
/// with the same allowance expressed in the wider ε — double → long double
/// → float128, each step only where the one before was not accurate enough.
template <class S>
PointEvaluation<S> evaluate_engine(const Problem<S>& pb, const S& x, int K, const std::string& x_text,
                                   Basis basis, const S& allowed) {
  using W = typename Wider<S>::type;
  if constexpr (std::is_void_v<W>) {
    return evaluate_plain(pb, x, K, x_text, basis, static_cast<S*>(nullptr));  // nothing wider: η unused
  } else {
    S eta(0);
    PointEvaluation<S> ev = evaluate_plain(pb, x, K, x_text, basis, &eta);
    if (!(eta <= allowed)) {
      const W allowed_w = W(allowed) * (W(ScalarTraits<S>::epsilon()) / ScalarTraits<W>::epsilon());
      return evaluate_wider<W>(pb, ev, x_text, basis, allowed_w);
    }
    return ev;
  }
}

/// Evaluates every object of Section 2 at x with the options `opt`
/// (basis; the engine's ldlt by default). In the exact engine every option
/// gives the exact values; in double and long double the engine keeps its
/// plain result (evaluate_plain, bit for bit) wherever its error bound η ≤
/// extension_threshold·ε and redoes the point in a wider scalar elsewhere
/// (evaluate_engine), so N_j^ρ stays within a few hundred ε of the exact
/// value of the rounded problem up to κ(M) ≈ 1/ε_float128.
template <class S>
PointEvaluation<S> evaluate(const Problem<S>& pb, const S& x, int K, const std::string& x_text,
                            const EvalOptions& opt) {
  if (opt.factorisation == core::Factorisation::ldlt) {
    if constexpr (is_exact_v<S>)
      return evaluate_plain(pb, x, K, x_text, opt.basis, static_cast<S*>(nullptr));
    else
      return evaluate_engine(pb, x, K, x_text, opt.basis, S(core::extension_threshold));
  }
  return evaluate_core(pb, x, K, x_text, core::BatchOptions{.basis = opt.basis, .factorisation = opt.factorisation},
                       static_cast<S*>(nullptr));
}

/// The engine's evaluation in the paper's scaled basis (EvalOptions{}).
template <class S>
PointEvaluation<S> evaluate(const Problem<S>& pb, const S& x, int K, const std::string& x_text) {
  return evaluate(pb, x, K, x_text, EvalOptions{});
}

// The chain is compiled once per engine scalar, in enrichment_<scalar>.cpp;
// every other translation unit links those copies instead of instantiating
// it again (in the sanitizer build six files that did so took three to four
// minutes each). ENRICH_EVALUATE_INSTANCES(template, S) is the definition,
// ENRICH_EVALUATE_INSTANCES(extern template, S) the declaration.
#define ENRICH_EVALUATE_INSTANCES(KIND, S)                                                             \
  KIND PointEvaluation<S> evaluate_core<S>(const Problem<S>&, const S&, int, const std::string&,        \
                                           core::BatchOptions, S*);                                     \
  KIND PointEvaluation<S> evaluate<S>(const Problem<S>&, const S&, int, const std::string&,             \
                                      const EvalOptions&);                                              \
  KIND PointEvaluation<S> evaluate<S>(const Problem<S>&, const S&, int, const std::string&);
// The floating engines with a wider fallback also share evaluate_engine, so
// the long double → float128 chain is compiled once, in the long double file.
#define ENRICH_EVALUATE_ENGINE_INSTANCE(KIND, S) \
  KIND PointEvaluation<S> evaluate_engine<S>(const Problem<S>&, const S&, int, const std::string&, Basis, const S&);
// A file compiled with ENRICH_EVALUATE_EVERYWHERE instantiates its own copy
// (the mutation guards, tests/mutation/: a mutant header must reach them).
#ifndef ENRICH_EVALUATE_EVERYWHERE
ENRICH_EVALUATE_INSTANCES(extern template, double)
ENRICH_EVALUATE_INSTANCES(extern template, long double)
ENRICH_EVALUATE_ENGINE_INSTANCE(extern template, double)
ENRICH_EVALUATE_ENGINE_INSTANCE(extern template, long double)
ENRICH_EVALUATE_INSTANCES(extern template, Mpfr)
ENRICH_EVALUATE_INSTANCES(extern template, Rational)
#endif

}  // namespace enrich
