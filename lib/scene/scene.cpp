#include "scene/scene.hpp"

#include "arith/engine_dispatch.hpp"
#include "scene/gram_regularity.hpp"
#include "scene/scene_toml.hpp"
#include "scene/toml_reader.hpp"
#include "scene/window_reader.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace enrich {

const std::vector<std::string>& known_checks() {
  static const std::vector<std::string> checks{"consistency", "hierarchy",  "lemma-3.3",
                                               "identity-3.9", "lemma-3.4", "lemma-3.5", "diffuse-consistency"};
  return checks;
}

namespace {

using Reader = TomlReader;

std::string show(const Rational& q) { return rational_string(q); }

// Bits of q's numerator and denominator: what holding it exactly costs.
std::size_t bits(const Rational& q) {
  return mpz_sizeinbase(mpq_numref(q.backend().data()), 2) + mpz_sizeinbase(mpq_denref(q.backend().data()), 2);
}

// Generated sets (a uniform mesh, a particle spacing, per-element points) hold
// `count` numbers of about `bits_each` bits; refuse before building one that
// exceeds the limit (2·10⁶ particles at spacing 10⁻³⁹⁹⁴ would be 6 GB of
// digits).
void require_generated_size(const Reader& in, const SceneLimits& limits, const std::string& field,
                            const std::string& value, long count, std::size_t bits_each) {
  const double total = static_cast<double>(count) * static_cast<double>(bits_each);
  if (total > static_cast<double>(limits.max_generated_bits))
    in.fail(field, value,
            "gives " + std::to_string(count) + " exact numbers of about " + std::to_string(bits_each) +
                " bits each, more than the limit of " + std::to_string(limits.max_generated_bits) + " bits");
}

void require_ascending(const Reader& in, const std::vector<Rational>& v, const std::string& field) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1]))
      in.fail(field + "[" + std::to_string(i) + "]", show(v[i]),
              std::string(v[i] == v[i - 1] ? "repeats " : "is below ") + field + "[" +
                  std::to_string(i - 1) + "] = " + show(v[i - 1]) + " (must be strictly ascending)");
}

}  // namespace

Rational largest_gap(const std::vector<Rational>& ascending) {
  Rational g(0);
  for (std::size_t i = 0; i + 1 < ascending.size(); ++i) g = std::max(g, Rational(ascending[i + 1] - ascending[i]));
  return g;
}

void check_engine_allowed(const SceneSpec& scene, const EngineSpec& engine) {
  if (engine.exact() && !scene.window.is_rational())
    throw BadInput(scene.path + ": engine", engine.name(),
                   "the " + scene.window.name() +
                       " window is not rational, so the exact engine cannot evaluate it");
  // Every number must round to a finite value of the engine's scalar, and ρ
  // to a non-zero one: ρ = 1e700 rounds to +inf in double (found by
  // fuzz_eval: "rho": null in eval's JSON), ρ = 1e-700 to 0.
  with_engine(engine, [&](auto tag) {
    using S = typename decltype(tag)::type;
    auto check = [&](const Rational& q, const std::string& field) {
      if (!ScalarTraits<S>::is_finite(ScalarTraits<S>::from_rational(q)))
        throw BadInput(scene.path + ": " + field, show(q), "does not fit the " + engine.name() + " engine's range");
    };
    auto check_positive = [&](const Rational& q, const std::string& field) {
      check(q, field);
      if (ScalarTraits<S>::from_rational(q) == S(0))
        throw BadInput(scene.path + ": " + field, show(q), "rounds to 0 in the " + engine.name() + " engine");
    };
    if (scene.per_target())
      check_positive(scene.target_factor, "particles.target_factor");
    else
      check_positive(scene.rho, "particles.dilation");
    for (std::size_t j = 0; j < scene.dilations.size(); ++j)
      check_positive(scene.dilations[j], "particles.dilations[" + std::to_string(j) + "]");
    for (const auto& v : scene.vertices) check(v, "mesh");
    for (const auto& x : scene.particles) check(x, "particles");
  });
}

void check_derivative_order(const SceneSpec& scene, int K, const std::string& field) {
  if (K > scene.window.derivative_limit())
    throw BadInput(field, std::to_string(K),
                   "the " + scene.window.name() + " window is only C^" +
                       std::to_string(scene.window.smoothness()) + ", derivatives above order " +
                       std::to_string(scene.window.smoothness()) +
                       " do not exist on R (window.one_sided = true takes the pieces' derivatives)");
  if (scene.mode == Mode::enriched && K > scene.order)
    throw BadInput(field, std::to_string(K),
                   "derivatives of order k ≤ p = " + std::to_string(scene.order) +
                       " only (Lemma 3.3 and (3.24) need d^k N_i^h with k ≤ p)");
}

