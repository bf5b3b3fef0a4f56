#include "golden/generate.hpp"

#include "arith/errors.hpp"
#include "core/diffuse_operators.hpp"
#include "golden/cloud_entries.hpp"
#include "golden/entries.hpp"
#include "golden/sha256.hpp"
#include "scene/cloud_scene.hpp"
#include "scene/scene.hpp"

#include <filesystem>

namespace enrich::golden {

namespace {

nlohmann::ordered_json rationals(const std::vector<Rational>& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& q : v) out.push_back(rational_string(q));
  return out;
}

/// Every value of the golden file at each sample point, in scalar S.
template <class S>
std::vector<std::vector<Entry<S>>> point_values(const SceneSpec& scene) {
  const Problem<S> pb = instantiate<S>(scene);
  Evaluator<S> point(pb, scene.K, core::update_default);
  core::DiffuseOperators<S> operators(pb, scene.diffuse);
  std::vector<std::vector<Entry<S>>> out;
  for (const auto& sp : scene.points) {
    const S x = ScalarTraits<S>::from_rational(sp.x);
    const auto& ev = point.reinit(x, sp.text);
    require_finite(ev, ScalarTraits<S>::name(), sp.text);
    auto entries = point_entries<S>(pb, ev, nullptr);
    for (auto& e : diffuse_entries<S>(operators.reinit(x, sp.text), nullptr)) entries.push_back(std::move(e));
    out.push_back(std::move(entries));
  }
  return out;
}

/// 10^e, exactly.
Rational power_of_ten(int e) {
  Rational p(1);
  for (int i = 0; i < e; ++i) p *= 10;
  for (int i = 0; i > e; --i) p /= 10;
  return p;
}

/// v rounded to the nearest multiple of 10^(max(e, 0) − digits + 1), 10^e ≤
/// |v| < 10^(e+1): `digits` significant digits, and none below 10^(1 − digits).
Rational round_to_digits(const Rational& v, int digits) {
  const Rational mag = abs(v);
  int e = 0;
  for (Rational ten(10); mag >= ten; ten *= 10) ++e;
  const Rational unit = power_of_ten(e - digits + 1);
  const Rational q = mag / unit;
  const Integer n = (2 * numerator(q) + denominator(q)) / (2 * denominator(q));  // ⌊q + 1/2⌋
  return v < 0 ? Rational(-Rational(n) * unit) : Rational(Rational(n) * unit);
}

/// The values of a window that is not rational at rational points (the
/// Gaussian, a radial window in r): MPFR at reference_bits, each value
/// checked against MPFR at check_bits and rounded to reference_digits. Where
/// they agree to 10^(−digits − 10) the wider one is taken to be that close to
/// the true value, so the file's value is within 10^(2 − digits) (1 + |v|) of
/// it: golden check and compare add that to every allowance, which
/// problem.reference records. `in_mpfr` evaluates every point at the current
/// MPFR precision.
template <class F>
std::vector<std::vector<Entry<Rational>>> mpfr_reference(F in_mpfr, const std::vector<std::string>& texts,
                                                         const std::string& scene_path, GoldenFile& g) {
  constexpr int reference_bits = 384, check_bits = 320, reference_digits = 50;
  auto in_rationals = [&](int bits) {
    const MpfrPrecisionScope scope(bits);
    std::vector<std::vector<Entry<Rational>>> out;
    for (const auto& pt : in_mpfr()) {
      out.emplace_back();
      for (const auto& e : pt) out.back().push_back({e.quantity, e.indices, ScalarTraits<Mpfr>::to_rational(e.value), {}, {}});
    }
    return out;
  };
  auto values = in_rationals(reference_bits);
  const auto check = in_rationals(check_bits);
  const Rational agreement = power_of_ten(-(reference_digits + 10));
  for (std::size_t p = 0; p < values.size(); ++p)
    for (std::size_t i = 0; i < values[p].size(); ++i) {
      auto& v = values[p][i].value;
      if (abs(Rational(v - check[p][i].value)) > agreement * (1 + abs(v)))
        throw NumericalBreakdown("golden generate " + scene_path + ": x = " + texts[p] + " " + values[p][i].quantity +
                                 ": MPFR at " + std::to_string(reference_bits) + " and " + std::to_string(check_bits) +
                                 " bits disagree beyond 10^-" + std::to_string(reference_digits + 10));
      v = round_to_digits(v, reference_digits);
    }
  const Rational error = power_of_ten(2 - reference_digits);
  g.problem["reference"] = {{"engine", "mpfr:" + std::to_string(reference_bits)},
                            {"checked_against", "mpfr:" + std::to_string(check_bits)},
                            {"digits", reference_digits},
                            {"error", rational_string(error)}};
  return values;
}

/// A golden file's name and provenance: the scene's path (lexically
/// normalised, as given), the SHA-256 of its bytes and the generator.
GoldenFile provenance(const std::string& scene_path, const std::string& bytes, const std::string& version) {
  GoldenFile g;
  const std::filesystem::path path(scene_path);
  g.scene = path.lexically_normal().generic_string();
  g.name = path.stem().string();
  g.scene_sha256 = sha256_hex(bytes);
  g.generator = "enrich golden generate " + g.scene;
  g.version = version;
  return g;
}

/// Every value of a point cloud's golden file at each sample point, in S;
/// a point where M(x) is singular has no values and is refused.
template <class S>
std::vector<std::vector<Entry<S>>> cloud_point_values(const CloudSpec& spec) {
  const Cloud<S> cloud = instantiate_cloud<S>(spec);
  CloudEvaluator<S> ev(cloud, spec.K, spec.diffuse);
  std::vector<std::vector<Entry<S>>> out;
  for (const auto& sp : spec.points) {
    std::vector<S> x;
    for (const auto& c : sp.x) x.push_back(ScalarTraits<S>::from_rational(c));
    if (!ev.reinit(x.data()))
      throw BadInput(spec.path + ": sample point", sp.text,
                     "M(x) is singular there (`enrich eval` names why): a golden point needs values");
    out.push_back(cloud_point_entries<S>(ev, spec.diffuse, nullptr));
  }
  return out;
}

GoldenFile generate_cloud_golden(const std::string& scene_path, const std::string& bytes, const std::string& version) {
  const CloudSpec spec = parse_cloud_scene(bytes, scene_path);
  if (spec.points.empty()) throw BadInput(scene_path + ": sample", "(no points)", "a golden scene needs sample points");
  GoldenFile g = provenance(scene_path, bytes, version);
  g.problem["mode"] = "mls";
  g.problem["dimension"] = spec.d;
  g.problem["m"] = spec.m;
  g.problem["basis"] = MultiIndices(spec.d, spec.m).size();
  g.problem["window"] = spec.window.window().name();
  g.problem["form"] = window_form_name(spec.window.form());
  g.problem["support"] = spec.window.window().open() ? "open" : "closed";
  g.problem["rho"] = rational_string(spec.rho);
  g.problem["derivatives"] = spec.K;
  g.problem["diffuse"] = spec.diffuse;
  nlohmann::ordered_json particles = nlohmann::ordered_json::array();
  for (int j = 0; j < spec.size(); ++j)
    particles.push_back(rationals({spec.particles.begin() + j * spec.d, spec.particles.begin() + (j + 1) * spec.d}));
  g.problem["particles"] = particles;
  std::vector<std::string> texts;
  for (const auto& sp : spec.points) texts.push_back(sp.text);
  const auto values = spec.window.is_rational()
                          ? cloud_point_values<Rational>(spec)
                          : mpfr_reference([&] { return cloud_point_values<Mpfr>(spec); }, texts, scene_path, g);
  for (std::size_t p = 0; p < spec.points.size(); ++p) {
    GoldenPoint pt;
    pt.coords = spec.points[p].x;
    for (const auto& e : values[p])
      pt.values.push_back({e.quantity, e.indices, e.value, ScalarTraits<double>::from_rational(e.value)});
    g.points.push_back(std::move(pt));
  }
  return g;
}

}  // namespace

