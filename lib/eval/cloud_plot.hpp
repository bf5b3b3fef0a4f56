// `enrich plot` on a 2D point cloud: one particle's N_j over the cloud's box,
// and the condition of M(x) there (log₁₀ κ∞(M) = ‖M‖∞‖M⁻¹‖∞ computed in
// double from the LU's inverse; `audit` gives κ∞ exactly at chosen points), as heat maps
// with the particles drawn; points where M(x) is singular are left blank.
#pragma once

#include "scene/cloud_scene.hpp"

#include <string>
#include <vector>

namespace enrich {

struct CloudPlotOptions {
  int per_axis = 121;  ///< grid points on each side of the particles' bounding box
  int particle = -1;   ///< the particle drawn; −1: the one nearest the box's centre
  int threads = 1;     ///< threads for the grid (the figures do not depend on it)
};

/// Draws DIR/<scene>_shape.png and DIR/<scene>_kappa.png (double engine),
/// with the script DIR/<scene>_cloud.gp and its data. Returns the PNG paths.
/// Throws BadInput for a cloud that is not 2D or a particle out of range,
/// WriteFailed when gnuplot fails (no PNG is left half-drawn).
std::vector<std::string> plot_cloud(const CloudSpec& cloud, const CloudPlotOptions& options, const std::string& dir);

}  // namespace enrich