void require_enriched(const SceneSpec& scene, const std::string& command) {
  if (scene.mode == Mode::mls)
    throw BadInput(scene.path + ": enrichment.mode", "\"mls\"",
                   command + " studies the FE basis enriched by particles (Section 3); "
                             "an MLS scene runs with run, eval, plot, audit, golden and converge-engines");
}

void require_one_dilation(const SceneSpec& scene, const std::string& command) {
  if (scene.per_target())
    throw BadInput(scene.path + ": particles.target_factor", "(per-target support)",
                   command + " needs one dilation ρ for every particle and every point; a per-target support runs "
                             "with eval, run and golden");
  if (scene.per_particle())
    throw BadInput(scene.path + ": particles.dilations", "(one per particle)",
                   command + " needs one dilation ρ for every particle (its refinement and breakpoints scale one ρ); "
                             "a scene with per-particle dilations runs with run, eval, plot, audit and golden");
}

SamplePoint parse_point(const SceneSpec& scene, const std::string& text, const std::string& field) {
  auto q = parse_rational(text);
  if (!q) throw BadInput(field, text, "not an exact number (write n, n/d or d.ddd[e±x])");
  if (*q < scene.a() || *q > scene.b())
    throw BadInput(field, text,
                   "outside the domain [" + show(scene.a()) + ", " + show(scene.b()) + "]");
  return {*q, text};
}

std::vector<SamplePoint> parse_grid(const SceneSpec& scene, const std::string& text, const std::string& field) {
  const auto a = text.find(':'), b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos || text.find(':', b + 1) != std::string::npos)
    throw BadInput(field, text, "expected A:B:N (two points of [a, b] and a count)");
  const SamplePoint lo = parse_point(scene, text.substr(0, a), field);
  const SamplePoint hi = parse_point(scene, text.substr(a + 1, b - a - 1), field);
  const std::string count = text.substr(b + 1);
  const long max_points = SceneLimits{}.max_points;
  long n = 0;
  const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
  if (ec != std::errc() || end != count.data() + count.size() || n < 2 || n > max_points)
    throw BadInput(field, text, "N = " + count + " must be a whole number, 2 ≤ N ≤ " + std::to_string(max_points));
  if (!(lo.x < hi.x)) throw BadInput(field, text, "needs A < B");
  std::vector<SamplePoint> points;
  for (long i = 0; i < n; ++i) {
    const Rational xi = lo.x + (hi.x - lo.x) * Rational(i, n - 1);
    points.push_back({xi, rational_string(xi)});
  }
  return points;
}

