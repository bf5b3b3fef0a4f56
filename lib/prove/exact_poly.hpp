// Exact univariate polynomials with rational coefficients (FLINT's fmpq_poly),
// and the two certified questions `enrich prove` asks of them on a closed
// interval [0, U]:
//   * does p vanish anywhere on it? (exact real-root count: Sturm sequence of
//     the squarefree part after the Möbius map u = U t/(1 + t), t ∈ (0, ∞),
//     plus exact evaluation at both ends); where it does, an exact rational
//     root (a linear factor of p) or a ball of Arb that holds one;
//   * what is sup |p| on it? (the maximum over both ends, exact, and the real
//     roots of p′ inside, isolated by Arb and evaluated in ball arithmetic),
//     as an enclosure [lo, hi] with exact dyadic ends and its argmax.
// Every polynomial here is in a local coordinate u of a piece (prove/chart.hpp),
// so the ends are 0 and an integer U and the sample nodes are the integers
// 1 … n: interpolation is FLINT's fmpq_poly_interpolate_fmpz_vec.
#pragma once

#include "arith/numeric_types.hpp"
#include "model/lagrange.hpp"  // Matrix<S>

#include <flint/fmpq_poly.h>

#include <optional>
#include <string>
#include <vector>

namespace enrich::prove {

/// An fmpq_poly_t with value semantics.
class Poly {
 public:
  Poly();
  ~Poly();
  Poly(const Poly& other);
  Poly& operator=(const Poly& other);

  /// The polynomial of degree < n through (i + 1, values[i]), i = 0..n−1.
  static Poly interpolate(const std::vector<Rational>& values);

  long degree() const;  ///< −1 for the zero polynomial
  bool is_zero() const { return degree() < 0; }
  Rational operator()(const Rational& u) const;
  Poly derivative() const;

  fmpq_poly_struct* get() { return p_; }
  const fmpq_poly_struct* get() const { return p_; }

 private:
  fmpq_poly_t p_;
};

/// A real number known exactly (a rational) or inside [lo, hi] (exact dyadic
/// ends of an Arb ball).
struct Located {
  Rational lo, hi;
  bool exact() const { return lo == hi; }
};

/// The first point of [0, U] where p vanishes, or nullopt when it has no
/// root there (proved). p must not be the zero polynomial.
std::optional<Located> root_in(const Poly& p, const Rational& U);

/// sup_{u ∈ [0, U]} |p(u)| as an enclosure [lo, hi] of relative width at most
/// 2^−bits (lo, hi exact rationals), with where it is attained.
struct Supremum {
  Rational lo, hi;
  Located argmax;
};
Supremum sup_abs(const Poly& p, const Rational& U, int bits = 64);

/// det A, exactly (FLINT's fmpq_mat_det).
Rational determinant(const Matrix<Rational>& A);
/// A⁻¹ of a regular A, exactly (FLINT's fmpq_mat_inv).
Matrix<Rational> inverse(const Matrix<Rational>& A);

/// q as a decimal string with `digits` significant digits, rounded down
/// (`up` false) or up: the printed ends of an enclosure still enclose.
std::string decimal(const Rational& q, int digits, bool up);

}  // namespace enrich::prove
