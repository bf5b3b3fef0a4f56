// `enrich eval SCENE (--x X... | --grid A:B:N) [--engine E] [--derivatives K]`:
// the engine's objects at the given points as JSON on stdout.
#include "arith/errors.hpp"
#include "commands.hpp"
#include "eval/eval_json.hpp"

#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_eval(CLI::App& app) {
  struct Options {
    std::string scene, engine = "double";
    std::vector<std::string> xs, grids;
    int K = -1;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("eval", "print N_i^h, M, T, alpha, N_j^rho and S_{r,k} at points, as JSON");
  sub->add_option("scene", opt->scene, "scene file (TOML)")->required();
  sub->add_option("--x", opt->xs, "a point in [a, b], exact: 1/3, 0.1, 2.5e-3");
  sub->add_option("--grid", opt->grids, "A:B:N, N ≥ 2 equispaced points A + i(B − A)/(N − 1), exact");
  sub->add_option("--engine", opt->engine, "double (default), long-double, exact, mpfr:BITS");
  sub->add_option("--derivatives", opt->K, "highest derivative order K (default: the scene's)");
  return [opt] {
    if (opt->xs.empty() && opt->grids.empty())
      throw BadInput("--x", "(none)", "give the points with --x X (repeatable) or --grid A:B:N");
    const SceneSpec scene = read_scene(opt->scene);
    const auto engine = EngineSpec::parse_or_throw("--engine", opt->engine);
    check_engine_allowed(scene, engine);
    const int K = opt->K < 0 ? scene.K : opt->K;
    check_derivative_order(scene, K, "--derivatives");
    std::vector<SamplePoint> points;
    for (const auto& x : opt->xs) points.push_back(parse_point(scene, x, "--x"));
    for (const auto& g : opt->grids) {
      const auto grid = parse_grid(scene, g, "--grid");
      points.insert(points.end(), grid.begin(), grid.end());
    }
    if (points.size() > static_cast<std::size_t>(SceneLimits{}.max_points))
      throw BadInput("--x/--grid", std::to_string(points.size()) + " points",
                     "more than the limit of " + std::to_string(SceneLimits{}.max_points));
    // Everything is computed before anything is printed.
    const std::string out = evaluate_to_json(scene, points, engine, K).dump(2);
    std::cout << out << "\n";
    return exit_ok;
  };
}

}  // namespace enrich::cli
