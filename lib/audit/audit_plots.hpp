// `--plot DIR`: PNG figures by gnuplot (Debian gnuplot-nox).
//   STEM_kappa.png — κ∞(M(x)) against x, log axis, per basis, FE nodes and
//                    particles marked (singular points drawn on the axis);
//   STEM_error.png — the double N_j^ρ error against κ∞ for the three bases,
//                    plain LU and the engine, with the line κ·ε.
#pragma once

#include "scene_audit.hpp"

#include <string>

namespace enrich::audit {

/// Writes the data, the gnuplot script and the two PNGs into `dir`
/// (created if missing). Throws WriteFailed when gnuplot fails.
void write_plots(const std::string& dir, const SceneAudit& audit);

}  // namespace enrich::audit
