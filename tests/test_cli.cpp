// The `enrich` binary: the bad-input catalogue in tests/bad_inputs/ (exit 2,
// one line on stderr naming field and value, nothing on stdout, no file
// written) and a successful run.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "run_enrich.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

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
  // Each case asks for every file its command can write (run and prove:
  // --report; solve and converge: --report, --csv and --plot into an empty directory; eval
  // writes only stdout), so "writes nothing" is asserted of real requests.
  const std::map<std::string, std::string> outputs{
      {"run", " --report {r}"}, {"prove", " --report {r}"}, {"solve", " --report {r} --csv {c} --plot {p}"},
      {"converge", " --report {r} --csv {c} --plot {p}"}, {"eval", ""}, {"audit", " --report {r} --plot {p}"}};
  int cases = 0;
  for (const auto& entry : fs::directory_iterator("tests/bad_inputs")) {
    if (entry.path().extension() != ".toml") continue;
    ++cases;
    const std::string file = entry.path().string();
    const std::string expect = header(entry.path(), "expect");
    std::string args = header(entry.path(), "args");
    if (args.empty()) args = "run {}";
    const std::string command = args.substr(0, args.find(' '));
    REQUIRE_MESSAGE(outputs.count(command), file << ": no outputs known for command '" << command << "'");
    const enrich::test::Scratch s("bad-input");
    const fs::path plot = s.dir / "plot";
    fs::create_directory(plot);
    std::string extra = outputs.at(command);
    const std::pair<std::string, fs::path> files[] = {{"{r}", s.dir / "report.json"}, {"{c}", s.dir / "levels.csv"}, {"{p}", plot}};
    for (const auto& [key, path] : files)
      if (const auto at = extra.find(key); at != std::string::npos) extra.replace(at, 3, "'" + path.string() + "'");
    args.replace(args.find("{}"), 2, "'" + file + "'");
    args += extra;
    INFO(file << ": enrich " << args);
    const Outcome o = run(args);
    CHECK(o.code == 2);
    CHECK(o.out.empty());
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    CHECK_MESSAGE(o.err.find(expect) != std::string::npos, "stderr: " << o.err << "expected: " << expect);
    if (expect.find("nan") == std::string::npos) CHECK(o.err.find("nan") == std::string::npos);  // unless the bad value is NaN itself
    std::vector<std::string> written;
    for (const auto& f : fs::recursive_directory_iterator(s.dir))
      if (f.path() != plot) written.push_back(f.path().filename().string());
    CHECK_MESSAGE(written.empty(), "wrote " << written.size() << " file(s), the first " << (written.empty() ? "" : written[0]));
  }
  CHECK(cases >= 20);
}

TEST_CASE("a missing scene file and an unknown option are bad input too") {
  CHECK(run("run /nonexistent/scene.toml").code == 2);
  CHECK(run("run --frobnicate data/scenes/p1_m2_cubic_uniform.toml").code == 2);
  CHECK(run("").code == 2);
}

