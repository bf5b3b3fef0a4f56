// The scene reader: exact numbers, generated points, validation messages.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "scene_builder.hpp"

#include <filesystem>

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
      CHECK_NOTHROW(read_scene(entry.path().string()));
    }
}