namespace {

// The tables of a scene, in the order they are read ([enrichment] mode
// first: plain MLS needs no FE order).
void read_mode(const Reader& in, SceneSpec& s) {
  // [enrichment] mode first: plain MLS needs no FE order.
  if (in.has("enrichment", "mode")) {
    const std::string mode = in.string(*in.find("enrichment", "mode"), "enrichment.mode");
    if (mode == "mls")
      s.mode = Mode::mls;
    else if (mode != "enriched")
      in.fail("enrichment.mode", "\"" + mode + "\"", "unknown mode (enriched or mls)");
  }
}

void read_mesh(const Reader& in, const SceneLimits& limits, SceneSpec& s) {
  const bool mls = s.mode == Mode::mls;
  // [mesh] (in MLS mode only the domain and the sample points' elements;
  // mesh.order defaults to 1 there)
  if (!mls || in.has("mesh", "order"))
    s.order = static_cast<int>(in.integer(in.require("mesh", "order"), "mesh.order", 1, limits.max_order));
  if (in.has("mesh", "nodes") == in.has("mesh", "elements"))
    in.fail("mesh", in.has("mesh", "nodes") ? "(nodes and elements)" : "(neither)",
            "give exactly one of mesh.elements (uniform, with mesh.domain) or mesh.nodes");
  if (in.has("mesh", "nodes")) {
    s.vertices = in.numbers(*in.find("mesh", "nodes"), "mesh.nodes", limits.max_elements + 1);
    if (s.vertices.size() < 2) in.fail("mesh.nodes", std::to_string(s.vertices.size()) + " value(s)", "need at least 2 end points");
    require_ascending(in, s.vertices, "mesh.nodes");
    if (in.has("mesh", "domain")) {
      auto d = in.numbers(*in.find("mesh", "domain"), "mesh.domain", 2);
      if (d.size() != 2 || d[0] != s.vertices.front() || d[1] != s.vertices.back())
        in.fail("mesh.domain", in.literal(*in.find("mesh", "domain")), "does not match the first and last of mesh.nodes");
    }
  } else {
    const auto& dn = in.require("mesh", "domain");
    auto d = in.numbers(dn, "mesh.domain", 2);
    if (d.size() != 2) in.fail("mesh.domain", in.literal(dn), "must be [a, b]");
    if (!(d[0] < d[1])) in.fail("mesh.domain", in.literal(dn), "needs a < b");
    const long N = in.integer(*in.find("mesh", "elements"), "mesh.elements", 1, limits.max_elements);
    require_generated_size(in, limits, "mesh.elements", std::to_string(N), N + 1,
                           bits(d[0]) + bits(d[1]) + bits(Rational(N)));
    s.vertices.reserve(static_cast<std::size_t>(N) + 1);
    for (long e = 0; e <= N; ++e) s.vertices.push_back(d[0] + (d[1] - d[0]) * Rational(e, N));
  }
}

// ρ_j = c · (distance from x_j to its k-th nearest other particle), exactly:
// x_j itself is its own nearest (distance 0), so the (k+1)-th of all.
std::vector<Rational> dilations_by_rule(const std::vector<Rational>& xs, const Rational& c, long k) {
  std::vector<Rational> out;
  out.reserve(xs.size());
  for (const auto& xj : xs) out.push_back(c * kth_nearest_distance(xs, xj, static_cast<int>(k) + 1));
  return out;
}

// One of particles.dilation (one ρ), particles.dilations (a list, one per
// particle) and particles.dilation_factor with dilation_neighbour (a rule).
void read_dilations(const Reader& in, SceneSpec& s) {
  const bool one = in.has("particles", "dilation"), list = in.has("particles", "dilations"),
             rule = in.has("particles", "dilation_factor") || in.has("particles", "dilation_neighbour"),
             target = in.has("particles", "target_factor") || in.has("particles", "target_neighbour");
  if (one + list + rule + target != 1)
    in.fail("particles", one + list + rule + target == 0 ? "(no dilation)" : "(more than one dilation)",
            "give exactly one of particles.dilation, particles.dilations, particles.dilation_factor with "
            "particles.dilation_neighbour, or particles.target_factor with particles.target_neighbour");
  if (target) {
    if (s.mode != Mode::mls)
      in.fail("particles.target_factor", "(per-target support)",
              "a support chosen per target is plain MLS's (GMLS codes): set enrichment.mode = \"mls\"");
    if (!in.has("particles", "target_factor") || !in.has("particles", "target_neighbour"))
      in.fail(in.has("particles", "target_factor") ? "particles.target_neighbour" : "particles.target_factor",
              "(missing)", "the support ε(x) = target_factor × (distance from x to its target_neighbour-th nearest "
              "particle) needs both fields");
    const auto& fn = *in.find("particles", "target_factor");
    s.target_factor = in.number(fn, "particles.target_factor");
    // c > 1 keeps the k nearest particles strictly inside ε(x), where φ > 0;
    // c = 1 puts the k-th on the edge, which only a window that weighs its
    // closed edge counts (Medusa's convention: the k nearest, scaled to the
    // farthest of them, a Gaussian).
    if (s.target_factor < 1 || (s.target_factor == 1 && !s.window.weighs_edge()))
      in.fail("particles.target_factor", in.literal(fn),
              s.target_factor < 1 ? "must be ≥ 1 (with c < 1 the k-th nearest particle lies outside the support)"
                                  : "c = 1 puts the k-th nearest particle on the support's edge, where the " +
                                        s.window.name() +
                                        " window is 0 (or the support is open): give c > 1, or a window "
                                        "positive on its closed edge (a Gaussian with shifted = false)");
    const auto& kn = *in.find("particles", "target_neighbour");
    s.target_neighbour =
        static_cast<int>(in.integer(kn, "particles.target_neighbour", 1, static_cast<long>(s.particles.size())));
    s.rho = 0;
    return;
  }
  if (one) {
    const auto& dil = *in.find("particles", "dilation");
    s.rho = in.number(dil, "particles.dilation");
    if (s.rho <= 0) in.fail("particles.dilation", in.literal(dil), "the dilation ρ must be > 0");
    return;
  }
  const std::size_t n = s.particles.size();
  if (list) {
    const auto& node = *in.find("particles", "dilations");
    s.dilations = in.numbers(node, "particles.dilations", static_cast<long>(n) + 1);
    if (s.dilations.size() != n)
      in.fail("particles.dilations", std::to_string(s.dilations.size()) + " values",
              "needs one dilation per particle (" + std::to_string(n) + ")");
    for (std::size_t j = 0; j < n; ++j)
      if (s.dilations[j] <= 0)
        in.fail("particles.dilations[" + std::to_string(j) + "]", show(s.dilations[j]), "the dilation ρ_j must be > 0");
  } else {
    if (!in.has("particles", "dilation_factor") || !in.has("particles", "dilation_neighbour"))
      in.fail(in.has("particles", "dilation_factor") ? "particles.dilation_neighbour" : "particles.dilation_factor",
              "(missing)", "the rule ρ_j = dilation_factor × (distance to the dilation_neighbour-th nearest other "
              "particle) needs both fields");
    const auto& fn = *in.find("particles", "dilation_factor");
    const Rational c = in.number(fn, "particles.dilation_factor");
    if (c <= 0) in.fail("particles.dilation_factor", in.literal(fn), "must be > 0");
    const auto& kn = *in.find("particles", "dilation_neighbour");
    if (n < 2) in.fail("particles.dilation_neighbour", in.literal(kn), "needs at least two particles");
    const long k = in.integer(kn, "particles.dilation_neighbour", 1, static_cast<long>(n) - 1);
    s.dilations = dilations_by_rule(s.particles, c, k);
  }
  s.rho = *std::max_element(s.dilations.begin(), s.dilations.end());
}

void read_particles(const Reader& in, const SceneLimits& limits, SceneSpec& s) {
  // [particles]
  s.window = read_window(in, "particles");
  if (in.has("particles", "spacing") == in.has("particles", "positions"))
    in.fail("particles", in.has("particles", "spacing") ? "(spacing and positions)" : "(neither)",
            "give exactly one of particles.spacing or particles.positions");
  if (in.has("particles", "spacing")) {
    const auto& sp = *in.find("particles", "spacing");
    const Rational d = in.number(sp, "particles.spacing");
    if (d <= 0) in.fail("particles.spacing", in.literal(sp), "must be > 0");
    const Rational count = (s.b() - s.a()) / d;
    if (denominator(count) != 1)
      in.fail("particles.spacing", in.literal(sp),
              "does not divide b − a = " + show(s.b() - s.a()) + " (ratio " + show(count) + ")");
    if (count >= limits.max_particles)
      in.fail("particles.spacing", in.literal(sp), "gives more than " + std::to_string(limits.max_particles) + " particles");
    const long n = numerator(count).convert_to<long>();
    require_generated_size(in, limits, "particles.spacing", in.literal(sp), n + 1, bits(s.a()) + bits(d) + bits(count));
    s.particles.reserve(static_cast<std::size_t>(n) + 1);
    for (long j = 0; j <= n; ++j) s.particles.push_back(s.a() + d * j);
  } else {
    s.particles = in.numbers(*in.find("particles", "positions"), "particles.positions", limits.max_particles);
    if (s.particles.empty()) in.fail("particles.positions", "[]", "needs at least one particle");
    require_ascending(in, s.particles, "particles.positions");
  }
  read_dilations(in, s);
}

void read_enrichment(const Reader& in, const SceneLimits& limits, SceneSpec& s) {
  const bool mls = s.mode == Mode::mls;
  // [enrichment]
  const auto& mc = in.require("enrichment", "consistency");
  s.m = static_cast<int>(in.integer(mc, "enrichment.consistency", mls ? 1 : 0, limits.max_consistency));
  if (!mls && s.m <= s.order)
    in.fail("enrichment.consistency", in.literal(mc),
            "the consistency m must exceed the FE order p = " + std::to_string(s.order) + " (q = m − p > 0, (3.1))");
  // Remark 2.3 (i) for a per-target support: the k nearest particles have φ > 0, so M(x) is regular iff k > m.
  if (s.per_target() && s.target_neighbour <= s.m)
    in.fail("particles.target_neighbour", std::to_string(s.target_neighbour),
            "must exceed m = " + std::to_string(s.m) + ": the k nearest particles carry the m + 1 positive windows "
            "M(x) needs (Remark 2.3 (i))");
}

void read_sample(const Reader& in, const SceneLimits& limits, SceneSpec& s) {
  // [sample]
  if (in.has("sample", "derivatives")) {
    s.K = static_cast<int>(in.integer(*in.find("sample", "derivatives"), "sample.derivatives", 0, limits.max_order));
    check_derivative_order(s, s.K, in.origin() + ": sample.derivatives");
  }
  if (in.has("sample", "diffuse")) {
    const auto& node = *in.find("sample", "diffuse");
    if (s.mode != Mode::mls)
      in.fail("sample.diffuse", in.literal(node),
              "diffuse operator coefficients are those of plain MLS (enrichment.mode = \"mls\")");
    s.diffuse = static_cast<int>(in.integer(node, "sample.diffuse", 0, s.m));
  }
  if (in.has("sample", "points")) {
    const auto& pn = *in.find("sample", "points");
    auto xs = in.numbers(pn, "sample.points", limits.max_points);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const auto* arr = pn.as_array();
      std::string text = in.literal((*arr)[i]);
      if (!text.empty() && text.front() == '"') text = text.substr(1, text.size() - 2);
      if (xs[i] < s.a() || xs[i] > s.b())
        in.fail("sample.points[" + std::to_string(i) + "]", text,
                "outside the domain [" + show(s.a()) + ", " + show(s.b()) + "]");
      s.points.push_back({xs[i], text});
    }
  }
  if (in.has("sample", "per_element")) {
    const long n = in.integer(*in.find("sample", "per_element"), "sample.per_element", 0, limits.max_per_element);
    if (n * static_cast<long>(s.vertices.size() - 1) > limits.max_points)
      in.fail("sample.per_element", std::to_string(n), "gives more than " + std::to_string(limits.max_points) + " points");
    std::size_t vertex_bits = 0;
    for (const auto& v : s.vertices) vertex_bits = std::max(vertex_bits, bits(v));
    require_generated_size(in, limits, "sample.per_element", std::to_string(n), n * static_cast<long>(s.vertices.size() - 1),
                           2 * vertex_bits + bits(Rational(n)));
    // x_e + i h_e / n for i = 0..n−1 in every element, and b.
    for (std::size_t e = 0; n > 0 && e + 1 < s.vertices.size(); ++e)
      for (long i = 0; i < n; ++i) {
        Rational x = s.vertices[e] + (s.vertices[e + 1] - s.vertices[e]) * Rational(i, n);
        s.points.push_back({x, show(x)});
      }
    if (n > 0) s.points.push_back({s.b(), show(s.b())});
  }
  std::stable_sort(s.points.begin(), s.points.end(), [](const auto& u, const auto& v) { return u.x < v.x; });
  s.points.erase(std::unique(s.points.begin(), s.points.end(), [](const auto& u, const auto& v) { return u.x == v.x; }),
                 s.points.end());
  if (s.points.size() > static_cast<std::size_t>(limits.max_points))
    in.fail("sample", std::to_string(s.points.size()) + " points", "more than the limit of " + std::to_string(limits.max_points));
}

