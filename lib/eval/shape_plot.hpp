// `enrich plot`: the basis functions of a scene drawn over its domain — the FE
// functions N_i^h (2.2) and the particle functions N_j^ρ (2.4) with their
// derivatives (3.24) — one PNG per derivative order (gnuplot).
#pragma once

#include "scene/scene.hpp"

#include <string>
#include <vector>

namespace enrich {

struct ShapePlotOptions {
  int per_element = 64;  ///< points per element (x_e + i h/N), plus b
  int K = 0;             ///< highest derivative order drawn
};

/// Evaluates N_i^h and N_j^ρ with derivatives 0..K in double on the grid and
/// draws DIR/<scene>_shapes_k<k>.png for k = 0..K (FE functions above, particle
/// functions below), with the script DIR/<scene>_shapes.gp and the data in it.
/// Returns the PNG paths. Throws BadInput when the scene has more functions
/// than a figure can show apart (max_plotted_functions), WriteFailed when
/// gnuplot fails (no PNG is left half-drawn).
std::vector<std::string> plot_shapes(const SceneSpec& scene, const ShapePlotOptions& options, const std::string& dir);

inline constexpr int max_plotted_functions = 400;

}  // namespace enrich
