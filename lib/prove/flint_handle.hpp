// RAII holders for the FLINT and Arb values of lib/prove/: each is its C
// type's one-element array, initialised and cleared with the library's own
// functions, not copyable.
#pragma once

#include "arith/numeric_types.hpp"

#include <arb.h>
#include <arb_poly.h>
#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>
#include <flint/fmpz_poly.h>
#include <flint/fmpz_poly_factor.h>

namespace enrich::prove {

template <class T, void (*Init)(T*), void (*Clear)(T*)>
struct Handle {
  T v[1];
  Handle() { Init(v); }
  ~Handle() { Clear(v); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

using Fmpz = Handle<fmpz, fmpz_init, fmpz_clear>;
using ZPoly = Handle<fmpz_poly_struct, fmpz_poly_init, fmpz_poly_clear>;
using QPoly = Handle<fmpq_poly_struct, fmpq_poly_init, fmpq_poly_clear>;
using Factors = Handle<fmpz_poly_factor_struct, fmpz_poly_factor_init, fmpz_poly_factor_clear>;
using Ball = Handle<arb_struct, arb_init, arb_clear>;
using ArbPoly = Handle<arb_poly_struct, arb_poly_init, arb_poly_clear>;
using Arf = Handle<arf_struct, arf_init, arf_clear>;

/// A rational number, convertible exactly from and to Rational (GMP's mpq).
/// Written out, not derived from Handle: fmpq_init is a static inline
/// function, and a named class in a header may not have a base that
/// depends on one (-Wsubobject-linkage).
struct Fmpq {
  fmpq_t v;
  Fmpq() { fmpq_init(v); }
  explicit Fmpq(const Rational& q) : Fmpq() { fmpq_set_mpq(v, q.backend().data()); }
  ~Fmpq() { fmpq_clear(v); }
  Fmpq(const Fmpq&) = delete;
  Fmpq& operator=(const Fmpq&) = delete;
  Rational rational() const {
    Rational q;
    fmpq_get_mpq(q.backend().data(), v);
    return q;
  }
};

}  // namespace enrich::prove
