// Replays every fuzz input committed under tests/fuzz/ (the seed corpus and
// the past findings in tests/fuzz/regressions/) through the same harnesses the
// libFuzzer targets use, in the ordinary build: a finding stays fixed without
// clang. A harness aborts on a broken contract, so a regression fails here.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "fuzz/harness.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

// Replays every file of `dir`; returns how many. A missing folder is a test
// failure, not an empty pass (the test runs from the source root).
int replay(const fs::path& dir, void (*one)(std::string_view)) {
  int n = 0;
  REQUIRE_MESSAGE(fs::is_directory(dir), dir.string() << " is not a directory (run from the source root)");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    INFO(e.path().string());
    one(s.str());
    ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("the scene-reader fuzz corpus and its findings replay cleanly") {
  // At least what is committed today: a lost corpus or finding fails here.
  CHECK(replay("tests/fuzz/corpus/scene", enrich::fuzz::scene_one) >= 43);
  CHECK(replay("tests/fuzz/regressions/scene", enrich::fuzz::scene_one) >= 3);
}

TEST_CASE("the eval fuzz corpus and its findings replay cleanly") {
  CHECK(replay("tests/fuzz/corpus/eval", enrich::fuzz::eval_one) >= 13);
  CHECK(replay("tests/fuzz/regressions/eval", enrich::fuzz::eval_one) >= 2);
}
