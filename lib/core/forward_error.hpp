// Forward errors in units of ε of an evaluation against its exact twin,
// taken exactly in rationals: what `run`'s checks and the audit report.
#pragma once

#include "arith/scalar.hpp"
#include "model/lagrange.hpp"  // Vector<S>

#include <algorithm>
#include <optional>

namespace enrich {

template <class S>
struct PointEvaluation;  // core/evaluator.hpp: included where particle_error_eps is called

/// Normwise forward error of a computed vector against the reference, in
/// units of ε: max_i |v̂_i − v_i| / (ε max_i |v_i|). Differences are taken
/// exactly, in rationals. Skips an all-zero reference (returns nullopt).
/// With `floor`, relative to the larger of max_i |v_i| and max_i floor_i, where
/// floor is the magnitude of the terms v̂ was summed from (Σ|terms|): a value
/// that cancels to almost 0 (d^k t_r next to an FE node) is measured against
/// what it cancelled from, not against its own tiny size, which would report
/// the conditioning of the cancellation (10¹⁵⁵ ε in MPFR-512) as an error.
template <class S, class VecS, class VecR, class VecF>
std::optional<double> normwise_error_eps(const VecS& computed, const VecR& reference, const VecF& floor) {
  Rational diff(0), scale(0);
  for (Eigen::Index i = 0; i < reference.size(); ++i) {
    const Rational r = reference(i);
    diff = std::max(diff, Rational(abs(Rational(ScalarTraits<S>::to_rational(computed(i)) - r))));
    scale = std::max({scale, Rational(abs(r)), Rational(abs(ScalarTraits<S>::to_rational(floor(i))))});
  }
  if (scale == 0) return std::nullopt;
  return to_double(Rational(diff / (scale * ScalarTraits<S>::to_rational(ScalarTraits<S>::epsilon()))));
}

template <class S, class VecS, class VecR>
std::optional<double> normwise_error_eps(const VecS& computed, const VecR& reference) {
  return normwise_error_eps<S>(computed, reference, Eigen::Matrix<S, Eigen::Dynamic, 1>::Zero(reference.size()));
}

/// Keeps the largest of several optional figures.
inline void keep_max(std::optional<double>& into, std::optional<double> v) {
  if (v && (!into || *v > *into)) into = v;
}

/// Normwise forward error in ε of d^kN_j^ρ/dx^k over the particles of a
/// point. The engine and its twin may disagree on I_x^ρ by a particle at
/// distance ρ (where φ = 0 in exact arithmetic but |x − x_j| rounds either
/// way), so values are aligned by particle index, a missing one counting as 0.
/// (R is Rational; a template parameter so that PointEvaluation may stay incomplete here.)
template <class S, class R>
std::optional<double> particle_error_eps(const PointEvaluation<S>& ev, const PointEvaluation<R>& ref, int k) {
  const int first = std::min(ev.first_particle, ref.first_particle);
  const int last = std::max(ev.first_particle + static_cast<int>(ev.N.rows()),
                            ref.first_particle + static_cast<int>(ref.N.rows()));
  Vector<S> computed = Vector<S>::Zero(last - first);
  Vector<R> reference = Vector<R>::Zero(last - first);
  for (int j = 0; j < ev.N.rows(); ++j) computed(ev.first_particle + j - first) = ev.N(j, k);
  for (int j = 0; j < ref.N.rows(); ++j) reference(ref.first_particle + j - first) = ref.N(j, k);
  return normwise_error_eps<S>(computed, reference);
}

}  // namespace enrich
