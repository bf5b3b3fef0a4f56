#include "audit/audit_report.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace enrich::audit {

namespace {

// Decimal exponent of |q| > 0 from the sizes of numerator and denominator
// (within ±1), for figures beyond double's range.
long decimal_exponent(const Rational& q) {
  const auto digits = [](const Integer& z) { return static_cast<long>(abs(z).str().size()); };
  return digits(numerator(q)) - digits(denominator(q));
}

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string opt_text(const std::optional<double>& v) { return v ? sci(*v) : "-"; }
nlohmann::json opt_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
nlohmann::json opt_json(const std::optional<Rational>& v) { return v ? approx(*v) : nlohmann::json(nullptr); }

nlohmann::json errors_json(const SolveErrors& e) {
  nlohmann::json j{{"alpha", opt_json(e.alpha)}, {"N", opt_json(e.N)}};
  if (e.breakdown) j["breakdown"] = true;
  return j;
}

// The regular points left out of the error maxima, by reason: count and
// every x (the report names each one).
nlohmann::json unmeasured_json(const AuditSummary& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [why, xs] : s.unmeasured) j[to_string(why)] = {{"count", xs.size()}, {"x", xs}};
  return j;
}

std::string unmeasured_text(const AuditSummary& s) {
  if (s.unmeasured.empty()) return "none";
  std::string out;
  for (const auto& [why, xs] : s.unmeasured) {
    out += (out.empty() ? "" : "; ") + std::to_string(xs.size()) + " " + to_string(why) + " at x =";
    for (std::size_t i = 0; i < xs.size() && i < 8; ++i) out += " " + xs[i];
    if (xs.size() > 8) out += " ... (all in --report)";
  }
  return out;
}

nlohmann::json summary_json(const SceneAudit& a, Basis b) {
  const AuditSummary s = summarize(a, b);
  return {{"C_M", opt_json(s.C_M)},
          {"worst_x", s.worst_x},
          {"kappa_max", opt_json(s.kappa_max)},
          {"kappa_max_x", s.kappa_max_x},
          {"kappa2_max", opt_json(s.kappa2_max)},
          {"double_error_eps_max", opt_json(s.err_engine_max)},
          {"double_error_eps_max_x", s.err_engine_max_x},
          {"double_error_eps_max_plain", opt_json(s.err_plain_max)},
          {"double_error_eps_max_qr", opt_json(s.err_qr_max)},
          {"alpha_error_eps_max", opt_json(s.alpha_err_engine_max)},
          {"extended_points", s.extended},
          {"unmeasured_points", unmeasured_json(s)},
          {"zero_reference_N_abs_max", opt_json(s.zero_reference_N_abs)},
          {"regular_points", s.regular},
          {"singular_count", s.singular},
          {"goal_met", s.goal_met},
          {"goal_violation", s.goal_violation}};
}

}  // namespace

nlohmann::json approx(const Rational& q) {
  const double d = to_double(q);
  if (std::isfinite(d)) return d;
  return approx_text(q);
}

std::string approx_text(const Rational& q) {
  const double d = to_double(q);
  if (std::isfinite(d)) return sci(d);
  return std::string(q < 0 ? "-" : "") + "~1e" + std::to_string(decimal_exponent(q));
}

nlohmann::json to_json(const SceneAudit& a) {
  const Basis main = a.options.basis;
  nlohmann::json out = summary_json(a, main);
  out["scene"] = a.scene.path;
  out["basis"] = basis_name(main);
  out["reference"] = a.reference;
  out["samples_per_element"] = a.options.samples;
  out["m"] = a.scene.m;
  out["p"] = a.scene.order;
  out["rho"] = rational_string(a.scene.rho);
  nlohmann::json singular = nlohmann::json::array(), points = nlohmann::json::array();
  for (const auto& p : a.points) {
    const auto& g = p.bases.at(main).gram;
    if (!g.regular())
      singular.push_back({{"x", p.at.point.text}, {"kind", p.at.kind}, {"card", g.card},
                          {"positive", g.positive}, {"rank", g.rank}, {"reason", g.singular_reason}});
    nlohmann::json bases = nlohmann::json::object();
    for (const auto& [b, ba] : p.bases)
      bases[basis_name(b)] = {{"inv_norm_inf", opt_json(ba.gram.inv_norm_inf)},
                              {"kappa_1", opt_json(ba.gram.kappa_1)},
                              {"kappa_inf", opt_json(ba.gram.kappa_inf)},
                              {"kappa_2", opt_json(ba.gram.kappa_2)},
                              {"plain", errors_json(ba.plain)},
                              {"weighted_qr", errors_json(ba.qr)},
                              {"engine", errors_json(ba.engine)},
                              {"extended", ba.extended},
                              {"eta", opt_json(ba.eta)}};
    nlohmann::json pj{{"x", p.at.point.text}, {"kind", p.at.kind}, {"card", g.card},
                      {"positive", g.positive}, {"rank", g.rank}, {"bases", bases}};
    if (!g.regular()) pj["reason"] = g.singular_reason;
    if (p.N_identical) pj["N_identical_in_bases"] = *p.N_identical;
    points.push_back(pj);
  }
  out["singular_points"] = singular;
  nlohmann::json levels = nlohmann::json::array();
  for (const auto& l : a.levels) {
    nlohmann::json by = nlohmann::json::object();
    for (const auto& [b, c] : l.C_M) {
      by[basis_name(b)] = {{"C_M", opt_json(c)}, {"worst_x", l.worst_x.count(b) ? l.worst_x.at(b) : ""}};
      if (c) {
        const std::string exact = rational_string(*c);
        if (exact.size() <= 200) by[basis_name(b)]["C_M_exact"] = exact;
      }
    }
    levels.push_back({{"level", l.level}, {"h", approx(l.h_max)}, {"rho", approx(l.rho)},
                      {"points", l.points}, {"singular", l.singular},
                      {"C_M", l.C_M.count(main) ? opt_json(l.C_M.at(main)) : nullptr}, {"bases", by}});
  }
  out["levels"] = levels;
  nlohmann::json bases = nlohmann::json::object();
  bool identical = true, any = false;
  for (const auto& p : a.points)
    if (p.N_identical) any = true, identical = identical && *p.N_identical;
  for (Basis b : all_bases()) bases[basis_name(b)] = summary_json(a, b);
  out["bases"] = bases;
  out["N_identical_in_bases"] = any ? nlohmann::json(identical) : nlohmann::json(nullptr);
  out["points"] = points;
  return out;
}

