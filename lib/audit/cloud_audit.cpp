#include "audit/cloud_audit.hpp"

#include "arith/parallel.hpp"
#include "core/cloud_evaluator.hpp"
#include "model/matrix_norms.hpp"
#include "output/figure_text.hpp"

#include <algorithm>
#include <atomic>
#include <iomanip>
#include <sstream>

namespace enrich::audit {

namespace {

/// One sample point: the exact rank and reason, the reference's ‖M⁻¹‖∞ and
/// κ∞, and double's verdict and forward error.
template <class R>
CloudAuditPoint audit_point(const CloudSamplePoint& pt, const Cloud<Rational>& exact, const CloudSearch& search,
                            CloudEvaluator<R>& ref, CloudEvaluator<double>& fast) {
  const double eps = ScalarTraits<double>::epsilon();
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
  if (!p.exact.regular()) return p;
  if (ref.reinit(xr.data())) {
    const Matrix<R> inv = ref.gram_solver().inverse();
    p.inv_norm_inf = to_double(inf_norm(inv));
    p.kappa_inf = to_double(R(inf_norm(ref.gram(0)) * inf_norm(inv)));
  }
  if (evaluated) {
    for (int s = 0; s < fast.slots(); ++s) p.double_consistent = p.double_consistent && fast.consistency_residual(s) <= fast.consistency_allowance(s);
    // The same particles in both (the double point is the rounded exact one).
    if (fast.neighbours() == ref.neighbours())
      for (std::size_t q = 0; q < fast.neighbours().size(); ++q)
        for (int s = 0; s < fast.slots(); ++s) {
          const double e = to_double(ref.shape(static_cast<int>(q), s));
          const double err = std::abs(fast.shape(static_cast<int>(q), s) - e) / ((1 + std::abs(e)) * eps);
          p.forward_error = std::max(p.forward_error, err);
        }
  }
  return p;
}

/// Every sample point on `threads` workers, each with its own evaluators over
/// one tree (the three engines share it); the figures do not depend on it.
template <class R>
void audit_in(const CloudSpec& spec, int threads, CloudAudit& out) {
  const Cloud<Rational> exact = instantiate_cloud<Rational>(spec);
  const Cloud<R> reference = instantiate_cloud<R>(spec);
  const Cloud<double> dbl = instantiate_cloud<double>(spec);
  const CloudSearch search = CloudSearch::of(exact);
  const std::size_t n = spec.points.size();
  out.points.assign(n, {});
  std::atomic<std::size_t> next{0};
  const std::size_t workers = std::clamp<std::size_t>(static_cast<std::size_t>(threads), 1, std::max<std::size_t>(n, 1));
  run_workers(workers, [&](std::size_t) {
    CloudEvaluator<R> ref(reference, search, spec.K);
    CloudEvaluator<double> fast(dbl, search, spec.K);
    try {
      for (std::size_t i = next++; i < n; i = next++) out.points[i] = audit_point(spec.points[i], exact, search, ref, fast);
    } catch (...) {
      next = n;  // the others stop at their next point
      throw;
    }
  });
  for (const auto& p : out.points) {
    if (!p.exact.regular()) {
      ++out.singular;
      if (!p.double_singular) ++out.silently_evaluated;
    } else if (p.double_singular) {
      ++out.double_refused;
    } else if (!p.double_consistent) {
      ++out.inconsistent;
    }
  }
}

}  // namespace

CloudAudit audit_cloud(const CloudSpec& spec, int threads) {
  CloudAudit out;
  out.path = spec.path;
  out.window = spec.window.name();
  out.d = spec.d;
  out.m = spec.m;
  out.K = spec.K;
  out.basis = MultiIndices(spec.d, spec.m).size();
  if (spec.window.is_rational()) {
    out.reference = "exact";
    audit_in<Rational>(spec, threads, out);
  } else {
    MpfrPrecisionScope scope(256);
    out.reference = "mpfr:256";
    audit_in<Mpfr>(spec, threads, out);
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
