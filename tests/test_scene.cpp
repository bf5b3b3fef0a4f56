// The scene reader: exact numbers, generated points, validation messages.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "scene/cloud_scene.hpp"
#include "scene/gram_regularity.hpp"
#include "scene_builder.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <set>

using namespace enrich;

TEST_CASE("TOML floats are read from their literal text: 0.1 means 1/10") {
  test::SceneParams p;
  std::string text = test::scene_text(p);
  text.replace(text.find("dilation = \"0.35\""), 17, "dilation = 0.35");
  const SceneSpec s = parse_scene(text, "t");
  CHECK(s.rho == Rational(7, 20));
}

TEST_CASE("uniform meshes, spacing and per_element points are exact") {
  test::SceneParams p;
  p.points = "[\"1/3\", 0.5, \"0.5\"]";  // a repeat is kept once
  std::string text = test::scene_text(p) + "";
  text.replace(text.find("derivatives"), 0, "per_element = 2\n");
  const SceneSpec s = parse_scene(text, "t");
  CHECK(s.vertices.size() == 5);
  CHECK(s.vertices[1] == Rational(1, 4));
  CHECK(s.particles.size() == 11);
  CHECK(s.particles[3] == Rational(3, 10));
  // 2 per element (x_e, x_e + h/2) for 4 elements, b, 1/3; 0.5 is already there.
  CHECK(s.points.size() == 10);
  CHECK(s.points.front().x == 0);
  CHECK(s.points.back().x == 1);
  CHECK(std::is_sorted(s.points.begin(), s.points.end(), [](auto& a, auto& b) { return a.x < b.x; }));
}

TEST_CASE("the reader names the field and the value") {
  test::SceneParams p;
  p.rho = "0.1";
  p.m = 3;
  try {
    test::make_scene(p);
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()).find("M(x) is singular at") == std::string::npos);  // scene-level wording
    CHECK(std::string(e.what()).find("particles") != std::string::npos);
    CHECK(std::string(e.what()).find("x = 0") != std::string::npos);
    CHECK(std::string(e.what()).find("m + 1 = 4") != std::string::npos);
  }
}

TEST_CASE("every shipped scene of the plain format reads and validates") {
  // stiff/ holds deliberately singular or refused scenes (test_stiff_catalog)
  // and solve/ has its own tables (lib/solve reads them).
  for (const char* dir : {"data/scenes", "data/scenes/golden", "data/scenes/converge"})
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".toml") continue;
      INFO(entry.path().string());
      std::ifstream in(entry.path());
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (is_cloud_scene(text, entry.path().string()))
        CHECK_NOTHROW(read_cloud_scene(entry.path().string()));  // the golden catalogue's point clouds
      else
        CHECK_NOTHROW(read_scene(entry.path().string()));
    }
}

// The reader's O(n) regularity test (Remark 2.3) against the direct one it
// replaced: count the particles with |x − x_j| < ρ at every breakpoint
// x_j ± ρ inside [a, b], at a, b and between consecutive breakpoints (the
// count is constant in between), and report the smallest failing point.
namespace {

std::optional<Rational> counted_singular_point(const std::vector<Rational>& xs, const Rational& rho, int m,
                                              const std::vector<std::pair<Rational, Rational>>& where = {{0, 1}}) {
  for (const auto& [lo, hi] : where) {
    std::vector<Rational> probes{lo, hi};
    for (const auto& xj : xs)
      for (const Rational& y : {Rational(xj - rho), Rational(xj + rho)})
        if (y > lo && y < hi) probes.push_back(y);
    std::sort(probes.begin(), probes.end());
    const std::size_t n = probes.size();
    for (std::size_t i = 0; i + 1 < n; ++i) probes.push_back((probes[i] + probes[i + 1]) / 2);
    std::sort(probes.begin(), probes.end());
    for (const auto& x : probes) {
      const auto count = std::count_if(xs.begin(), xs.end(), [&](const Rational& xj) { return abs(x - xj) < rho; });
      if (count < m + 1) return x;
    }
  }
  return std::nullopt;
}

// n distinct random particles j/den, j in [lo, lo + span): the positions and
// their TOML list.
struct RandomParticles {
  std::vector<Rational> xs;
  std::string list;
};
RandomParticles random_particles(std::mt19937& rng, int n, int lo, int span, int den) {
  std::set<int> grid;
  while (static_cast<int>(grid.size()) < n) grid.insert(static_cast<int>(rng() % span) + lo);
  RandomParticles out{{}, "["};
  for (int g : grid) {
    out.xs.emplace_back(g, den);
    out.list += (out.list.size() > 1 ? ", \"" : "\"") + std::to_string(g) + "/" + std::to_string(den) + "\"";
  }
  out.list += "]";
  return out;
}

}  // namespace

