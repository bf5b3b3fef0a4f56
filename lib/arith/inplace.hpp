// In-place arithmetic: r = a·b, acc += a·b, … written into existing values,
// so code that keeps its work space across points (the batch kernels of
// core/, lagrange_into, right_hand_side.hpp, the converge sweep) allocates
// nothing per operation, whatever the scalar.
//
//   * double, long double, float128: the operators (the compiler sees plain
//     arithmetic);
//   * Mpfr: mpfr_* on the operands' own mpfr_t, rounding to nearest; the
//     result keeps the precision it was created with (the kernel creates its
//     work space inside the caller's MpfrPrecisionScope). mul_add is
//     mpfr_fma, one rounding for a·b + c instead of two: the batch's round-off
//     is then no larger than evaluate()'s, never different in kind;
//   * Rational: mpq_* (exact; the canonical form is kept by every call),
//     with one scratch value for the product of mul_add / mul_sub.
//
// Boost's number<…, et_off> operators would allocate a temporary for every
// a·b (the baseline of verify/bench does exactly that).
#pragma once

#include "arith/numeric_types.hpp"

#include <gmp.h>
#include <mpfr.h>

namespace enrich {

/// r = |a| as a copy and, where a < 0, a negation (exact in every scalar;
/// a −0 stays −0, as the comparison leaves it).
template <class Op, class S>
void assign_abs(S& r, const S& a) {
  r = a;
  if (r < 0) Op::neg(r);
}

template <class S>
struct InPlace {
  static void mul(S& r, const S& a, const S& b) { r = a * b; }
  static void add(S& r, const S& a, const S& b) { r = a + b; }
  static void sub(S& r, const S& a, const S& b) { r = a - b; }
  static void div(S& r, const S& a, const S& b) { r = a / b; }
  static void neg(S& r) { r = -r; }
  static void abs(S& r, const S& a) { assign_abs<InPlace>(r, a); }  ///< r = |a|
  void mul_add(S& acc, const S& a, const S& b) { acc += a * b; }  ///< acc + a·b
  void mul_sub(S& acc, const S& a, const S& b) { acc -= a * b; }  ///< acc − a·b
  void mul_add_to(S& r, const S& a, const S& b, const S& c) { r = a * b + c; }  ///< r = a·b + c
};

template <>
struct InPlace<Mpfr> {
  static mpfr_ptr p(Mpfr& v) { return v.backend().data(); }
  static mpfr_srcptr p(const Mpfr& v) { return v.backend().data(); }
  static void mul(Mpfr& r, const Mpfr& a, const Mpfr& b) { mpfr_mul(p(r), p(a), p(b), MPFR_RNDN); }
  static void add(Mpfr& r, const Mpfr& a, const Mpfr& b) { mpfr_add(p(r), p(a), p(b), MPFR_RNDN); }
  static void sub(Mpfr& r, const Mpfr& a, const Mpfr& b) { mpfr_sub(p(r), p(a), p(b), MPFR_RNDN); }
  static void div(Mpfr& r, const Mpfr& a, const Mpfr& b) { mpfr_div(p(r), p(a), p(b), MPFR_RNDN); }
  static void neg(Mpfr& r) { mpfr_neg(p(r), p(r), MPFR_RNDN); }
  static void abs(Mpfr& r, const Mpfr& a) { assign_abs<InPlace>(r, a); }
  void mul_add(Mpfr& acc, const Mpfr& a, const Mpfr& b) { mpfr_fma(p(acc), p(a), p(b), p(acc), MPFR_RNDN); }
  void mul_add_to(Mpfr& r, const Mpfr& a, const Mpfr& b, const Mpfr& c) {
    mpfr_fma(p(r), p(a), p(b), p(c), MPFR_RNDN);
  }
  void mul_sub(Mpfr& acc, const Mpfr& a, const Mpfr& b) {
    // −(a·b − acc), one rounding (negation is exact).
    mpfr_fms(p(acc), p(a), p(b), p(acc), MPFR_RNDN);
    mpfr_neg(p(acc), p(acc), MPFR_RNDN);
  }
};

template <>
struct InPlace<Rational> {
  static mpq_ptr p(Rational& v) { return v.backend().data(); }
  static mpq_srcptr p(const Rational& v) { return v.backend().data(); }
  static void mul(Rational& r, const Rational& a, const Rational& b) { mpq_mul(p(r), p(a), p(b)); }
  static void add(Rational& r, const Rational& a, const Rational& b) { mpq_add(p(r), p(a), p(b)); }
  static void sub(Rational& r, const Rational& a, const Rational& b) { mpq_sub(p(r), p(a), p(b)); }
  static void div(Rational& r, const Rational& a, const Rational& b) { mpq_div(p(r), p(a), p(b)); }
  static void neg(Rational& r) { mpq_neg(p(r), p(r)); }
  static void abs(Rational& r, const Rational& a) { assign_abs<InPlace>(r, a); }
  void mul_add(Rational& acc, const Rational& a, const Rational& b) {
    mpq_mul(p(scratch), p(a), p(b));
    mpq_add(p(acc), p(acc), p(scratch));
  }
  void mul_add_to(Rational& r, const Rational& a, const Rational& b, const Rational& c) {
    mpq_mul(p(scratch), p(a), p(b));
    mpq_add(p(r), p(scratch), p(c));
  }
  void mul_sub(Rational& acc, const Rational& a, const Rational& b) {
    mpq_mul(p(scratch), p(a), p(b));
    mpq_sub(p(acc), p(acc), p(scratch));
  }
  Rational scratch;
};

}  // namespace enrich
