#include "checks/cloud_run.hpp"

#include "arith/engine_dispatch.hpp"
#include "checks/check_result.hpp"
#include "core/cloud_evaluator.hpp"

#include <optional>

namespace enrich {

namespace {

/// The reference's ∂^s N_j (x-units) per point, in rationals; nullopt where it is singular.
using Reference = std::vector<std::optional<std::vector<std::vector<Rational>>>>;

template <class R>
Reference reference_values(const CloudSpec& spec, int K) {
  const Cloud<R> cloud = instantiate_cloud<R>(spec);
  CloudEvaluator<R> point(cloud, K);
  Reference out;
  for (const auto& pt : spec.points) {
    std::vector<R> x;
    for (const auto& c : pt.x) x.push_back(ScalarTraits<R>::from_rational(c));
    if (!point.reinit(x.data())) {
      out.emplace_back();
      continue;
    }
    std::vector<std::vector<Rational>> values;
    for (std::size_t q = 0; q < point.neighbours().size(); ++q) {
      std::vector<Rational> row;
      for (int s = 0; s < point.slots(); ++s) row.push_back(ScalarTraits<R>::to_rational(point.shape(static_cast<int>(q), s)));
      values.push_back(std::move(row));
    }
    out.emplace_back(std::move(values));
  }
  return out;
}

std::string slot_name(int d, int s) {
  static const char* const names[] = {"x", "y", "z"};
  if (s == 0) return "N";
  if (s <= d) return std::string("d/d") + names[s - 1];
  for (int i = 0; i < d; ++i)
    for (int k = i; k < d; ++k)
      if (hessian_slot(d, i, k) == s) return std::string("d2/d") + names[i] + "d" + names[k];
  return "?";
}

template <class S>
// `twin`: the forward error against the reference is measured (not for the
// exact engine, nor for the reference engine itself).
void run_engine(const CloudSpec& spec, const Reference& reference, bool twin, SceneReport& report) {
  using T = ScalarTraits<S>;
  const Cloud<S> cloud = instantiate_cloud<S>(spec);
  CloudEvaluator<S> point(cloud, spec.K, spec.diffuse);
  const MultiIndices& P = point.basis();
  CheckResult shapes, gmls;
  shapes.check = "consistency";
  gmls.check = "diffuse-consistency";
  shapes.engine = gmls.engine = T::name();
  IdentityTally<S> tally, dtally;
  long singular = 0, refused = 0;
  double forward = 0;
  for (std::size_t p = 0; p < spec.points.size(); ++p) {
    const auto& pt = spec.points[p];
    std::vector<S> x;
    for (const auto& c : pt.x) x.push_back(T::from_rational(c));
    const bool evaluated = point.reinit(x.data());
    if (!reference[p]) {
      ++singular;
      continue;
    }
    if (!evaluated) {
      ++refused;
      continue;
    }
    ++shapes.points;
    for (int s = 0; s < point.slots(); ++s) {
      const std::string at = slot_name(cloud.d, s);
      const S allowance = point.consistency_allowance(s);
      for (int a = 0; a < P.size(); ++a) tally.add(point.consistency_sum(s, a), point.rhs(s)(a), allowance, pt.text, at + " P" + std::to_string(a));
      if (spec.diffuse && slot_order(cloud.d, s) <= cloud.m) {
        const S dallow = point.consistency_allowance(s, true);
        for (int a = 0; a < P.size(); ++a)
          dtally.add(point.consistency_sum(s, a, true), point.rhs(s)(a), dallow, pt.text, at + " P" + std::to_string(a));
      }
    }
    if (twin && reference[p]->size() == point.neighbours().size())
      for (std::size_t q = 0; q < point.neighbours().size(); ++q)
        for (int s = 0; s < point.slots(); ++s) {
          const Rational& e = (*reference[p])[q][static_cast<std::size_t>(s)];
          using std::abs;
          const double err = round_to_double(Rational(abs(T::to_rational(point.shape(static_cast<int>(q), s)) - e)));
          forward = std::max(forward, err / ((1 + std::abs(round_to_double(e))) * to_double(T::epsilon())));
        }
  }
  gmls.points = shapes.points;
  tally.fill(shapes);
  dtally.fill(gmls);
  for (CheckResult* r : {&shapes, &gmls}) {
    if (twin) r->forward_error_eps = forward;
    r->details["singular_points"] = singular;
    if (singular > 0) r->note = std::to_string(singular) + " singular point(s) skipped (audit explains them)";
    if (refused > 0) {
      r->status = CheckStatus::fail;
      r->note = std::to_string(refused) + " point(s) refused where the reference evaluates";
      r->details["refused_points"] = refused;
    }
    if (r->points == 0 && r->status == CheckStatus::pass) {
      r->status = CheckStatus::not_applicable;
      r->note = "nothing evaluated: every point singular";
    }
  }
  report.results.push_back(shapes);
  if (spec.diffuse) report.results.push_back(gmls);
}

}  // namespace

SceneReport run_cloud(const CloudSpec& spec, const std::vector<EngineSpec>& asked) {
  SceneReport report;
  report.scene = spec.path;
  std::vector<EngineSpec> engines = asked;
  const EngineSpec reference_engine =
      spec.window.is_rational() ? EngineSpec{EngineSpec::Kind::exact, 0} : EngineSpec{EngineSpec::Kind::mpfr, 256};
  if (engines.empty()) engines = {EngineSpec{}, reference_engine};
  const Reference reference = with_engine(reference_engine, [&](auto tag) {
    return reference_values<typename decltype(tag)::type>(spec, spec.K);
  });
  for (const auto& e : engines) check_cloud_engine(spec, e, "--engines");
  for (const auto& e : engines) {
    const bool twin = !e.exact() && e.name() != reference_engine.name();
    with_engine(e, [&](auto tag) { run_engine<typename decltype(tag)::type>(spec, reference, twin, report); });
  }
  return report;
}

nlohmann::json cloud_report_json(const CloudSpec& spec, const SceneReport& report) {
  nlohmann::json results = nlohmann::json::array();
  for (const auto& r : report.results) results.push_back(r.to_json());
  return {{"scene", spec.path}, {"dimension", spec.d}, {"m", spec.m}, {"window", spec.window.name()},
          {"rho", rational_string(spec.rho)}, {"points", spec.points.size()}, {"results", results}};
}

}  // namespace enrich