TEST_CASE("the regularity test of M(x) over [a, b] agrees with a direct count at every breakpoint") {
  std::mt19937 rng(20261212);
  int refused = 0, accepted = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 9), m = static_cast<int>(rng() % 4);
    const RandomParticles drawn = random_particles(rng, n, -4, 25, 16);  // in [−1/4, 5/4]
    const auto& xs = drawn.xs;
    const auto& list = drawn.list;  // (no structured binding: clang 14 cannot capture one in INFO)
    const Rational rho(1 + static_cast<int>(rng() % 12), 16);
    test::SceneParams p;
    p.p = 1;
    p.m = m == 0 ? 2 : m + 1;  // m > p = 1
    p.rho = rational_string(rho);
    std::string text = test::scene_text(p);
    text.replace(text.find("spacing = \"1/10\""), 16, "positions = " + list);
    const auto expected = counted_singular_point(xs, rho, p.m);
    INFO(text);
    if (!expected) {
      CHECK_NOTHROW(parse_scene(text, "t"));
      ++accepted;
      continue;
    }
    ++refused;
    try {
      parse_scene(text, "t");
      FAIL("expected a singular M(x) at x = " << rational_string(*expected));
    } catch (const BadInput& e) {
      CHECK(std::string(e.what()).find("(at x = " + rational_string(*expected) + ")") != std::string::npos);
    }
  }
  CHECK(refused > 50);
  CHECK(accepted > 20);
}

TEST_CASE("the regularity of M(x) on marked elements agrees with a direct count on each of them") {
  // Random particles and random marks on 8 elements of [0, 1]: the first
  // singular point of the marked runs against the count at every interval
  // end, event x_j ± ρ and midpoint between them (the singular set is closed,
  // so its first point is an end or an event).
  std::mt19937 rng(20261221);
  int singular = 0, regular = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 24), m = 1 + static_cast<int>(rng() % 3);
    const RandomParticles drawn = random_particles(rng, n, -4, 40, 32);  // in [−1/8, 9/8]
    const Rational rho(1 + static_cast<int>(rng() % 10), 32);
    std::vector<Rational> vertices;
    for (int v = 0; v <= 8; ++v) vertices.emplace_back(v, 8);
    std::vector<char> marked(8);
    for (auto& e : marked) e = static_cast<char>(rng() % 2);
    std::vector<std::pair<Rational, Rational>> runs;
    for (std::size_t e = 0; e < 8; ++e)
      if (marked[e]) {
        if (!runs.empty() && runs.back().second == vertices[e]) runs.back().second = vertices[e + 1];
        else runs.emplace_back(vertices[e], vertices[e + 1]);
      }
    const auto expected = counted_singular_point(drawn.xs, rho, m, runs);
    const auto found = first_singular_point(drawn.xs, m, rho, runs);
    INFO("particles " << drawn.list << ", rho = " << rational_string(rho) << ", m = " << m);
    REQUIRE(found.has_value() == expected.has_value());
    if (found) CHECK(*found == *expected);
    (found ? singular : regular)++;
    // The solve's check reads the same marks and names the point.
    SceneSpec scene;
    scene.vertices = vertices;
    scene.particles = drawn.xs;
    scene.rho = rho;
    scene.m = m;
    if (!found) {
      CHECK_NOTHROW(require_regular_gram_on(scene, marked, "t"));
      continue;
    }
    try {
      require_regular_gram_on(scene, marked, "t");
      FAIL("expected a refusal");
    } catch (const BadInput& e) {
      CHECK(std::string(e.what()).find("(at x = " + rational_string(*found) + "): M(x) is singular on an enriched element") !=
            std::string::npos);
    }
  }
  CHECK(singular > 200);  // 278 and 122 with this seed
  CHECK(regular > 100);
}

TEST_CASE("a refused regularity names the smallest dilation: refused at ρ₀, regular just above it") {
  // ρ₀ from the V-function supremum (scene.cpp) against the direct count at
  // every breakpoint (counted_singular_point): M(x) singular somewhere at ρ = ρ₀
  // and regular everywhere at ρ₀ + 2⁻²⁰, on random particle sets.
  std::mt19937 rng(20261216);
  int trials = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 2 + static_cast<int>(rng() % 4), n = m + 1 + static_cast<int>(rng() % 8);
    const RandomParticles drawn = random_particles(rng, n, -4, 41, 32);  // in [−1/8, 9/8]
    const auto& xs = drawn.xs;
    const auto& list = drawn.list;  // (no structured binding: clang 14 cannot capture one in INFO)
    const Rational rho0 = smallest_regular_dilation(xs, m, 0, 1);
    INFO("m = " << m << ", particles " << list << ", rho0 = " << rational_string(rho0));
    CHECK(counted_singular_point(xs, rho0, m).has_value());
    CHECK_FALSE(counted_singular_point(xs, rho0 + Rational(1, 1 << 20), m).has_value());
    test::SceneParams p;
    p.p = 1;
    p.m = m;
    p.rho = rational_string(rho0);
    std::string text = test::scene_text(p);
    text.replace(text.find("spacing = \"1/10\""), 16, "positions = " + list);
    try {
      parse_scene(text, "t");
      FAIL("expected a singular M(x) at rho0");
    } catch (const BadInput& e) {
      CHECK(std::string(e.what()).find("every dilation ρ > " + rational_string(rho0) + " makes it regular") !=
            std::string::npos);
    }
    ++trials;
  }
  CHECK(trials == 300);
  // Uniform particles 1/8 apart on [0, 1] with m = 2: the third nearest
  // particle of x = 0 is 1/4 away, more than any interior point's 3/16.
  std::vector<Rational> uniform;
  for (int j = 0; j <= 8; ++j) uniform.emplace_back(j, 8);
  CHECK(smallest_regular_dilation(uniform, 2, 0, 1) == Rational(1, 4));
  CHECK(smallest_regular_dilation(uniform, 2, Rational(1, 4), Rational(3, 4)) == Rational(3, 16));
}
