// `enrich plot SCENE --out DIR [--per-element N] [--derivatives K]`: the FE
// and particle basis functions of a scene and their derivatives, as PNGs; a
// 2D point cloud ([cloud]) draws one N_j and the condition of M(x) over it.
#include "arith/errors.hpp"
#include "commands.hpp"
#include "eval/cloud_plot.hpp"
#include "eval/shape_plot.hpp"

#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_plot(CLI::App& app) {
  struct Options {
    std::string scene, out;
    int per_element = 64, K = -1, per_axis = 121, particle = -1, threads = 1;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("plot", "draw N_i^h and N_j^rho with their derivatives over the scene (PNG, gnuplot)");
  sub->add_option("scene", opt->scene, "scene file (TOML)")->required();
  sub->add_option("--out", opt->out, "directory for <scene>_shapes_k<k>.png and the script")->required();
  sub->add_option("--per-element", opt->per_element, "points per element (default 64)");
  sub->add_option("--derivatives", opt->K, "highest derivative order drawn (default: the scene's)");
  sub->add_option("--per-axis", opt->per_axis, "a 2D point cloud: grid points on each side (default 121)");
  sub->add_option("--particle", opt->particle, "a 2D point cloud: the particle whose N_j is drawn (default: nearest the centre)");
  sub->add_option("--threads", opt->threads, "a 2D point cloud: threads for the grid (default 1; the figures do not depend on it)");
  return [opt] {
    if (opt->threads < 1 || opt->threads > 256) throw BadInput("--threads", std::to_string(opt->threads), "must be between 1 and 256");
    if (is_cloud_scene(read_scene_text(opt->scene), opt->scene)) {
      for (const auto& png : plot_cloud(read_cloud_scene(opt->scene), {opt->per_axis, opt->particle, opt->threads}, opt->out))
        std::cout << "wrote " << png << "\n";
      return exit_ok;
    }
    const SceneSpec scene = read_scene(opt->scene);
    if (opt->per_element < 1 || opt->per_element > 10000)
      throw BadInput("--per-element", std::to_string(opt->per_element), "must be between 1 and 10000");
    const int K = opt->K < 0 ? scene.K : opt->K;
    check_derivative_order(scene, K, "--derivatives");
    for (const auto& png : plot_shapes(scene, {opt->per_element, K}, opt->out)) std::cout << "wrote " << png << "\n";
    return exit_ok;
  };
}

}  // namespace enrich::cli
