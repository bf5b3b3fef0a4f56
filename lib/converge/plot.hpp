// PNG plots of a convergence sweep (gnuplot.hpp): for each k the error
// against h (or ρ) for every target with the predicted reference slope, and
// the Lemma 3.6 / Theorem 3.1 constants across levels.
#pragma once

#include "converge/sweep.hpp"

#include <string>

namespace enrich::converge {

/// Writes DIR/<scene stem>-k<k>.png for k = 0..K and DIR/<stem>-constants.png.
void plot_sweep(const SweepResult& r, const std::string& dir);

}  // namespace enrich::converge
