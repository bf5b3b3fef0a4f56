// `enrich eval SCENE --x X [--x X...] [--engine E] [--derivatives K]`: the
// engine's objects at the given points as JSON on stdout.
#include "commands.hpp"
#include "errors.hpp"
#include "eval_json.hpp"

#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_eval(CLI::App& app) {
  struct Options {
    std::string scene, engine = "double";
    std::vector<std::string> xs;
    int K = -1;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("eval", "print N_i^h, M, T, alpha, N_j^rho and S_{r,k} at points, as JSON");
  sub->add_option("scene", opt->scene, "scene file (TOML)")->required();
  sub->add_option("--x", opt->xs, "a point in [a, b], exact: 1/3, 0.1, 2.5e-3")->required();
  sub->add_option("--engine", opt->engine, "double (default), long-double, exact, mpfr:BITS");
  sub->add_option("--derivatives", opt->K, "highest derivative order K (default: the scene's)");
  return [opt] {
    const SceneSpec scene = read_scene(opt->scene);
    const auto engine = EngineSpec::parse(opt->engine);
    if (!engine) throw BadInput("--engine", opt->engine, "unknown engine (double, long-double, exact, mpfr:BITS)");
    check_engine_allowed(scene, *engine);
    const int K = opt->K < 0 ? scene.K : opt->K;
    check_derivative_order(scene, K, "--derivatives");
    std::vector<SamplePoint> points;
    for (const auto& x : opt->xs) points.push_back(parse_point(scene, x, "--x"));
    // Everything is computed before anything is printed.
    const std::string out = evaluate_to_json(scene, points, *engine, K).dump(2);
    std::cout << out << "\n";
    return exit_ok;
  };
}

}  // namespace enrich::cli