GoldenFile generate_golden(const std::string& scene_path, const std::string& version) {
  const std::string bytes = read_bytes(scene_path);
  if (is_cloud_scene(bytes, scene_path)) return generate_cloud_golden(scene_path, bytes, version);
  const SceneSpec scene = parse_scene(bytes, scene_path);
  if (scene.window.is_rational()) check_engine_allowed(scene, EngineSpec{EngineSpec::Kind::exact, 0});
  if (scene.points.empty())
    throw BadInput(scene_path + ": sample", "(no points)", "a golden scene needs sample.points or sample.per_element");

  GoldenFile g = provenance(scene_path, bytes, version);
  if (scene.mode == Mode::mls) g.problem["mode"] = mode_name(scene.mode);  // enriched files keep their bytes
  g.problem["p"] = scene.order;
  g.problem["m"] = scene.m;
  g.problem["window"] = scene.window.name();
  if (scene.per_target()) {  // at each point ρ = ε(x) = factor · d_k(x)
    g.problem["target_factor"] = rational_string(scene.target_factor);
    g.problem["target_neighbour"] = scene.target_neighbour;
  } else {
    g.problem["rho"] = rational_string(scene.rho);
  }
  if (scene.per_particle()) g.problem["dilations"] = rationals(scene.dilations);  // ρ is the largest
  g.problem["derivatives"] = scene.K;
  if (scene.diffuse >= 0) g.problem["diffuse"] = scene.diffuse;
  g.problem["vertices"] = rationals(scene.vertices);
  g.problem["particles"] = rationals(scene.particles);

  std::vector<std::string> texts;
  for (const auto& sp : scene.points) texts.push_back(sp.text);
  const auto values = scene.window.is_rational()
                          ? point_values<Rational>(scene)
                          : mpfr_reference([&] { return point_values<Mpfr>(scene); }, texts, scene_path, g);
  const FeMesh<Rational> mesh(scene.vertices, scene.order);
  for (std::size_t p = 0; p < scene.points.size(); ++p) {
    GoldenPoint pt{scene.points[p].x, mesh.element_of(scene.points[p].x), {}, {}};
    for (auto& e : values[p])
      pt.values.push_back({e.quantity, e.indices, e.value, ScalarTraits<double>::from_rational(e.value)});
    g.points.push_back(std::move(pt));
  }
  return g;
}

}  // namespace enrich::golden
