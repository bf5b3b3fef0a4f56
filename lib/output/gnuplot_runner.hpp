// gnuplot (Debian gnuplot-nox), the one way `enrich` draws its PNGs (audit,
// solve, convergence studies): each figure is rendered into a temporary
// beside its PNG and renamed into place only when gnuplot has succeeded, so
// no half-drawn plot is ever left; gnuplot's own output goes into the error
// when it fails, and into no log file.
#pragma once

#include <string>
#include <vector>

namespace enrich {

struct GnuplotFigure {
  std::string png;       ///< the file it is drawn into
  std::string commands;  ///< what draws it, after its `set output`
};

struct GnuplotScript {
  std::string path;   ///< where the script is kept (beside the figures)
  std::string setup;  ///< commands before the first figure: terminal, data blocks
  std::vector<GnuplotFigure> figures;
};

/// Writes the script (atomically) and runs gnuplot on it. Figure i is drawn
/// into the gnuplot variable output_i, whose default in the script is the
/// PNG's path, so `gnuplot SCRIPT` by hand draws the PNGs themselves; here it
/// is set (-e) to a temporary that is renamed into place once gnuplot has
/// succeeded. Throws WriteFailed, naming the script and quoting gnuplot's
/// output, when gnuplot is missing, fails, or draws nothing into a figure:
/// then no PNG has changed and no temporary is left.
void run_gnuplot(const GnuplotScript& script);

/// A gnuplot string literal: in single quotes, a quote doubled.
std::string gnuplot_quoted(const std::string& s);

/// A number for a gnuplot data block or expression: 10 significant digits.
std::string gnuplot_number(double v);

}  // namespace enrich
