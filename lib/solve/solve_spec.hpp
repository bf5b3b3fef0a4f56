// The solve's scene: the shared tables ([mesh], [particles], [enrichment])
// read by parse_scene, plus two tables of its own, validated here:
//
//   [problem]  kappa = κ > 0, c = c ≥ 0, solution = "polynomial" | "sin" | "exp" | "atan-layer",
//              coefficients = [...] (polynomial), wave_number = k (sin(kπx)), rate = λ (exp(λx)),
//              steepness = s, centre = x₀ (atan(s(x − x₀))),
//              left = "dirichlet" | "neumann", right = "dirichlet" | "neumann"
//   [solve]    quadrature = "auto" | points per cell, error_quadrature = points per cell for the errors,
//              enriched = "all" | "none", enriched_intervals = [[lo, hi], ...] (elements inside),
//              levels = L, twin = "mpfr:BITS" | "exact" | "none", twin_max_dofs = n,
//              exact_rank_max_particles = n, spqr_max_dofs = n, compare_fe = true|false,
//              particle_basis = "summed" | "plain",
//              expected_order_l2 = r, expected_order_h1 = r
//
// Why a reader of its own: the solve's tables mean nothing to `enrich run`,
// so they stay out of SceneSpec; parse_scene only learned to skip tables that
// another reader owns and, for local enrichment, to leave the regularity of
// M(x) to the caller (SceneOptions), both backward compatible.
#pragma once

#include "arith/engine_spec.hpp"
#include "scene/scene.hpp"
#include "model/target.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace enrich::solve {

enum class Boundary { dirichlet, neumann };

struct SolveSpec {
  SceneSpec scene;  ///< level 0
  Rational kappa = 1, c = 0;
  model::Target target = model::Target::polynomial("polynomial", {});
  Boundary left = Boundary::dirichlet, right = Boundary::dirichlet;
  /// Gauss points per integration cell: none = "auto", chosen per level
  /// (quadrature_choice.hpp); error_quadrature none = the level's + 4.
  std::optional<int> quadrature, error_quadrature;
  enum class Enriched { all, none, intervals } enriched = Enriched::all;
  std::vector<std::pair<Rational, Rational>> intervals;
  int levels = 1;
  std::optional<EngineSpec> twin;
  long twin_max_dofs = 600, exact_rank_max_particles = 300, spqr_max_dofs = 200'000;
  bool compare_fe = false;
  /// The particle functions as Ñ_k (enriched_space.hpp) where their
  /// vanishing ones are the kernel; false: always N_j.
  bool summed_basis = true;
  std::optional<double> expected_order_l2, expected_order_h1;
};

struct SolveLimits {
  static constexpr int max_quadrature = 64, max_levels = 20;
};

SolveSpec read_solve_scene(const std::string& path);
SolveSpec parse_solve_scene(const std::string& text, const std::string& origin);

/// Level ℓ of the refinement: every element bisected ℓ times, a particle
/// inserted between every two neighbours ℓ times and ρ halved ℓ times, so a
/// uniform particle pattern is densified homothetically (Hypothesis 2.1).
SceneSpec refine(const SceneSpec& scene, int level);

/// Throws BadInput, naming `field` = `levels`, when the last of `levels`
/// refinement levels (0..levels − 1) would exceed the scene limits on
/// elements or particles: checked before any level is computed.

/// Which elements of `scene` are enriched (1) under the spec's choice.
std::vector<char> enriched_elements(const SolveSpec& spec, const SceneSpec& scene);

}  // namespace enrich::solve