TEST_CASE("command-line habits: --version, usage on a bare call, the nearest name for a typo") {
  const Outcome v = run("--version");
  CHECK(v.code == 0);
  CHECK(v.out == "enrich 0.1.0\n");
  const Outcome bare = run("");
  CHECK(bare.code == 2);
  CHECK(bare.out.empty());
  CHECK(bare.err.find("Subcommands:") != std::string::npos);
  CHECK(bare.err.find("converge-engines") != std::string::npos);
  const Outcome runn = run("runn data/scenes/p1_m2_cubic_uniform.toml");
  CHECK(runn.code == 2);
  CHECK(runn.err == "enrich: unknown command 'runn'; did you mean 'run'? (enrich --help lists the commands)\n");
  CHECK(run("golden chek").err.find("unknown command 'chek'; did you mean 'check'?") != std::string::npos);
  CHECK(run("audti x.toml").err.find("did you mean 'audit'?") != std::string::npos);
  const Outcome opt = run("run data/scenes/p1_m2_cubic_uniform.toml --enignes double");
  CHECK(opt.code == 2);
  CHECK(opt.err == "enrich: unknown option --enignes for 'enrich run'; did you mean --engines?\n");
  CHECK(run("golden check --engin=double").err.find("for 'enrich golden check'; did you mean --engine?") !=
        std::string::npos);
  // Nothing near: the unknown word is named without a guess.
  CHECK(run("frobnicate").err == "enrich: unknown command 'frobnicate' (enrich --help lists the commands)\n");
  // --help beside an unknown command is refused too, not answered with the top-level help.
  const Outcome help = run("frobnicate --help");
  CHECK(help.code == 2);
  CHECK(help.out.empty());
  CHECK(help.err == "enrich: unknown command 'frobnicate' (enrich --help lists the commands)\n");
  CHECK(run("golden chek --help").err.find("unknown command 'chek'; did you mean 'check'?") != std::string::npos);
  const Outcome known = run("golden check --help");
  CHECK(known.code == 0);
  CHECK(known.out.find("--engine") != std::string::npos);
  CHECK(run("--help").code == 0);
  // A parse error that is not a typo keeps CLI11's text.
  CHECK(run("eval data/scenes/p1_m2_cubic_uniform.toml --x").err.find("--x") != std::string::npos);
}

TEST_CASE("a scene without checks.run runs every check its sample allows, and says so") {
  const enrich::test::Scratch s("nochecks");
  const fs::path scene = s.dir / "nochecks.toml";
  std::ofstream(scene) << "[mesh]\ndomain = [0, 1]\nelements = 4\norder = 1\n"
                          "[particles]\nspacing = \"1/8\"\ndilation = \"3/8\"\nwindow = \"cubic-spline\"\n"
                          "[enrichment]\nconsistency = 2\n[sample]\nper_element = 2\n";
  const Outcome o = run("run '" + scene.string() + "' --report '" + (s.dir / "r.json").string() + "'");
  CHECK(o.code == 0);
  CHECK(o.out.find("note: the scene lists no checks.run: running every check its sample allows") != std::string::npos);
  const auto doc = nlohmann::json::parse(slurp(s.dir / "r.json"));
  CHECK(doc["scenes"][0]["checks_by_default"] == true);
  CHECK(doc["scenes"][0]["results"].size() == 6);  // every known check, one engine
  CHECK(doc["summary"]["fail"] == 0);
}

TEST_CASE("converge without a stated order says so instead of 'met'") {
  // atan50 is not among both.toml's expected_targets: nothing is judged.
  const Outcome none = run("converge data/scenes/converge/both.toml --levels 3 --target atan50 --quiet");
  CHECK(none.code == 0);
  CHECK(none.out.find("no order is stated (converge.expected): the fitted orders are not judged") != std::string::npos);
  CHECK(none.out.find("is met") == std::string::npos);
  const Outcome some = run("converge data/scenes/converge/both.toml --levels 3 --target sin --quiet");
  CHECK(some.out.find("every stated order (2) is met within ±0.2") != std::string::npos);
}

TEST_CASE("audit shows progress per scene on stderr, and --quiet silences it") {
  const Outcome loud = run("audit data/scenes/p1_m2_cubic_uniform.toml --samples 1");
  CHECK(loud.code == 0);
  CHECK(loud.err.rfind("audit 1/1: data/scenes/p1_m2_cubic_uniform.toml ... ", 0) == 0);
  CHECK(loud.err.find(" points, ") != std::string::npos);
  const Outcome quiet = run("audit data/scenes/p1_m2_cubic_uniform.toml --samples 1 --quiet");
  CHECK(quiet.code == 0);
  CHECK(quiet.err.empty());
  CHECK(quiet.out == loud.out);
}

