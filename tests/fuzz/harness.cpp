#include "harness.hpp"

#include "arith/errors.hpp"
#include "eval/eval_json.hpp"
#include "scene/scene.hpp"

#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

namespace enrich::fuzz {

namespace {

// A broken invariant is a finding: abort so libFuzzer (or ctest) reports it.
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
    std::abort();
  }
}

std::vector<std::string> split_lines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    out.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// The reader's limits, scaled down: the sanitizers slow exact reading about
// 25-fold (2·10⁶ elements took 55 s under them against 2 s in Release), and a
// libFuzzer timeout on a scene the limits allow is not a finding. The limit
// checks themselves are the same code at any size.
SceneOptions fuzz_options() {
  SceneOptions o;
  o.limits.max_elements = o.limits.max_particles = 20'000;
  o.limits.max_points = 10'000;
  o.limits.max_per_element = 1'000;
  o.limits.max_generated_bits = 10'000'000;
  return o;
}

}  // namespace

void scene_one(std::string_view text) {
  try {
    const SceneOptions options = fuzz_options();
    const SceneSpec s = parse_scene(std::string(text), "fuzz", options);
    require(s.vertices.size() >= 2, "at least one element");
    for (std::size_t i = 1; i < s.vertices.size(); ++i) require(s.vertices[i - 1] < s.vertices[i], "ascending vertices");
    for (std::size_t i = 1; i < s.particles.size(); ++i) require(s.particles[i - 1] < s.particles[i], "ascending particles");
    for (const auto& p : s.points) require(p.x >= s.a() && p.x <= s.b(), "points inside [a, b]");
    require(s.rho > 0, "positive dilation");
    require(s.m >= 0 && s.m <= options.limits.max_consistency, "m within limits");
    require(s.points.size() <= static_cast<std::size_t>(options.limits.max_points), "points within limits");
    require(s.particles.size() <= static_cast<std::size_t>(options.limits.max_particles), "particles within limits");
    require(s.vertices.size() <= static_cast<std::size_t>(options.limits.max_elements) + 1, "elements within limits");
  } catch (const BadInput&) {
  }
}

void eval_one(std::string_view text) {
  if (text.size() > 4096) return;  // the scene reader's own limits are fuzzed by scene_one
  auto tokens = split_lines(text);
  tokens.resize(std::max<std::size_t>(tokens.size(), 4));
  auto quoted = [](const std::string& t) { return "\"" + t + "\""; };
  const std::string scene_text = "[mesh]\ndomain = [0, 1]\nelements = 4\norder = 1\n"
                                 "[particles]\nspacing = " + quoted(tokens[1]) + "\ndilation = " + quoted(tokens[0]) +
                                 "\nwindow = \"cubic-spline\"\n[enrichment]\nconsistency = " + tokens[2] +
                                 "\n[sample]\npoints = [\"1/2\"]\nderivatives = 1\n"
                                 "[checks]\nrun = [\"consistency\"]\nengines = [\"double\"]\n";
  try {
    const SceneSpec scene = parse_scene(scene_text, "fuzz-eval", fuzz_options());
    if (scene.particles.size() > 200 || scene.m > 6) return;  // bounded cost per input
    std::vector<SamplePoint> points;
    for (std::size_t i = 3; i < tokens.size() && points.size() < 8; ++i)
      points.push_back(parse_point(scene, tokens[i], "--x"));
    std::vector<EngineSpec> engines{*EngineSpec::parse("double")};
    if (text.size() < 160 && points.size() <= 3) engines.push_back(*EngineSpec::parse("exact"));
    for (const auto& engine : engines) {
      try {
        const std::string out = evaluate_to_json(scene, points, engine, 1).dump();
        require(out.find("null") == std::string::npos, "no NaN (null) in eval output");
      } catch (const NumericalBreakdown&) {
        require(engine.name() != "exact", "the exact engine never breaks down");
      }
    }
  } catch (const BadInput&) {
  }
}

}  // namespace enrich::fuzz