void read_checks(const Reader& in, const SceneLimits& limits, SceneSpec& s) {
  const bool mls = s.mode == Mode::mls;
  // [checks]
  // Without `checks.run` a scene runs every check its sample allows (the
  // report says so): a run that checks nothing would be an empty pass.
  if (in.has("checks", "run")) {
    s.checks = in.strings(*in.find("checks", "run"), "checks.run");
    if (s.checks.empty()) in.fail("checks.run", "[]", "lists no check (leave it out to run every check)");
    for (std::size_t i = 0; i < s.checks.size(); ++i)
      if (std::find(known_checks().begin(), known_checks().end(), s.checks[i]) == known_checks().end())
        in.fail("checks.run[" + std::to_string(i) + "]", "\"" + s.checks[i] + "\"",
                "unknown check (consistency, hierarchy, lemma-3.3, identity-3.9, lemma-3.4, lemma-3.5, "
                "diffuse-consistency)");
      else if (mls && s.checks[i] != "consistency" && s.checks[i] != "diffuse-consistency")
        in.fail("checks.run[" + std::to_string(i) + "]", "\"" + s.checks[i] + "\"",
                "is a statement about the FE part, which enrichment.mode = \"mls\" has not (MLS runs consistency "
                "and diffuse-consistency)");
      else if (s.checks[i] == "diffuse-consistency" && s.diffuse < 0)
        in.fail("checks.run[" + std::to_string(i) + "]", "\"" + s.checks[i] + "\"",
                "needs the diffuse operator coefficients: set sample.diffuse (MLS mode)");
  } else {
    s.checks_by_default = true;
    for (const auto& c : known_checks())
      if (c == "diffuse-consistency" ? s.diffuse >= 0 && !s.points.empty()
          : mls ? c == "consistency" && !s.points.empty()
                : !s.points.empty() || c == "identity-3.9" || c == "hierarchy")
        s.checks.push_back(c);
  }
  const bool needs_points = std::any_of(s.checks.begin(), s.checks.end(), [](const auto& c) {
    return c != "identity-3.9" && c != "hierarchy";
  });
  if (mls && s.checks.empty())
    in.fail("sample", "(no points)", "an MLS scene's check (consistency) needs sample.points or sample.per_element");
  if (needs_points && s.points.empty())
    in.fail("sample", "(no points)", "the checks need sample.points or sample.per_element");
  if (in.has("checks", "engines")) {
    auto names = in.strings(*in.find("checks", "engines"), "checks.engines");
    for (std::size_t i = 0; i < names.size(); ++i) {
      auto e = EngineSpec::parse(names[i]);
      if (!e)
        in.fail("checks.engines[" + std::to_string(i) + "]", "\"" + names[i] + "\"",
                EngineSpec::refusal(names[i]));
      if (std::find(s.engines.begin(), s.engines.end(), *e) == s.engines.end()) s.engines.push_back(*e);
    }
  } else {
    s.engines = {EngineSpec{}};
  }
  for (const auto& e : s.engines) check_engine_allowed(s, e);
  if (in.has("checks", "R")) s.R = static_cast<int>(in.integer(*in.find("checks", "R"), "checks.R", 1, limits.max_R));
}

}  // namespace