TEST_CASE("run shows progress per scene on stderr for several scenes, and --quiet silences it") {
  const std::string two = "run data/scenes/p1_m2_cubic_uniform.toml data/scenes/p1_m3_cubic_uniform.toml";
  const Outcome loud = run(two);
  CHECK(loud.code == 0);
  CHECK(loud.err.rfind("run 1/2: data/scenes/p1_m2_cubic_uniform.toml ... ", 0) == 0);
  CHECK(loud.err.find("run 2/2: data/scenes/p1_m3_cubic_uniform.toml ... ") != std::string::npos);
  CHECK(loud.err.find(" check result(s), ") != std::string::npos);
  const Outcome quiet = run(two + " --quiet");
  CHECK(quiet.code == 0);
  CHECK(quiet.err.empty());
  CHECK(quiet.out == loud.out);
  const Outcome one = run("run data/scenes/p1_m2_cubic_uniform.toml");  // one scene: no progress line
  CHECK(one.err.empty());
}

TEST_CASE("eval --grid A:B:N gives N exact equispaced points, after any --x") {
  const Outcome o = run("eval data/scenes/p1_m2_cubic_uniform.toml --x 1/3 --grid 0:1:5 --engine exact");
  REQUIRE(o.code == 0);
  const auto j = nlohmann::json::parse(o.out);
  std::vector<std::string> xs;
  for (const auto& p : j["points"]) xs.push_back(p["x"]);
  CHECK(xs == std::vector<std::string>{"1/3", "0", "1/4", "1/2", "3/4", "1"});
}

TEST_CASE("plot draws N_i^h and N_j^rho with their derivatives, one PNG per order") {
  const enrich::test::Scratch s("plot");
  const fs::path dir = s.dir / "shapes";
  const Outcome o = run("plot data/scenes/p1_m2_cubic_uniform.toml --out '" + dir.string() + "' --derivatives 1 --per-element 16");
  INFO(o.err);
  REQUIRE(o.code == 0);
  CHECK(o.out == "wrote " + (dir / "p1_m2_cubic_uniform_shapes_k0.png").string() + "\nwrote " +
                     (dir / "p1_m2_cubic_uniform_shapes_k1.png").string() + "\n");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"p1_m2_cubic_uniform_shapes.gp", "p1_m2_cubic_uniform_shapes_k0.png",
                                          "p1_m2_cubic_uniform_shapes_k1.png"});
  CHECK(slurp(dir / "p1_m2_cubic_uniform_shapes_k1.png").substr(1, 3) == "PNG");
  // The script holds the data: 9 FE nodes and 9 particles (p = 1, 8 elements,
  // spacing 1/8), 16 points per element and b.
  const std::string gp = slurp(dir / "p1_m2_cubic_uniform_shapes.gp");
  CHECK(gp.find("plot for [c=2:10] $fe0") != std::string::npos);
  CHECK(gp.find("plot for [c=2:10] $rho1") != std::string::npos);
  const Outcome bad = run("plot data/scenes/p1_m2_cubic_uniform.toml --out '" + dir.string() + "' --per-element 0");
  CHECK(bad.code == 2);
  CHECK(bad.err == "enrich: bad input: --per-element = 0: must be between 1 and 10000\n");
}

