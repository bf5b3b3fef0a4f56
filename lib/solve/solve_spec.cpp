#include "solve/solve_spec.hpp"

#include "scene/gram_regularity.hpp"
#include "scene/refinement.hpp"
#include "scene/scene_toml.hpp"
#include "scene/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace enrich::solve {

namespace {

// The elements [first, last) that lie inside [lo, hi].
std::pair<std::size_t, std::size_t> elements_inside(const std::vector<Rational>& vertices, const Rational& lo,
                                                    const Rational& hi) {
  const auto first = std::lower_bound(vertices.begin(), vertices.end(), lo);
  auto last = first;
  while (last + 1 < vertices.end() && *(last + 1) <= hi) ++last;
  return {static_cast<std::size_t>(first - vertices.begin()), static_cast<std::size_t>(last - vertices.begin())};
}

Boundary boundary(const TomlReader& in, const std::string& key) {
  const auto v = in.string("problem", key);
  if (!v || *v == "dirichlet") return Boundary::dirichlet;
  if (*v == "neumann") return Boundary::neumann;
  in.fail("problem." + key, "\"" + *v + "\"", "must be \"dirichlet\" or \"neumann\"");
}

}  // namespace

namespace {

void read_problem(const TomlReader& in, SolveSpec& s) {
  // [problem]
  if (auto k = in.number("problem", "kappa")) s.kappa = *k;
  if (!(s.kappa > 0)) in.fail("problem.kappa", rational_string(s.kappa), "κ must be > 0");
  if (auto c = in.number("problem", "c")) s.c = *c;
  if (s.c < 0) in.fail("problem.c", rational_string(s.c), "c must be ≥ 0");
  const std::string sol = in.string("problem", "solution").value_or("");
  if (sol != "polynomial" && sol != "sin" && sol != "exp" && sol != "atan-layer")
    in.fail("problem.solution", "\"" + sol + "\"", "must be polynomial, sin, exp or atan-layer");
  std::vector<Rational> coefficients;
  if (const auto* n = in.find("problem", "coefficients")) {
    if (sol != "polynomial") in.fail("problem.coefficients", in.literal(*n), "only for solution = \"polynomial\"");
    const auto* arr = n->as_array();
    if (!arr || arr->empty()) in.fail("problem.coefficients", in.literal(*n), "must be a non-empty array of numbers");
    for (std::size_t i = 0; i < arr->size(); ++i)
      coefficients.push_back(in.number((*arr)[i], "problem.coefficients[" + std::to_string(i) + "]"));
  } else if (sol == "polynomial") {
    in.fail("problem.coefficients", "(missing)", "a polynomial solution needs its coefficients c_0, c_1, ...");
  }
  // Each parameter belongs to one solution: given with another it would be
  // ignored, so it is refused.
  auto parameter = [&](const char* key, const char* owner, Rational fallback) -> Rational {
    const auto* node = in.find("problem", key);
    if (!node) return fallback;
    if (sol != owner)
      in.fail(std::string("problem.") + key, in.literal(*node),
              std::string("only for solution = \"") + owner + "\" (solution is \"" + sol + "\")");
    return *in.number("problem", key);
  };
  const Rational wave_number = parameter("wave_number", "sin", 1), rate = parameter("rate", "exp", 1),
                 steepness = parameter("steepness", "atan-layer", 50),
                 centre = parameter("centre", "atan-layer", Rational(1, 2));
  if (sol == "polynomial") s.target = model::Target::polynomial(sol, std::move(coefficients));
  else if (sol == "sin") s.target = model::Target::sine(sol, wave_number);
  else if (sol == "exp") s.target = model::Target::exponential(sol, rate);
  else s.target = model::Target::atan_layer(sol, steepness, centre);
  s.left = boundary(in, "left");
  s.right = boundary(in, "right");
  if (s.left == Boundary::neumann && s.right == Boundary::neumann && s.c == 0)
    in.fail("problem", "(neumann at both ends, c = 0)",
            "u is then fixed only up to a constant: make one end Dirichlet or c > 0");
}

// solve.enriched_intervals: disjoint, inside [a, b], each holding a whole element.
void read_intervals(const TomlReader& in, SolveSpec& s) {
  const auto* arr = in.find("solve", "enriched_intervals")->as_array();
  if (!arr || arr->empty())
    in.fail("solve.enriched_intervals", in.literal(*in.find("solve", "enriched_intervals")), "must be [[lo, hi], ...]");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string f = "solve.enriched_intervals[" + std::to_string(i) + "]";
    const auto* pair = (*arr)[i].as_array();
    if (!pair || pair->size() != 2) in.fail(f, in.literal((*arr)[i]), "must be [lo, hi]");
    Rational lo = in.number((*pair)[0], f + "[0]"), hi = in.number((*pair)[1], f + "[1]");
    const std::string value = "[" + rational_string(lo) + ", " + rational_string(hi) + "]";
    if (!(lo < hi)) in.fail(f, value, "needs lo < hi");
    const Rational a = s.scene.vertices.front(), b = s.scene.vertices.back();
    if (lo < a || hi > b)
      in.fail(f, value, "lies outside the domain [" + rational_string(a) + ", " + rational_string(b) + "]");
    for (std::size_t j = 0; j < s.intervals.size(); ++j)
      if (lo < s.intervals[j].second && s.intervals[j].first < hi)
        in.fail(f, value, "overlaps solve.enriched_intervals[" + std::to_string(j) + "]");
    s.intervals.emplace_back(lo, hi);
    // An element is enriched when it lies inside an interval: one that
    // holds no whole element would enrich nothing.
    const auto [first, last] = elements_inside(s.scene.vertices, lo, hi);
    if (first == last)
      in.fail(f, value, "holds no whole element (an element is enriched when it lies inside the interval)");
  }
}

