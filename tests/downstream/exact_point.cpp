// A downstream program built against an installed enrich (find_package(enrich),
// enrich::enrich): one exact evaluation. It reads a scene from TOML text,
// evaluates every object of Section 2 at x = 1/3 in exact rationals and
// prints N_j^ρ(x); then it checks the partition of unity of the enriched
// basis, Σ_i N_i^h(x) + Σ_j N_j^ρ(x) = 1 ((2.5) for the constant), exactly:
// exit 0 only when the sum is 1 as a rational.
#include <enrich/core/evaluator.hpp>
#include <enrich/scene/scene.hpp>

#include <iostream>

int main() {
  using enrich::Rational;
  const std::string text = R"(
[mesh]
domain = [0, 1]
elements = 4
order = 1
[particles]
spacing = "1/8"
dilation = "3/8"
window = "cubic-spline"
[enrichment]
consistency = 2
)";
  try {
    const enrich::SceneSpec scene = enrich::parse_scene(text, "downstream scene");
    const enrich::Problem<Rational> problem = enrich::instantiate<Rational>(scene);
    const Rational x(1, 3);
    const enrich::PointEvaluation<Rational> ev = enrich::evaluate(problem, x, 0, "1/3");
    Rational sum = 0;
    for (Eigen::Index l = 0; l < ev.fe.d.rows(); ++l) sum += ev.fe.d(l, 0);
    for (Eigen::Index j = 0; j < ev.N.rows(); ++j) {
      std::cout << "N_" << ev.first_particle + j << "(1/3) = " << ev.N(j, 0) << "\n";
      sum += ev.N(j, 0);
    }
    std::cout << "sum of the enriched basis at 1/3: " << sum << "\n";
    return sum == 1 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "exact_point: " << e.what() << "\n";
    return 3;
  }
}