TEST_CASE("plot on a 2D cloud: one N_j and the condition of M(x), singular points blank; a 3D cloud refused") {
  const enrich::test::Scratch s("cloud-plot");
  const fs::path dir = s.dir / "cloud";
  const Outcome o = run("plot data/scenes/cloud/lattice_2d_m1_wendland.toml --out '" + dir.string() + "' --per-axis 9");
  INFO(o.err);
  REQUIRE(o.code == 0);
  CHECK(o.out == "wrote " + (dir / "lattice_2d_m1_wendland_shape.png").string() + "\nwrote " +
                     (dir / "lattice_2d_m1_wendland_kappa.png").string() + "\n");
  CHECK(slurp(dir / "lattice_2d_m1_wendland_kappa.png").substr(1, 3) == "PNG");
  // 9 × 9 points on [0, 1]²: the lattice's own points (spacing 1/8 hits every
  // particle, where only itself weighs) are blank ('?'); the drawn particle is
  // number 12, (1/2, 1/2), the one nearest the centre.
  const std::string gp = slurp(dir / "lattice_2d_m1_wendland_cloud.gp");
  CHECK(gp.find("0.5 0.5 ?\n") != std::string::npos);
  CHECK(gp.find("N_{12}") != std::string::npos);
  const Outcome three = run("plot data/scenes/cloud/scattered_3d_m2_tensor.toml --out '" + dir.string() + "'");
  CHECK(three.code == 2);
  CHECK(three.err.find("cloud.dimension = 3: plot draws 2D clouds") != std::string::npos);
  CHECK(run("plot data/scenes/cloud/lattice_2d_m1_wendland.toml --out '" + dir.string() + "' --particle 25").code == 2);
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

TEST_CASE("written files honour the umask: 0644 under 022, 0600 under 077") {
  const enrich::test::Scratch s("umask");
  for (const auto& umask_case : {std::pair{"022", fs::perms(0644)}, std::pair{"077", fs::perms(0600)}}) {
    const std::string mask = umask_case.first;  // not a structured binding: clang 14 cannot capture one in INFO
    const fs::perms expected = umask_case.second;
    INFO("umask " << mask);
    const fs::path report = s.dir / ("report-" + mask + ".json");
    const std::string cmd = "umask " + mask + " && '" + enrich::test::enrich_bin() +
                            "' run data/scenes/p1_m2_cubic_uniform.toml --report '" + report.string() + "' > /dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK((fs::status(report).permissions() & fs::perms::all) == expected);
  }
}

TEST_CASE("converge-engines on a stiff scene: the double engine certified, double's plain arithmetic not") {
  // engines_stiff.toml (κ∞(M) ≈ 1e13), 6 points: the double engine widens every
  // point (long double, float128) and is within 29 ε of the exact engine;
  // the plain row, the batch without its bound, is off by 3.9e-8 (measured).
  const enrich::test::Scratch s("cost-stiff");
  auto o = run("converge-engines data/scenes/converge/engines_stiff.toml --points 6 --repeats 1 --quiet --report '" +
                   (s.dir / "e.json").string() + "'",
               s.dir);
  REQUIRE(o.code == 0);
  const auto doc = nlohmann::json::parse(slurp(s.dir / "e.json"));
  REQUIRE(doc["rows"].size() == 8);
  REQUIRE(doc["rows"][1]["engine"] == "double-plain");
  const double eps = std::numeric_limits<double>::epsilon();
  CHECK(doc["rows"][0]["N_forward_error"].get<double>() <= 32 * eps);
  CHECK(doc["rows"][1]["N_forward_error"].get<double>() >= 1e-8);
}

TEST_CASE("converge-engines and converge-cost write their tables as JSON with --report") {
  const enrich::test::Scratch s("cost-json");
  auto o = run("converge-engines data/scenes/p1_m2_cubic_uniform.toml --points 2 --repeats 1 --quiet --report '" +
                   (s.dir / "e.json").string() + "'",
               s.dir);
  REQUIRE(o.code == 0);
  auto doc = nlohmann::json::parse(slurp(s.dir / "e.json"));
  REQUIRE(doc["rows"].size() == 8);  // double, double-plain, long double, MPFR 64/128/256/512, exact
  CHECK(doc["rows"][0]["engine"] == "double");
  CHECK(doc["rows"][1]["engine"] == "double-plain");
  // A benign scene: the double engine keeps double's own values, so the plain row's errors are its errors.
  CHECK(doc["rows"][1]["N_forward_error"] == doc["rows"][0]["N_forward_error"]);
  CHECK(doc["rows"][1]["alpha_forward_error"] == doc["rows"][0]["alpha_forward_error"]);
  CHECK(doc["rows"][7]["engine"] == "exact");
  CHECK(doc["rows"][7]["N_forward_error"] == 0);  // the exact engine is the reference
  o = run("converge-cost data/scenes/converge/both.toml --levels 2 --repeats 1 --quiet --report '" +
              (s.dir / "c.json").string() + "'",
          s.dir);
  REQUIRE(o.code == 0);
  doc = nlohmann::json::parse(slurp(s.dir / "c.json"));
  REQUIRE(doc["rows"].size() == 12);  // 3 methods × 2 targets (sin, atan50) × 2 levels
  CHECK(doc["rows"][0]["method"] == "fe-p");
  CHECK(doc["rows"][0]["error"].size() == 2);  // k = 0, 1
}
