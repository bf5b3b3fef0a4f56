#include "converge/plot.hpp"

#include "converge/gnuplot.hpp"
#include "output/atomic_write.hpp"

#include <filesystem>

namespace enrich::converge {

void plot_sweep(const SweepResult& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteFailed("cannot create " + dir + ": " + ec.message());
  const std::string stem = std::filesystem::path(r.scene).stem().string() + "-" + regime_name(r.settings.regime);
  const std::string var = fit_variable(r.settings.regime);
  for (int k = 0; k <= r.K; ++k) {
    LogLogPlot plot;
    plot.title = r.scene + ": regime " + regime_name(r.settings.regime) + ", p=" + std::to_string(r.p) +
                 ", m=" + std::to_string(r.m) + ", k=" + std::to_string(k) + ", " + r.engine;
    plot.xlabel = var == "h" ? "h (largest element)" : "rho (dilation)";
    plot.ylabel = "max |d^k(u - u^h - u^rho)| on the sample";
    plot.reverse_x = true;
    bool anchored = false;
    for (std::size_t t = 0; t < r.settings.targets.size(); ++t) {
      Series s{r.settings.targets[t], {}, {}};
      for (const auto& l : r.levels) {
        s.x.push_back(r.parameter(l));
        s.y.push_back(l.targets[t].error[k]);
      }
      // The predicted slope through the last fitted level of the first
      // target with a fit that is not reproduced exactly.
      for (const auto& f : r.fits)
        if (!anchored && f.k == k && f.target == s.title && f.order && !f.levels.empty() &&
            f.target != "poly-m") {
          const auto& l = r.levels[f.levels.back()];
          plot.slopes.push_back({f.prediction.order, r.parameter(l), l.targets[t].error[k]});
          // Regime h: the pre-asymptotic slope m+1−k through level 0 too, to
          // show the transition of Remark 3.3.
          if (r.settings.regime == Regime::h)
            plot.slopes.push_back({double(r.m + 1 - k), r.parameter(r.levels.front()),
                                   r.levels.front().targets[t].error[k]});
          anchored = true;
        }
      plot.series.push_back(std::move(s));
    }
    render_png(plot, (std::filesystem::path(dir) / (stem + "-k" + std::to_string(k) + ".png")).string());
  }
  LogLogPlot c;
  c.title = r.scene + ": Lemma 3.6 / Theorem 3.1 constants, sup * rho^{p+1}/h^{p+1-k}";
  c.xlabel = var == "h" ? "h (largest element)" : "rho (dilation)";
  c.ylabel = "scaled sup";
  c.reverse_x = true;
  for (int k = 0; k <= r.K; ++k) {
    Series a{"C*_" + std::to_string(k) + " (alpha^(" + std::to_string(k) + "))", {}, {}};
    Series n{"C**_" + std::to_string(k) + " (N_j^rho(" + std::to_string(k) + "))", {}, {}};
    for (const auto& l : r.levels) {
      a.x.push_back(r.parameter(l));
      a.y.push_back(l.alpha_constant[k]);
      n.x.push_back(r.parameter(l));
      n.y.push_back(l.N_constant[k]);
    }
    c.series.push_back(std::move(a));
    c.series.push_back(std::move(n));
  }
  render_png(c, (std::filesystem::path(dir) / (stem + "-constants.png")).string());
}

}  // namespace enrich::converge
