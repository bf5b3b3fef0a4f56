// A convergence sweep: the interpolation error ‖d^k(u − u^h − u^ρ)‖_∞ on the
// dense sample at each refinement level, the Lemma 3.6 / Theorem 3.1
// constants, and the fitted orders against Remark 3.3.
#pragma once

#include "converge/regime.hpp"
#include "converge/settings.hpp"
#include "converge/target.hpp"

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace enrich::converge {

/// A level's error is "at round-off" when it is at most this many times
/// ε · max_x Σ|terms| (CombinedValue::magnitude): the sum of the terms of
/// u^h + u^ρ cannot be computed closer than ε times that, and the N_j^ρ
/// themselves carry the LU's error (κ(M) ε) on top, so such levels measure
/// rounding, not the interpolation error. A heuristic margin, stated in the
/// report; exactly zero in the exact engine.
inline constexpr double roundoff_factor = 1000;

struct TargetErrors {
  std::string target;
  std::vector<double> error;     ///< per k: max over the sample of |d^k(u − u^h − u^ρ)|
  std::vector<bool> exact_zero;  ///< the error is exactly 0 (exact engine)
  std::vector<double> floor;     ///< per k: ε · max_x Σ|terms|
  std::vector<bool> roundoff;    ///< error ≤ roundoff_factor · floor (floating engines)
};

struct LevelResult {
  int level = 0;
  Rational h, rho, spacing;  ///< largest element, dilation, largest particle gap
  bool restriction = true;   ///< Corollary 3.2's h/ρ limit holds
  long elements = 0, particles = 0, points = 0;
  std::vector<TargetErrors> targets;
  std::vector<double> alpha_sup, N_sup;            ///< per k: sup_x ‖α^(k)‖_∞, sup_{x,j} |d^k N_j^ρ|
  std::vector<double> alpha_constant, N_constant;  ///< the same · ρ^{p+1}/h^{p+1−k} (3.20), Theorem 3.1
  double seconds = 0;                              ///< wall time of the level's sampling (NaN: left out)
};

struct Fit {
  std::string target;
  int k = 0;
  std::optional<double> order;  ///< least squares over `levels`
  std::vector<int> levels;      ///< the levels fitted: the last fit_levels not at round-off
  int roundoff_levels = 0;      ///< levels left out: at round-off, or exactly 0
  Prediction prediction;
  std::optional<double> expected;  ///< the scene's stated order, where it applies
};

struct SweepResult {
  std::string scene;
  Settings settings;
  int p = 1, m = 2, K = 0;
  std::string engine;
  std::vector<LevelResult> levels;
  std::vector<Fit> fits;
  /// Parameter the errors are fitted against at each level (h or ρ).
  double parameter(const LevelResult& l) const;
};

/// Runs every level in the settings' engine; progress lines go to `progress`
/// when it is not null. Throws BadInput when a target cannot be evaluated in
/// the engine (exact: polynomials only; muparser expressions: double only).
SweepResult run_sweep(const SceneSpec& base, const Settings& settings, std::ostream* progress);

/// One level of the sweep in scalar S (double, long double, Mpfr at the
/// calling thread's precision, Rational): the errors of every target and the
/// suprema of α^(k) and N_j^ρ(k) over `per_element` points per element, into
/// `out` (level, h, ρ are the caller's), on `threads` threads (the figures
/// do not depend on it). The library call `enrich converge` makes per level;
/// enrich-bench times it as the command path.
template <class S>
void measure_level(const SceneSpec& spec, const std::vector<Target>& targets, int per_element, LevelResult& out,
                   int threads = 1);

}  // namespace enrich::converge