toml::table parse_toml(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(text, std::string_view(origin));
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw BadInput(origin + ":" + std::to_string(where.line) + ":" + std::to_string(where.column),
                   "(TOML)", std::string(e.description()));
  }
}

SceneSpec parse_scene(const std::string& text, const std::string& origin, const SceneOptions& options) {
  const toml::table root = parse_toml(text, origin);
  return parse_scene(Reader(root, text, origin), options);
}

SceneSpec parse_scene(const Reader& in, const SceneOptions& options) {
  const SceneLimits& limits = options.limits;
  if (in.has_table("cloud"))
    in.fail("cloud", "[cloud]",
            "a point-cloud scene (plain MLS in d dimensions): `enrich eval`, `run`, `audit`, `plot`, `golden` and "
            "`prove` read it, this command studies the 1D basis");
  in.allow({{"description", {}},
            {"mesh", {"domain", "elements", "nodes", "order"}},
            {"particles", {"spacing", "positions", "dilation", "dilations", "dilation_factor", "dilation_neighbour",
                           "target_factor", "target_neighbour", "window"}},
            {"window", {"support", "one_sided", "exponents", "ends", "pieces", "shape", "decay", "shifted"}},
            {"enrichment", {"consistency", "mode"}},
            {"sample", {"points", "per_element", "derivatives", "diffuse"}},
            {"checks", {"run", "engines", "R"}},
            {"converge", {}}},  // read by converge/settings.cpp, which checks its keys
           options.foreign_tables);
  SceneSpec s;
  s.path = in.origin();

  read_mode(in, s);
  read_mesh(in, limits, s);
  read_particles(in, limits, s);
  read_enrichment(in, limits, s);
  read_sample(in, limits, s);
  read_checks(in, limits, s);
  if (options.gram_everywhere && !s.per_target()) require_regular_gram(s, in.origin());  // per-target: regular by read_enrichment's k > m
  return s;
}

std::string read_scene_text(const std::string& path) {
  // Only a regular file has a size to check against the limit (a directory,
  // FIFO or device would make tellg() fail or lie).
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw BadInput("scene", path, "is not a regular file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw BadInput("scene", path, "cannot be opened");
  f.seekg(0, std::ios::end);
  const auto size = static_cast<long long>(f.tellg());
  if (size < 0) throw BadInput("scene", path, "cannot be read");
  constexpr long long max_scene_bytes = 64LL << 20;
  if (size > max_scene_bytes)
    throw BadInput("scene", path, std::to_string(size) + " bytes is more than the limit of 64 MiB");
  f.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  f.read(text.data(), size);
  return text;
}

SceneSpec read_scene(const std::string& path, const SceneOptions& options) {
  return parse_scene(read_scene_text(path), path, options);
}

}  // namespace enrich
