// `enrich eval SCENE (--x X... | --grid A:B:N) [--engine E] [--derivatives K]`:
// the engine's objects at the given points as JSON on stdout.
#include "arith/errors.hpp"
#include "commands.hpp"
#include "eval/eval_json.hpp"

#include <charconv>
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
      const auto a = g.find(':'), b = a == std::string::npos ? a : g.find(':', a + 1);
      if (b == std::string::npos || g.find(':', b + 1) != std::string::npos)
        throw BadInput("--grid", g, "expected A:B:N (two points of [a, b] and a count)");
      const SamplePoint lo = parse_point(scene, g.substr(0, a), "--grid");
      const SamplePoint hi = parse_point(scene, g.substr(a + 1, b - a - 1), "--grid");
      const std::string count = g.substr(b + 1);
      const long max_points = SceneLimits{}.max_points;
      long n = 0;
      const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
      if (ec != std::errc() || end != count.data() + count.size() || n < 2 || n > max_points)
        throw BadInput("--grid", g, "N = " + count + " must be a whole number, 2 ≤ N ≤ " + std::to_string(max_points));
      if (!(lo.x < hi.x)) throw BadInput("--grid", g, "needs A < B");
      for (long i = 0; i < n; ++i) {
        const Rational xi = lo.x + (hi.x - lo.x) * Rational(i, n - 1);
        points.push_back({xi, rational_string(xi)});
      }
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
