// What a check sees: the scene, the problem in the engine's scalar, the
// evaluations at the sample points, and (for a floating engine with a twin)
// the reference evaluations of the same rounded problem in rationals.
#pragma once

#include "checks/check_result.hpp"
#include "core/evaluator.hpp"
#include "scene/scene.hpp"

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
  /// The twin's diffuse operator coefficients (sample.diffuse ≥ 0), per
  /// point the orders 0..D, in the same way; null without a twin.
  const std::vector<std::vector<PointEvaluation<Rational>>>* diffuse_reference = nullptr;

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

/// "r=2 k=1" style labels for the worst point.
inline std::string at_rk(int r, int k) { return "r=" + std::to_string(r) + " k=" + std::to_string(k); }

}  // namespace enrich
