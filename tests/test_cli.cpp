// The `enrich` binary: the bad-input catalogue in tests/bad_inputs/ (exit 2,
// one line on stderr naming field and value, nothing on stdout, no file
// written) and a successful run.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "run_enrich.hpp"

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using enrich::test::Outcome;
using enrich::test::run;
using enrich::test::slurp;

namespace {

// "# key: value" header lines of a catalogue file.
std::string header(const fs::path& file, const std::string& key) {
  std::ifstream f(file);
  for (std::string line; std::getline(f, line);)
    if (line.rfind("# " + key + ": ", 0) == 0) return line.substr(key.size() + 4);
  return "";
}

}  // namespace

TEST_CASE("every bad input exits 2 with one line naming field and value, and writes nothing") {
  int cases = 0;
  for (const auto& entry : fs::directory_iterator("tests/bad_inputs")) {
    if (entry.path().extension() != ".toml") continue;
    ++cases;
    const std::string file = entry.path().string();
    const std::string expect = header(entry.path(), "expect");
    std::string args = header(entry.path(), "args");
    const fs::path report = fs::temp_directory_path() / ("enrich-bad-" + std::to_string(::getpid()) + ".json");
    if (args.empty()) args = "run {} --report '" + report.string() + "'";
    args.replace(args.find("{}"), 2, "'" + file + "'");
    INFO(file << ": enrich " << args);
    const Outcome o = run(args);
    CHECK(o.code == 2);
    CHECK(o.out.empty());
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    CHECK_MESSAGE(o.err.find(expect) != std::string::npos, "stderr: " << o.err << "expected: " << expect);
    if (expect.find("nan") == std::string::npos) CHECK(o.err.find("nan") == std::string::npos);  // unless the bad value is NaN itself
    CHECK_FALSE(fs::exists(report));
  }
  CHECK(cases >= 20);
}

TEST_CASE("a missing scene file and an unknown option are bad input too") {
  CHECK(run("run /nonexistent/scene.toml").code == 2);
  CHECK(run("run --frobnicate data/scenes/p1_m2_cubic_uniform.toml").code == 2);
  CHECK(run("").code == 2);
}

TEST_CASE("eval prints JSON with the documented keys, run writes its report atomically") {
  const Outcome o = run("eval data/scenes/p1_m2_cubic_uniform.toml --x 1/3 --x 0.5 --engine exact --derivatives 1");
  REQUIRE(o.code == 0);
  const auto j = nlohmann::json::parse(o.out);
  for (const char* key : {"engine", "p", "m", "rho", "points"}) CHECK(j.contains(key));
  CHECK(j["engine"] == "exact");
  CHECK(j["points"].size() == 2);
  for (const char* key : {"x", "element", "fe", "gram", "T", "alpha", "particles", "lemma33"})
    CHECK(j["points"][0].contains(key));
  CHECK(j["points"][0]["x"] == "1/3");
  const fs::path report = fs::temp_directory_path() / ("enrich-run-" + std::to_string(::getpid()) + ".json");
  const Outcome r = run("run data/scenes/p1_m2_cubic_uniform.toml --report '" + report.string() + "'");
  CHECK(r.code == 0);
  const auto doc = nlohmann::json::parse(slurp(report));
  CHECK(doc["summary"]["fail"] == 0);
  CHECK(doc["scenes"][0]["results"].size() > 0);
  fs::remove(report);
}

TEST_CASE("identity (3.9) with sums beyond double's range is 'partial' in double, never 'pass'") {
  // r! overflows double from r = 171: those (r, k) sums are proved in exact
  // integers but not evaluated in double, and the status says so.
  const fs::path scene = fs::temp_directory_path() / ("enrich-id39-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(scene) << "[mesh]\ndomain = [0, 1]\nelements = 2\norder = 1\n"
                          "[particles]\nspacing = \"1/4\"\ndilation = \"0.6\"\nwindow = \"cubic-spline\"\n"
                          "[enrichment]\nconsistency = 2\n"
                          "[checks]\nrun = [\"identity-3.9\"]\nengines = [\"double\", \"exact\"]\nR = 200\n";
  const fs::path report = fs::temp_directory_path() / ("enrich-id39-" + std::to_string(::getpid()) + ".json");
  const Outcome o = run("run '" + scene.string() + "' --report '" + report.string() + "'");
  CHECK(o.code == 0);
  const auto doc = nlohmann::json::parse(slurp(report));
  const auto& results = doc["scenes"][0]["results"];
  REQUIRE(results.size() == 2);
  CHECK(results[0]["engine"] == "double");
  CHECK(results[0]["status"] == "partial");
  CHECK(results[0]["details"]["overflowed"].get<long>() > 0);
  CHECK(results[1]["status"] == "pass");  // exact: nothing skipped
  CHECK(doc["summary"]["partial"] == 1);
  CHECK(doc["summary"]["pass"] == 1);
  CHECK(o.out.find("1 partial") != std::string::npos);
  fs::remove(scene);
  fs::remove(report);
}

TEST_CASE("solve --levels beyond the size limits is refused before level 0 is computed") {
  const Outcome o = run("solve data/scenes/solve/sin_p1_m2.toml --levels 20");
  CHECK(o.code == 2);
  CHECK(o.out.empty());
  CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
  CHECK(o.err.find("--levels = 20: level 19 would have 4194304 elements") != std::string::npos);
}
