// `enrich eval SCENE (--x X... | --grid A:B:N) [--engine E] [--derivatives K] [--diffuse D]`:
// the engine's objects at the given points as JSON on stdout. A point-cloud
// scene ([cloud]) takes --x "x,y[,z]" or its own sample points.
#include "arith/errors.hpp"
#include "commands.hpp"
#include "eval/cloud_json.hpp"
#include "eval/eval_json.hpp"

#include <iostream>
#include <memory>

namespace enrich::cli {

namespace {

struct Options {
  std::string scene, engine = "double";
  std::vector<std::string> xs, grids;
  int K = -1, diffuse = -2;
};

/// A point-cloud scene: eval/cloud_json.hpp's request.
ExitCode eval_cloud(const Options& opt) {
  const CloudSpec cloud = read_cloud_scene(opt.scene);
  if (!opt.grids.empty())
    throw BadInput("--grid", opt.grids.front(), "a point cloud takes its grid from sample.grid, or points --x \"x,y\"");
  const std::string out = evaluate_cloud_request(cloud, opt.xs, opt.engine, opt.K, opt.diffuse).dump(2);
  std::cout << out << "\n";
  return exit_ok;
}

}  // namespace

Action add_eval(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("eval", "print N_i^h, M, T, alpha, N_j^rho and S_{r,k} at points, as JSON");
  sub->add_option("scene", opt->scene, "scene file (TOML)")->required();
  sub->add_option("--x", opt->xs, "a point in [a, b], exact: 1/3, 0.1, 2.5e-3 (a cloud: \"x,y[,z]\")");
  sub->add_option("--grid", opt->grids, "A:B:N, N ≥ 2 equispaced points A + i(B − A)/(N − 1), exact");
  sub->add_option("--engine", opt->engine, "double (default), long-double, exact, mpfr:BITS");
  sub->add_option("--derivatives", opt->K, "highest derivative order K (default: the scene's)");
  sub->add_option("--diffuse", opt->diffuse,
                  "highest order D ≤ m of the diffuse (GMLS) operator coefficients, MLS mode "
                  "(default: the scene's sample.diffuse; -1: none)");
  return [opt] {
    if (is_cloud_scene(read_scene_text(opt->scene), opt->scene)) return eval_cloud(*opt);
    if (opt->xs.empty() && opt->grids.empty())
      throw BadInput("--x", "(none)", "give the points with --x X (repeatable) or --grid A:B:N");
    const SceneSpec scene = read_scene(opt->scene);
    const auto engine = EngineSpec::parse_or_throw("--engine", opt->engine);
    check_engine_allowed(scene, engine);
    const int K = opt->K < 0 ? scene.K : opt->K;
    check_derivative_order(scene, K, "--derivatives");
    const int diffuse = opt->diffuse == -2 ? scene.diffuse : opt->diffuse;
    if (opt->diffuse != -2 && opt->diffuse >= 0 && scene.mode != Mode::mls)
      throw BadInput("--diffuse", std::to_string(opt->diffuse),
                     "diffuse operator coefficients are those of plain MLS (enrichment.mode = \"mls\")");
    if (diffuse < -1 || diffuse > scene.m)
      throw BadInput("--diffuse", std::to_string(diffuse), "outside -1..m = " + std::to_string(scene.m));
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
    const std::string out = evaluate_to_json(scene, points, engine, K, diffuse).dump(2);
    std::cout << out << "\n";
    return exit_ok;
  };
}

}  // namespace enrich::cli