void print_audit(std::ostream& os, const SceneAudit& a) {
  const Basis main = a.options.basis;
  const AuditSummary s = summarize(a, main);
  os << "audit " << a.scene.path << "  basis " << basis_name(main) << ", m = " << a.scene.m
     << ", p = " << a.scene.order << ", rho = " << rational_string(a.scene.rho) << ", " << a.points.size()
     << " points (" << a.options.samples << " per element + breakpoints), reference " << a.reference << "\n";
  os << "  C^M = sup ||M^-1||_inf = " << (s.C_M ? approx_text(*s.C_M) : "-") << " at x = " << s.worst_x
     << "; kappa_inf max = " << (s.kappa_max ? approx_text(*s.kappa_max) : "-") << " at x = " << s.kappa_max_x
     << "; kappa_2 max = " << opt_text(s.kappa2_max) << "\n";
  if (s.singular == 0) os << "  singular points: none\n";
  for (const auto& p : a.points) {
    const auto& g = p.bases.at(main).gram;
    if (!g.regular())
      os << "  singular at x = " << p.at.point.text << " (" << p.at.kind << "): rank " << g.rank << ": "
         << g.singular_reason << "\n";
  }
  os << "  double error in N_j^rho (eps): plain LU " << opt_text(s.err_plain_max) << ", weighted QR "
     << opt_text(s.err_qr_max) << ", engine " << opt_text(s.err_engine_max) << " (" << s.extended << " of "
     << s.regular << " regular points redone in wider precision); goal "
     << (s.goal_met ? "met" : "NOT met: " + s.goal_violation) << "\n";
  os << "  regular points without an error figure: " << unmeasured_text(s);
  if (s.zero_reference_N_abs)
    os << "; where every exact d^kN_j^rho = 0 (FE nodes), double's max |d^kN_j^rho| = " << sci(*s.zero_reference_N_abs);
  os << "\n";
  os << "  basis     C^M         kappa_inf max  N err plain  N err QR  N err engine\n";
  for (Basis b : all_bases()) {
    const AuditSummary t = summarize(a, b);
    os << "  " << std::left << std::setw(9) << basis_name(b) << " " << std::setw(11)
       << (t.C_M ? approx_text(*t.C_M) : "-") << " " << std::setw(14) << (t.kappa_max ? approx_text(*t.kappa_max) : "-")
       << " " << std::setw(12) << opt_text(t.err_plain_max) << " " << std::setw(9) << opt_text(t.err_qr_max) << " "
       << opt_text(t.err_engine_max) << "\n" << std::right;
  }
  bool identical = true, any = false;
  for (const auto& p : a.points)
    if (p.N_identical) any = true, identical = identical && *p.N_identical;
  if (any) os << "  N_j^rho identical in the three bases (exact): " << (identical ? "yes" : "NO") << "\n";
  if (a.levels.size() > 1 || (a.levels.size() == 1 && a.levels[0].level != 1)) {
    os << "  level  h          rho        points  C^M scaled   C^M global   C^M legendre\n";
    for (const auto& l : a.levels) {
      auto c = [&](Basis b) { return l.C_M.count(b) && l.C_M.at(b) ? approx_text(*l.C_M.at(b)) : "-"; };
      os << "  " << std::left << std::setw(6) << l.level << " " << std::setw(10) << approx_text(l.h_max) << " "
         << std::setw(10) << approx_text(l.rho) << " " << std::setw(7) << l.points << " " << std::setw(12)
         << c(Basis::scaled) << " " << std::setw(12) << c(Basis::global) << " " << c(Basis::legendre) << "\n"
         << std::right;
    }
  }
}

void print_error_table(std::ostream& os, const std::vector<SceneAudit>& audits) {
  os << "| scene | basis | kappa_inf max | plain LU err (eps) | weighted QR err (eps) | engine err (eps) | points widened | goal |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& a : audits) {
    const AuditSummary s = summarize(a, a.options.basis);
    std::string name = a.scene.path;
    if (auto slash = name.find_last_of('/'); slash != std::string::npos) name = name.substr(slash + 1);
    os << "| " << name << " | " << basis_name(a.options.basis) << " | " << (s.kappa_max ? approx_text(*s.kappa_max) : "-")
       << " | " << opt_text(s.err_plain_max) << " | " << opt_text(s.err_qr_max) << " | " << opt_text(s.err_engine_max)
       << " | " << s.extended << "/" << s.regular << " | " << (s.goal_met ? "met" : "not met") << " |\n";
  }
}

}  // namespace enrich::audit
