#include "converge/fit.hpp"

#include <cmath>

namespace enrich::converge {

std::optional<double> fitted_order(const std::vector<double>& t, const std::vector<double>& e) {
  std::vector<double> X, Y;
  for (std::size_t i = 0; i < t.size() && i < e.size(); ++i)
    if (t[i] > 0 && e[i] > 0 && std::isfinite(e[i])) {
      X.push_back(std::log(t[i]));
      Y.push_back(std::log(e[i]));
    }
  const double n = static_cast<double>(X.size());
  if (X.size() < 2) return std::nullopt;
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < X.size(); ++i) sx += X[i], sy += Y[i];
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    sxx += (X[i] - mx) * (X[i] - mx);
    sxy += (X[i] - mx) * (Y[i] - my);
  }
  if (sxx == 0) return std::nullopt;
  return sxy / sxx;
}

std::optional<double> local_order(double t0, double e0, double t1, double e1) {
  if (!(e0 > 0 && e1 > 0 && t0 > 0 && t1 > 0) || t0 == t1) return std::nullopt;
  return std::log(e0 / e1) / std::log(t0 / t1);
}

}  // namespace enrich::converge
