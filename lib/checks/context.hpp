// What a check sees: the scene, the problem in the engine's scalar, the
// evaluations at the sample points, and (for a floating engine with a twin)
// the reference evaluations of the same rounded problem in rationals.
#pragma once

#include "../enrichment.hpp"
#include "../scene.hpp"
#include "check_result.hpp"

#include <vector>

namespace enrich {

template <class S>
struct CheckContext {
  const SceneSpec& scene;
  const Problem<S>& problem;
  const std::vector<PointEvaluation<S>>& evaluations;  ///< one per scene.points
  std::string engine;
  /// Reference twin (exact, or the highest MPFR precision) evaluated on the
  /// engine's rounded inputs and converted exactly to rationals; null when
  /// no twin was asked for or this is the reference itself.
  const Problem<Rational>* ref_problem = nullptr;
  const std::vector<PointEvaluation<Rational>>* reference = nullptr;
  std::string reference_engine;

  const std::string& x_text(std::size_t i) const { return scene.points[i].text; }
  S epsilon() const { return ScalarTraits<S>::epsilon(); }
  CheckResult start(const std::string& name) const {
    CheckResult r;
    r.check = name;
    r.engine = engine;
    if (reference) r.details["reference"] = reference_engine;
    return r;
  }
};

/// Normwise forward error in ε of d^kN_j^ρ/dx^k over the particles of a
/// point. The engine and its twin may disagree on I_x^ρ by a particle at
/// distance ρ (where φ = 0 in exact arithmetic but |x − x_j| rounds either
/// way), so values are aligned by particle index, a missing one counting as 0.
template <class S>
std::optional<double> particle_error_eps(const PointEvaluation<S>& ev, const PointEvaluation<Rational>& ref, int k) {
  const int first = std::min(ev.first_particle, ref.first_particle);
  const int last = std::max(ev.first_particle + static_cast<int>(ev.N.rows()),
                            ref.first_particle + static_cast<int>(ref.N.rows()));
  Vector<S> computed = Vector<S>::Zero(last - first);
  Vector<Rational> reference = Vector<Rational>::Zero(last - first);
  for (int j = 0; j < ev.N.rows(); ++j) computed(ev.first_particle + j - first) = ev.N(j, k);
  for (int j = 0; j < ref.N.rows(); ++j) reference(ref.first_particle + j - first) = ref.N(j, k);
  return normwise_error_eps<S>(computed, reference);
}

/// "r=2 k=1" style labels for the worst point.
inline std::string at_rk(int r, int k) { return "r=" + std::to_string(r) + " k=" + std::to_string(k); }

}  // namespace enrich
