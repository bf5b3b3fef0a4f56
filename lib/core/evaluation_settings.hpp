// The settings of the evaluation core, shared by the point evaluator
// (core/evaluator.hpp) and the batch call (core/batch_evaluator.hpp):
//   UpdateFlags     — what is kept beside N_j^ρ(k) (deal.II's update flags);
//   EvalOptions     — how M, T and α are computed: the basis, the solve of
//                     α = M⁻¹ T and the outer-product form (in rationals
//                     every choice gives the same values);
//   PrecisionPolicy — where a floating-point evaluation is redone in a wider
//                     scalar, and whether a singular M(x) raises or is
//                     reported (Boost.Math's policies).
#pragma once

#include "model/basis_kind.hpp"

namespace enrich::core {

/// How α^(k) is solved from M^(0) (the audit measures all three, verify/README.md "audit"):
///   ldlt        — unpivoted LDLᵀ (M^(0) is symmetric positive definite when
///                 regular, Remark 2.3), partial-pivoting LU where a pivot is
///                 not positive (BatchOf::pivoted); the engine's solve;
///   lu          — partial-pivoting LU of M^(0) (exact in rationals);
///   weighted_qr — column-pivoted QR of W = diag(√φ_j) V (rows √φ_j P(z_j)ᵀ),
///                 M = WᵀW never formed, α = Π R⁻¹ R⁻ᵀ Πᵀ (right-hand side)
///                 (floating only; rationals solve by LU: no square roots).
enum class Factorisation { ldlt, lu, weighted_qr };

/// How the objects of Section 2 are computed.
struct EvalOptions {
  /// The polynomial basis of M, T and α (basis_kind.hpp). The scaled basis
  /// takes the Hankel form of M^(k) and Horner sums for (3.24); the others
  /// (global, Legendre: the audit's) outer products of the basis vectors.
  Basis basis = Basis::scaled;
  Factorisation factorisation = Factorisation::ldlt;
  /// M^(k) and (3.24) by outer products and dot products even in the scaled
  /// basis: the Hankel form's independent check (tests/test_fast_batch.cpp).
  bool outer_products = false;
  /// k ≥ 0: N holds the diffuse (GMLS) operator coefficients of order k,
  /// c_j^(k)(x) = φ_j b_jᵀ M⁻¹ D^k b(x; x), the k-th derivative at x of the
  /// local weighted least-squares fit (right_hand_side.hpp), in place of N_j^ρ;
  /// MLS mode, K = 0, k ≤ m. Unlike the fields above it changes the values.
  int diffuse = -1;
};

/// What an evaluation keeps beside N_j^ρ(k), k = 0..K (always computed).
/// Flags combine with |.
enum UpdateFlags : unsigned {
  update_shapes = 0,
  update_alpha = 1u << 0,        ///< α^(k)
  /// η, the first-order running-error bound in ε (phases.hpp, error_bound);
  /// hardware floats only. The widening of PrecisionPolicy needs it and turns
  /// it on itself.
  update_error_bound = 1u << 1,
  /// M^(k) (Lemma 3.2), T^(k) with its running-error companion, the bound of
  /// the terms of (3.24) and the count of positive windows.
  update_gram = 1u << 2,
  /// A factorisation of M^(0) (GramSolver: M⁻¹, its rcond, the LU's
  /// backward-error scale) for the consumers that need M⁻¹ itself (the
  /// allowances, the conditioning figures); implies update_gram. Point
  /// evaluator only.
  update_inverse = 1u << 3,
  /// What evaluate() returns.
  update_default = update_alpha | update_gram,
};
constexpr UpdateFlags operator|(UpdateFlags a, UpdateFlags b) {
  return static_cast<UpdateFlags>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
}
constexpr bool has(UpdateFlags flags, UpdateFlags wanted) {
  return (static_cast<unsigned>(flags) & static_cast<unsigned>(wanted)) != 0;
}

/// Where the engine trusts its own arithmetic. With Promotion::widen a
/// double or long double point solved by the engine's ldlt is kept where its
/// error bound η ≤ threshold·ε and redone, on the same rounded inputs, in
/// Wider<S> (long double, then float128) elsewhere, with the same absolute
/// allowance; Promotion::none keeps S's arithmetic as it comes (the audit's
/// plain rows, converge-engines' plain row). lu and weighted_qr are never
/// widened, and nothing is in MPFR and rationals.
///
/// threshold = 128: measured over data/scenes and data/scenes/stiff (`enrich
/// audit`, data/reports/audit/table.txt), the plain error stayed below 4η;
/// 128 keeps it below the audit's goal of 1e3·ε, and the benign scenes
/// mostly stay on the plain path.
///
/// A singular M(x) (fewer than m + 1 positive windows, Remark 2.3) raises
/// SingularGram naming the point (Singular::raise) or is reported by the
/// point evaluator's singular() with no values (Singular::report). The batch
/// always reports it per point (BatchOf::singular).
struct PrecisionPolicy {
  enum class Promotion { widen, none };
  enum class Singular { raise, report };
  Promotion promotion = Promotion::widen;
  int threshold = 128;
  Singular singular = Singular::raise;
  /// S's arithmetic as it comes: nothing widened.
  static constexpr PrecisionPolicy plain() { return {Promotion::none}; }
  bool widens() const { return promotion == Promotion::widen; }
};

}  // namespace enrich::core
