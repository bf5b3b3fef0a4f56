#include "converge/sweep_report.hpp"

#include "converge/fit.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace enrich::converge {

namespace {

std::string num(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return buf;
}
std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::optional<double> local(const SweepResult& r, int level, std::size_t t, int k) {
  if (level == 0) return std::nullopt;
  const auto& a = r.levels[level - 1];
  const auto& b = r.levels[level];
  return local_order(r.parameter(a), a.targets[t].error[k], r.parameter(b), b.targets[t].error[k]);
}

std::string error_cell(const TargetErrors& te, int k) {
  if (te.exact_zero[k]) return "0 (exact)";
  return num(te.error[k]) + (te.roundoff[k] ? "*" : "");
}

}  // namespace

bool expectations_met(const SweepResult& r, double tolerance) {
  for (const auto& f : r.fits)
    if (f.expected && (!f.order || std::abs(*f.order - *f.expected) > tolerance)) return false;
  return true;
}

void print_sweep(std::ostream& os, const SweepResult& r) {
  const auto& s = r.settings;
  os << "converge " << r.scene << ": regime " << regime_name(s.regime) << ", p = " << r.p << ", m = " << r.m
     << ", q = " << r.m - r.p << ", engine " << r.engine << ", " << s.levels << " levels, L∞ on "
     << s.per_element << " points per element (+ b), errors fitted against " << fit_variable(s.regime) << "\n";
  os << "level  elements particles       h          rho        h/rho   Cor3.2  points   seconds\n";
  for (const auto& l : r.levels) {
    char line[200];
    char seconds[32] = "       -";  // left out (converge --no-times)
    if (!std::isnan(l.seconds)) std::snprintf(seconds, sizeof seconds, "%8.3f", l.seconds);
    std::snprintf(line, sizeof line, "%5d %9ld %9ld  %s  %s  %8.4f  %-6s %7ld  %s\n", l.level, l.elements,
                  l.particles, num(to_double(l.h)).c_str(), num(to_double(l.rho)).c_str(),
                  to_double(l.h) / to_double(l.rho), l.restriction ? "holds" : "fails", l.points, seconds);
    os << line;
  }
  for (std::size_t t = 0; t < s.targets.size(); ++t) {
    os << "\ntarget " << s.targets[t] << ": ‖d^k(u − u^h − u^ρ)‖∞ (local order)\n level";
    for (int k = 0; k <= r.K; ++k) os << "   k=" << k << "                    ";
    os << "\n";
    for (const auto& l : r.levels) {
      char head[16];
      std::snprintf(head, sizeof head, "%6d", l.level);
      os << head;
      for (int k = 0; k <= r.K; ++k) {
        const auto lo = local(r, l.level, t, k);
        char cell[64];
        std::snprintf(cell, sizeof cell, "   %-12s (%6s)      ", error_cell(l.targets[t], k).c_str(),
                      lo ? fixed(*lo).c_str() : "-");
        os << cell;
      }
      os << "\n";
    }
  }
  os << "\n(* = at round-off: error ≤ " << roundoff_factor
     << "·ε·max Σ|terms|; left out of the fits)\n\nfitted orders (least squares on log-log over the levels shown)\n";
  os << "target       k   fitted  levels      predicted  rule" << "\n";
  for (const auto& f : r.fits) {
    std::string lv;
    for (int l : f.levels) lv += (lv.empty() ? "" : ",") + std::to_string(l);
    char line[400];
    std::snprintf(line, sizeof line, "%-12s %d   %6s  %-10s %s%6.2f     %s", f.target.c_str(), f.k,
                  f.order ? fixed(*f.order).c_str() : "-", lv.empty() ? "(none)" : lv.c_str(),
                  f.prediction.at_least ? ">=" : "  ", f.prediction.order, f.prediction.rule.c_str());
    os << line;
    if (f.expected)
      os << "; stated " << fixed(*f.expected) << " → "
         << (f.order && std::abs(*f.order - *f.expected) <= 0.2 ? "within ±0.2" : "NOT within ±0.2");
    if (f.roundoff_levels) os << " [" << f.roundoff_levels << " level(s) at round-off or exactly 0 left out]";
    os << "\n";
  }
  if (!s.expected_note.empty()) os << "scene's note: " << s.expected_note << "\n";
  os << "\nLemma 3.6 / Theorem 3.1 constants: sup‖α^(k)‖∞·ρ^{p+1}/h^{p+1−k} and sup|d^k N_j^ρ|·ρ^{p+1}/h^{p+1−k}\n";
  os << "level";
  for (int k = 0; k <= r.K; ++k) os << "   sup|a^(" << k << ")|   C*_" << k << "      sup|N^(" << k << ")|   C**_" << k << "   ";
  os << "\n";
  for (const auto& l : r.levels) {
    char head[16];
    std::snprintf(head, sizeof head, "%5d", l.level);
    os << head;
    for (int k = 0; k <= r.K; ++k)
      os << "   " << num(l.alpha_sup[k]) << "  " << num(l.alpha_constant[k]) << "  " << num(l.N_sup[k]) << "  "
         << num(l.N_constant[k]);
    os << "\n";
  }
}

