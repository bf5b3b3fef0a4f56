// `--plot DIR`: PNG figures by gnuplot (Debian gnuplot-nox), through the
// runner of gnuplot_runner.hpp (temporaries renamed into place).
//   STEM_kappa.png — κ∞(M(x)) against x, log axis, per basis, FE nodes and
//                    particles marked (singular points drawn on the axis);
//   STEM_error.png — the double N_j^ρ error against κ∞ for the three bases,
//                    plain LU and the engine, with the line κ·ε.
#pragma once

#include "audit/scene_audit.hpp"

#include <string>

namespace enrich::audit {

/// Writes the data, the gnuplot script STEM_plots.gp and the two PNGs into
/// `dir` (created if missing). Throws WriteFailed, quoting gnuplot, when
/// gnuplot fails (no PNG is then left half drawn).
void write_plots(const std::string& dir, const SceneAudit& audit);

}  // namespace enrich::audit
