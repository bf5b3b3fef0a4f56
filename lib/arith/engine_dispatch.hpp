// Runs a generic body with the scalar an EngineSpec names, under the MPFR
// precision it asks for: the one place where run-time engine names become
// compile-time scalar types.
#pragma once

#include "arith/engine_spec.hpp"
#include "arith/scalar.hpp"

namespace enrich {

template <class S>
struct ScalarTag {
  using type = S;
};

/// Calls body(ScalarTag<S>{}) with S the engine's scalar.
template <class Body>
decltype(auto) with_engine(const EngineSpec& engine, Body&& body) {
  switch (engine.kind) {
    case EngineSpec::Kind::double_: return body(ScalarTag<double>{});
    case EngineSpec::Kind::long_double: return body(ScalarTag<long double>{});
    case EngineSpec::Kind::exact: return body(ScalarTag<Rational>{});
    case EngineSpec::Kind::mpfr: {
      MpfrPrecisionScope scope(engine.bits);
      return body(ScalarTag<Mpfr>{});
    }
  }
  return body(ScalarTag<double>{});
}

}  // namespace enrich
