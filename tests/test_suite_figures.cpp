// The figures that the docs state about the default scene suite, asserted as
// tightly as they are measured (`enrich run data/scenes/*.toml` prints them):
//   - the largest share of its round-off allowance that a residual uses, per
//     check over every floating engine and scene (measured 2.09 % for
//     consistency, 7.32 % lemma-3.3, 5.43 % lemma-3.4, 0.66 % identity-3.9),
//     asserted between half and 1.1 times the measured value: an allowance
//     made 10× looser, or an error 2× larger, fails here;
//   - the double and long-double engines stay within 40 ε of their exact twin
//     in N_j^ρ on every scene (measured up to 39.2 ε in double and 19.7 ε in
//     long double, both on p2_m4_quartic_graded_mesh; the engines certify
//     128 ε), so a larger error fails;
//   - the sampled sharpness of the Lemma 3.3 bound (3.5) on each scene.
// These are the code's own measurements, held on purpose: the test guards the
// figures the manuals state and the tightness of the allowances (a looser
// allowance passes every identity, so only a recorded share catches it). The
// values themselves are judged independently elsewhere: the exact twin against
// tests/reference/shapes.py (reference_shapes), the sharpness against Lemma 3.3's
// bound, which `enrich prove` shows attained within the same factor.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "checks/runner.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

using namespace enrich;

TEST_CASE("the default suite meets the figures its documentation states") {
  // Lemma 3.3 sharpness max |S_{r,k}| / (μ_{r,k} h^(r−k)) over each scene's
  // sample points (exact: the FE sums carry no particle data).
  const std::map<std::string, double> lemma33_sharpness{
      {"p1_m2_cubic_uniform", 0.5},        {"p1_m3_cubic_uniform", 0.5},
      {"p1_m5_quartic_nonuniform", 0.5},   {"p2_m3_gaussian", 0.048},
      {"p2_m4_quartic_graded_mesh", 0.5},  {"p2_m6_cubic_fine_mesh", 0.5},
      {"p3_m4_cubic_shifted_domain", 0.204}, {"p3_m5_cubic_scattered_particles", 0.204},
      {"p4_m8_quartic_uniform", 0.0781}};
  // check → measured largest residual / allowance
  const std::map<std::string, double> measured_ratio{
      {"consistency", 0.0209}, {"lemma-3.3", 0.0732}, {"lemma-3.4", 0.0543}, {"identity-3.9", 0.00662}};
  std::map<std::string, double> largest_ratio;
  int scenes = 0, floating_results = 0, partial = 0, zero_reference_results = 0;
  for (const auto& entry : std::filesystem::directory_iterator("data/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    const SceneSpec spec = read_scene(entry.path().string());
    const SceneReport report = run_scene(spec);
    ++scenes;
    for (const auto& r : report.results) {
      INFO(entry.path().filename().string() << ": " << r.check << " in " << r.engine);
      CHECK(r.status != CheckStatus::fail);
      if (r.status == CheckStatus::partial) {
        // Only lemma-3.5 where some (point, k) pairs lie outside h ≤ Q_k ρ
        // (p1_m5: 36 of them), counted in its details.
        CHECK(r.check == "lemma-3.5");
        CHECK(r.details.value("hypothesis_not_met", 0) > 0);
        ++partial;
      }
      if (r.status == CheckStatus::not_applicable) {
        CHECK(r.check == "lemma-3.5");  // h > Q_k ρ on that scene (the only n/a the docs list)
        continue;
      }
      CHECK(r.values > 0);
      if (r.allowance_ratio) {
        ++floating_results;
        largest_ratio[r.check] = std::max(largest_ratio[r.check], *r.allowance_ratio);
      }
      if (r.check == "consistency" && (r.engine == "double" || r.engine == "long-double")) {
        REQUIRE(r.forward_error_eps);
        CHECK(*r.forward_error_eps <= 40);
        // (point, k) pairs left out of that maximum (N_j^ρ^(k) = 0 exactly at
        // an FE node) are counted and named, never dropped silently.
        if (r.details.contains("forward_error_zero_reference")) {
          const auto& zero = r.details["forward_error_zero_reference"];
          CHECK(zero["count"].get<long>() >= static_cast<long>(zero["x"].size()));
          CHECK(!zero["x"].empty());
          ++zero_reference_results;
        }
      }
      if (r.check == "lemma-3.4" && r.forward_error_eps) {
        // d^k t_r measured against the magnitude of its terms where it cancels
        // (next to an FE node): at most 0.53 ε in every floating engine;
        // against its own tiny value it read up to 2.6e155 ε in MPFR-512.
        CHECK(*r.forward_error_eps <= 1);
      }
      if (r.check == "lemma-3.3") {
        REQUIRE(r.sharpness);
        // The table gives three digits.
        CHECK(*r.sharpness == doctest::Approx(lemma33_sharpness.at(entry.path().stem().string())).epsilon(0.005));
      }
    }
  }
  CHECK(scenes == 9);
  CHECK(zero_reference_results > 0);
  CHECK(partial == 2);  // the summary line the docs show: 113 pass, 0 fail, 11 n/a, 2 partial
  CHECK(floating_results > 0);
  for (const auto& entry : largest_ratio) {
    // Not a structured binding: INFO's lambda cannot capture one in clang 14 (the sanitizer build).
    const std::string& check = entry.first;
    const double ratio = entry.second;
    INFO(check << ": largest residual / allowance " << ratio);
    if (check == "hierarchy") {
      CHECK(ratio == 0);  // N_j^ρ(x_k) = 0 exactly: T(x_k) is formed in product form
      continue;
    }
    REQUIRE(measured_ratio.count(check));
    CHECK(ratio <= 1.1 * measured_ratio.at(check));
    CHECK(ratio >= 0.5 * measured_ratio.at(check));
  }
  CHECK(largest_ratio.size() == measured_ratio.size() + 1);
}