nlohmann::json sweep_json(const SweepResult& r) {
  using nlohmann::json;
  json j;
  j["scene"] = r.scene;
  j["regime"] = regime_name(r.settings.regime);
  j["p"] = r.p;
  j["m"] = r.m;
  j["K"] = r.K;
  j["engine"] = r.engine;
  j["per_element"] = r.settings.per_element;
  j["roundoff_factor"] = roundoff_factor;
  j["levels"] = json::array();
  for (const auto& l : r.levels) {
    json lj{{"level", l.level},
            {"h", rational_string(l.h)},
            {"rho", rational_string(l.rho)},
            {"spacing", rational_string(l.spacing)},
            {"corollary_3_2_restriction", l.restriction},
            {"elements", l.elements},
            {"particles", l.particles},
            {"points", l.points},
            {"seconds", std::isnan(l.seconds) ? json(nullptr) : json(l.seconds)},
            {"alpha_sup", l.alpha_sup},
            {"N_sup", l.N_sup},
            {"alpha_constant", l.alpha_constant},
            {"N_constant", l.N_constant}};
    for (const auto& te : l.targets)
      lj["errors"][te.target] = {{"error", te.error}, {"exact_zero", te.exact_zero}, {"roundoff_floor", te.floor},
                                 {"at_roundoff", te.roundoff}};
    j["levels"].push_back(lj);
  }
  j["fits"] = json::array();
  for (const auto& f : r.fits) {
    json fj{{"target", f.target}, {"k", f.k}, {"levels", f.levels}, {"predicted", f.prediction.order},
            {"rule", f.prediction.rule}, {"predicted_is_lower_bound", f.prediction.at_least},
            {"left_out", f.roundoff_levels}};
    fj["fitted"] = f.order ? json(*f.order) : json(nullptr);
    if (f.expected) fj["stated"] = *f.expected;
    j["fits"].push_back(fj);
  }
  return j;
}

std::string errors_csv(const SweepResult& r) {
  std::ostringstream os;
  os << "scene,regime,engine,level,h,rho,h_over_rho,corollary32,points,target,k,error,exact_zero,at_roundoff,"
        "roundoff_floor,local_order\n";
  for (const auto& l : r.levels)
    for (std::size_t t = 0; t < l.targets.size(); ++t)
      for (int k = 0; k <= r.K; ++k) {
        const auto& te = l.targets[t];
        const auto lo = local(r, l.level, t, k);
        os << r.scene << "," << regime_name(r.settings.regime) << "," << r.engine << "," << l.level << ","
           << num(to_double(l.h), 17) << "," << num(to_double(l.rho), 17) << ","
           << num(to_double(l.h) / to_double(l.rho), 17) << "," << (l.restriction ? "holds" : "fails") << ","
           << l.points << "," << te.target << "," << k << "," << num(te.error[k], 17) << ","
           << (te.exact_zero[k] ? 1 : 0) << "," << (te.roundoff[k] ? 1 : 0) << "," << num(te.floor[k], 6) << ","
           << (lo ? fixed(*lo, 4) : "") << "\n";
      }
  return os.str();
}

std::string constants_csv(const SweepResult& r) {
  std::ostringstream os;
  os << "scene,regime,level,h,rho,k,alpha_sup,alpha_constant,N_sup,N_constant\n";
  for (const auto& l : r.levels)
    for (int k = 0; k <= r.K; ++k)
      os << r.scene << "," << regime_name(r.settings.regime) << "," << l.level << "," << num(to_double(l.h), 17)
         << "," << num(to_double(l.rho), 17) << "," << k << "," << num(l.alpha_sup[k], 10) << ","
         << num(l.alpha_constant[k], 10) << "," << num(l.N_sup[k], 10) << "," << num(l.N_constant[k], 10) << "\n";
  return os.str();
}

std::string fits_csv(const SweepResult& r) {
  std::ostringstream os;
  os << "scene,regime,target,k,fitted,levels,predicted,rule,stated\n";
  for (const auto& f : r.fits) {
    std::string lv;
    for (int l : f.levels) lv += (lv.empty() ? "" : " ") + std::to_string(l);
    os << r.scene << "," << regime_name(r.settings.regime) << "," << f.target << "," << f.k << ","
       << (f.order ? fixed(*f.order, 4) : "") << "," << lv << "," << f.prediction.order << ",\""
       << f.prediction.rule << "\"," << (f.expected ? fixed(*f.expected, 2) : "") << "\n";
  }
  return os.str();
}

}  // namespace enrich::converge

namespace enrich::converge {
bool polynomials_reproduced(const SweepResult& r) {
  if (r.engine != "exact") return true;
  for (const auto& l : r.levels)
    for (std::size_t t = 0; t < l.targets.size(); ++t) {
      const std::string& name = r.settings.targets[t];
      const bool reproducible = name == "poly-m" ||
                                (name.rfind("poly:", 0) == 0 && std::stoi(name.substr(5)) <= r.m);
      if (!reproducible) continue;
      for (int k = 0; k <= r.K; ++k)
        if (!l.targets[t].exact_zero[k]) return false;
    }
  return true;
}
}  // namespace enrich::converge
