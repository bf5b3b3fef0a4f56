#include "audit/cloud_audit.hpp"

#include "core/cloud_evaluator.hpp"
#include "output/figure_text.hpp"

#include <iomanip>
#include <sstream>

namespace enrich::audit {

namespace {

/// ‖A‖∞, the largest absolute row sum.
template <class R>
R inf_norm(const Matrix<R>& A) {
  return A.cwiseAbs().rowwise().sum().maxCoeff();
}

template <class R>
void audit_in(const CloudSpec& spec, CloudAudit& out) {
  const Cloud<Rational> exact = instantiate_cloud<Rational>(spec);
  const Cloud<R> reference = instantiate_cloud<R>(spec);
  const Cloud<double> dbl = instantiate_cloud<double>(spec);
  const CloudSearch search = CloudSearch::of(exact);  // one tree for the three engines
  CloudEvaluator<R> ref(reference, search, spec.K);
  CloudEvaluator<double> fast(dbl, search, spec.K);
  const double eps = ScalarTraits<double>::epsilon();
  for (const auto& pt : spec.points) {
    CloudAuditPoint p;
    p.text = pt.text;
    p.exact = cloud_degeneracy(exact, search, pt.x.data());
    std::vector<R> xr;
    std::vector<double> xd;
    for (const auto& c : pt.x) {
      xr.push_back(ScalarTraits<R>::from_rational(c));
      xd.push_back(round_to_double(c));
    }
    const bool evaluated = fast.reinit(xd.data());
    p.double_singular = !evaluated;
    p.neighbours = static_cast<int>(fast.neighbours().size());
    if (!p.exact.regular()) {
      ++out.singular;
      if (evaluated) ++out.silently_evaluated;
      out.points.push_back(std::move(p));
      continue;
    }
    if (!evaluated) ++out.double_refused;
    if (ref.reinit(xr.data())) {
      const Matrix<R> inv = ref.gram_solver().inverse();
      p.inv_norm_inf = to_double(inf_norm(inv));
      p.kappa_inf = to_double(R(inf_norm(ref.gram(0)) * inf_norm(inv)));
    }
    if (evaluated) {
      for (int s = 0; s < fast.slots(); ++s) p.double_consistent = p.double_consistent && fast.consistency_residual(s) <= fast.consistency_allowance(s);
      if (!p.double_consistent) ++out.inconsistent;
      // The same particles in both (the double point is the rounded exact one).
      if (fast.neighbours() == ref.neighbours())
        for (std::size_t q = 0; q < fast.neighbours().size(); ++q)
          for (int s = 0; s < fast.slots(); ++s) {
            const double e = to_double(ref.shape(static_cast<int>(q), s));
            const double err = std::abs(fast.shape(static_cast<int>(q), s) - e) / ((1 + std::abs(e)) * eps);
            p.forward_error = std::max(p.forward_error, err);
          }
    }
    out.points.push_back(std::move(p));
  }
}

}  // namespace

CloudAudit audit_cloud(const CloudSpec& spec) {
  CloudAudit out;
  out.path = spec.path;
  out.window = spec.window.name();
  out.d = spec.d;
  out.m = spec.m;
  out.K = spec.K;
  out.basis = MultiIndices(spec.d, spec.m).size();
  if (spec.window.is_rational()) {
    out.reference = "exact";
    audit_in<Rational>(spec, out);
  } else {
    MpfrPrecisionScope scope(256);
    out.reference = "mpfr:256";
    audit_in<Mpfr>(spec, out);
  }
  return out;
}

void print_cloud_audit(std::ostream& os, const CloudAudit& a) {
  os << a.path << ": d = " << a.d << ", m = " << a.m << " (" << a.basis << " monomials), " << a.window
     << " window, reference " << a.reference << "\n";
  os << "| point | particles | w > 0 | rank | ‖M⁻¹‖∞ | κ∞ | double | forward error (ε) |\n|---|---:|---:|---:|---:|---:|---|---:|\n";
  for (const auto& p : a.points) {
    std::string verdict = p.exact.regular() ? (p.double_singular ? "refused (rcond ≤ L ε)" : p.double_consistent ? "consistent" : "INCONSISTENT")
                                            : (p.double_singular ? "refused" : "EVALUATED");
    os << "| " << p.text << " | " << p.neighbours << " | " << p.exact.active << " | " << p.exact.rank << "/" << p.exact.size
       << " | " << figure_text(p.inv_norm_inf) << " | " << figure_text(p.kappa_inf) << " | " << verdict << " | "
       << (p.exact.regular() && !p.double_singular ? figure_text(p.forward_error) : "-") << " |\n";
  }
  for (const auto& p : a.points)
    if (!p.exact.regular()) os << "  singular at " << p.text << ": " << p.exact.reason << "\n";
  os << "summary: " << a.points.size() << " points, " << a.singular << " singular (each explained), "
     << a.silently_evaluated << " evaluated by double where M is singular, " << a.double_refused
     << " refused by double where M is regular, " << a.inconsistent << " with (2.5) beyond its allowance: "
     << (a.points.empty() ? "NOTHING CHECKED" : a.goal_met() ? "goal met" : "GOAL MISSED") << "\n";
}

nlohmann::json to_json(const CloudAudit& a) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : a.points) {
    nlohmann::json j{{"point", p.text}, {"particles", p.neighbours}, {"active", p.exact.active},
                     {"rank", p.exact.rank}, {"size", p.exact.size}, {"double_singular", p.double_singular}};
    if (!p.exact.regular()) {
      j["reason"] = p.exact.reason;
      nlohmann::json v = nlohmann::json::array();
      for (const auto& f : p.exact.kernel) v.push_back({{"equation", f.equation}, {"curve", f.curve}, {"degree", f.degree}});
      j["vanishing"] = v;
    } else {
      if (p.inv_norm_inf) j["inv_norm_inf"] = *p.inv_norm_inf;
      if (p.kappa_inf) j["kappa_inf"] = *p.kappa_inf;
      if (!p.double_singular) {
        j["double_consistent"] = p.double_consistent;
        j["forward_error_eps"] = p.forward_error;
      }
    }
    pts.push_back(j);
  }
  return {{"scene", a.path}, {"dimension", a.d}, {"m", a.m}, {"basis", a.basis}, {"window", a.window},
          {"reference", a.reference}, {"points", pts},
          {"summary", {{"points", a.points.size()}, {"singular", a.singular}, {"silently_evaluated", a.silently_evaluated},
                       {"double_refused", a.double_refused}, {"inconsistent", a.inconsistent}, {"goal_met", a.goal_met()}}}};
}

}  // namespace enrich::audit