void read_solve_table(const TomlReader& in, SolveSpec& s) {
  // [solve]
  if (const auto* q = in.find("solve", "quadrature"); q && q->is_string()) {
    if (in.string(*q, "solve.quadrature") != "auto")
      in.fail("solve.quadrature", in.literal(*q), "must be \"auto\" or a number of Gauss points per cell");
  } else if (auto n = in.integer("solve", "quadrature", 1, SolveLimits::max_quadrature - 2)) {
    s.quadrature = static_cast<int>(*n);  // ≤ max − 2: its estimate compares with n + 2 points
  }
  if (auto n = in.integer("solve", "error_quadrature", 1, SolveLimits::max_quadrature))
    s.error_quadrature = static_cast<int>(*n);
  s.levels = static_cast<int>(in.integer("solve", "levels", 1, SolveLimits::max_levels).value_or(1));
  check_refinement_limits(s.scene, s.levels, "solve.levels");
  const bool has_intervals = in.find("solve", "enriched_intervals") != nullptr;
  const std::string enriched = in.string("solve", "enriched").value_or(has_intervals ? "intervals" : "all");
  if (enriched == "all") s.enriched = SolveSpec::Enriched::all;
  else if (enriched == "none") s.enriched = SolveSpec::Enriched::none;
  else if (enriched == "intervals") s.enriched = SolveSpec::Enriched::intervals;
  else in.fail("solve.enriched", "\"" + enriched + "\"", "must be \"all\", \"none\" or \"intervals\"");
  if ((s.enriched == SolveSpec::Enriched::intervals) != has_intervals)
    in.fail("solve.enriched_intervals", has_intervals ? "(given)" : "(missing)",
            "give enriched_intervals exactly when enriched = \"intervals\"");
  if (has_intervals) read_intervals(in, s);
  if (auto t = in.string("solve", "twin"); t && *t != "none") {
    auto e = EngineSpec::parse(*t);
    if (!e) in.fail("solve.twin", "\"" + *t + "\"", EngineSpec::refusal(*t) + " (or none)");
    s.twin = *e;
  }
  s.twin_max_dofs = in.integer("solve", "twin_max_dofs", 0, 10'000'000).value_or(s.twin_max_dofs);
  if (auto b = in.string("solve", "particle_basis")) {
    if (*b != "summed" && *b != "plain") in.fail("solve.particle_basis", "\"" + *b + "\"", "must be \"summed\" or \"plain\"");
    s.summed_basis = *b == "summed";
  }
  s.exact_rank_max_particles =
      in.integer("solve", "exact_rank_max_particles", 0, 100'000).value_or(s.exact_rank_max_particles);
  s.spqr_max_dofs = in.integer("solve", "spqr_max_dofs", 0, 100'000'000).value_or(s.spqr_max_dofs);
  s.compare_fe = in.boolean("solve", "compare_fe").value_or(false);
  if (auto r = in.number("solve", "expected_order_l2")) s.expected_order_l2 = to_double(*r);
  if (auto r = in.number("solve", "expected_order_h1")) s.expected_order_h1 = to_double(*r);
}

}  // namespace

SolveSpec parse_solve_scene(const std::string& text, const std::string& origin) {
  SolveSpec s;
  const toml::table root = parse_toml(text, origin);
  const TomlReader in(root, text, origin);
  s.scene = parse_scene(in, SceneOptions{.foreign_tables = {"problem", "solve"}, .gram_everywhere = false, .limits = {}});
  require_enriched(s.scene, "solve");
  require_one_dilation(s.scene, "solve");
  in.allow_table("problem", {"kappa", "c", "solution", "coefficients", "wave_number", "rate", "steepness",
                       "centre", "left", "right"});
  in.allow_table("solve", {"quadrature", "error_quadrature", "enriched", "enriched_intervals", "levels", "twin",
                     "twin_max_dofs", "exact_rank_max_particles", "spqr_max_dofs", "compare_fe", "particle_basis",
                     "expected_order_l2", "expected_order_h1"});
  if (!root.get("problem")) in.fail("problem", "(missing)", "a solve scene needs a [problem] table");

  read_problem(in, s);
  read_solve_table(in, s);

  // The H¹ Galerkin method needs N_j^ρ′: φ ∈ C¹ and k = 1 ≤ p.
  check_derivative_order(s.scene, 1, origin + ": particles.window (the solve needs first derivatives)");
  if (s.twin) check_engine_allowed(s.scene, *s.twin);
  if (s.twin && s.twin->exact() && !s.target.is_rational())
    in.fail("solve.twin", "\"exact\"", "the exact engine needs a polynomial solution (" + s.target.name() + " is not rational)");
  require_regular_gram_on(s.scene, enriched_elements(s, s.scene), origin);
  return s;
}

SolveSpec read_solve_scene(const std::string& path) {
  return parse_solve_scene(read_scene_text(path), path);
}

SceneSpec refine(const SceneSpec& scene, int level) {
  check_refinement_limits(scene, level + 1, "level");
  return subdivide(scene, 1L << level, 1L << level);
}

std::vector<char> enriched_elements(const SolveSpec& spec, const SceneSpec& scene) {
  const std::size_t N = scene.vertices.size() - 1;
  std::vector<char> out(N, spec.enriched == SolveSpec::Enriched::all ? 1 : 0);
  if (spec.enriched != SolveSpec::Enriched::intervals) return out;
  for (const auto& [lo, hi] : spec.intervals) {
    const auto [first, last] = elements_inside(scene.vertices, lo, hi);
    std::fill(out.begin() + static_cast<long>(first), out.begin() + static_cast<long>(last), 1);
  }
  return out;
}

}  // namespace enrich::solve
