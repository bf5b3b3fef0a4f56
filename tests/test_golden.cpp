// Golden values (issue 6): reproducible generation, each JSON naming its CSV
// by digest, checks that catch a perturbed value at its point, and `golden
// compare` on a CSV written by a separate program (golden_other_code.cpp,
// which shares no code with enrich). The pair's kill safety is tested in
// test_reliability.cpp.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "arith/errors.hpp"
#include "golden/check.hpp"
#include "golden/generate.hpp"
#include "golden/golden_file.hpp"
#include "golden/sha256.hpp"
#include "golden/ulps.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace enrich;

namespace {

// A scratch directory per process, removed at exit.
const fs::path& scratch() {
  static const struct Dir {
    fs::path path = fs::temp_directory_path() / ("enrich_test_golden_" + std::to_string(::getpid()));
    Dir() { fs::create_directories(path); }
    ~Dir() { fs::remove_all(path); }
  } dir;
  return dir.path;
}

std::string enrich_tool() {
  const char* e = std::getenv("ENRICH");
  REQUIRE_MESSAGE(e != nullptr, "ENRICH must name the enrich binary (set by ctest)");
  return e;
}

struct Run {
  int code;
  std::string out;
};

// Runs a shell command (from the repository root, where ctest starts us),
// capturing stdout and stderr.
Run run(const std::string& command) {
  const fs::path log = scratch() / "command.log";
  const int status = std::system(("( " + command + " ) > " + log.string() + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, golden::read_bytes(log.string())};
}

// `g` as a golden pair in scratch()/DIR; returns the JSON's path.
std::string write_pair(const std::string& dir, const golden::GoldenFile& g) {
  fs::create_directories(scratch() / dir);
  golden::write_golden_pair((scratch() / dir).string(), g);
  return golden::json_path((scratch() / dir).string(), g.name);
}

const char* scenes[] = {"p1_cubic_uniform",          "p2_quartic_nonuniform",     "p3_cubic_nonuniform_mesh",
                        "p4_quartic_uniform_mesh",   "mls_m1_cubic_nonuniform",   "mls_m2_quartic_nonuniform",
                        "mls_m3_cubic_nonuniform",   "mls_m4_quartic_nonuniform", "mls_m1_power_2_3",
                        "mls_m2_wendland_c4",        "mls_m3_cardinal_bspline",   "p2_wendland_c2_uniform",
                        "mls_m3_diffuse_cubic",      "mls_m2_diffuse_power_1_2",  "mls_m2_dilations_cubic",
                        "mls_m1_dilation_rule_wendland_c2", "p1_dilations_cubic", "mls_m2_target_wendland_c2",
                        "mls_m2_target_power_1_2", "mls_m2_target_derivatives_wendland_c4",
                        "mls_m2_medusa_gaussian",    "p1_gaussian_uniform",       "mls_m3_wendland_c6"};
// The point clouds' files (data/scenes/cloud/generate.py writes their scenes).
const char* cloud_scenes[] = {"cloud_2d_m1_lattice_tensor_cubic",     "cloud_2d_m2_lattice_radial_power",
                              "cloud_2d_m3_scattered_radial_power",   "cloud_2d_m2_near_circle",
                              "cloud_3d_m2_scattered_tensor_quartic", "cloud_3d_m1_lattice_radial_wendland_c2",
                              "cloud_2d_m2_scattered_radial_wendland_c4"};

}  // namespace

TEST_CASE("SHA-256 through OpenSSL matches the FIPS 180-2 test vector") {
  CHECK(golden::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(golden::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST_CASE("ulps are counted at the correctly rounded value's exponent") {
  CHECK(golden::ulp(Rational(1), 53) == Rational(1, Integer(1) << 52));
  CHECK(golden::ulp(Rational(1, 3), 53) == Rational(1, Integer(1) << 54));
  // 1 − 2^-60 rounds to 1 in double: the ulp is that of 1, not of 1/2.
  CHECK(golden::ulp(Rational(1) - Rational(1, Integer(1) << 60), 53) == Rational(1, Integer(1) << 52));
  CHECK(golden::ulp(Rational(0), 53) == 0);
  CHECK(golden::error_ulps(Rational(1, Integer(1) << 53), Rational(1), Rational(0), 53) == 0.5);
}

// Byte reproducibility is the property under test here (other codes check
// against these files, so they must not drift); the values themselves are
// judged by golden_other_code, a separate program, and by reference_shapes.
TEST_CASE("regenerating the catalogue reproduces the committed files byte for byte") {
  std::vector<std::string> names(std::begin(scenes), std::end(scenes));
  names.insert(names.end(), std::begin(cloud_scenes), std::end(cloud_scenes));
  for (const std::string& name : names) {
    CAPTURE(name);
    const auto r = run(enrich_tool() + " golden generate data/scenes/golden/" + std::string(name) +
                       ".toml --out " + scratch().string());
    REQUIRE(r.code == 0);
    for (const char* ext : {".json", ".csv"}) {
      CAPTURE(ext);
      CHECK(golden::read_bytes((scratch() / (std::string(name) + ext)).string()) ==
            golden::read_bytes("data/golden/" + std::string(name) + ext));
    }
  }
}

TEST_CASE("each committed golden JSON records the SHA-256 of the CSV beside it") {
  for (const char* name : scenes) {
    CAPTURE(name);
    const std::string base = "data/golden/" + std::string(name);
    const auto doc = nlohmann::json::parse(golden::read_bytes(base + ".json"));
    CHECK(doc["format"] == "enrich-golden-2");
    CHECK(doc["csv_sha256"] == golden::sha256_hex(golden::read_bytes(base + ".csv")));
  }
}

TEST_CASE("the committed catalogue covers p = 1..4, every window family and orders up to 2") {
  std::set<int> orders, derivatives;
  std::set<std::string> windows;
  long values = 0;
  for (const char* name : scenes) {
    const auto g = golden::read_golden("data/golden/" + std::string(name) + ".json");
    orders.insert(g.problem["p"].get<int>());
    derivatives.insert(g.problem["derivatives"].get<int>());
    windows.insert(g.problem["window"].get<std::string>());
    // Boundary points a and b are in every scene.
    CHECK(g.points.front().x == parse_rational(g.problem["vertices"].front().get<std::string>()));
    CHECK(g.points.back().x == parse_rational(g.problem["vertices"].back().get<std::string>()));
    for (const auto& p : g.points) values += static_cast<long>(p.values.size());
  }
  CHECK(orders == std::set<int>{1, 2, 3, 4});
  CHECK(windows == std::set<std::string>{"cubic-spline", "quartic-spline", "wendland-c2", "wendland-c4", "wendland-c6",
                                         "power(2,3)", "power(1,2)", "piecewise(1/2:1,0,-6,6;1:2,-6,6,-2)", "gaussian",
                                         "gaussian(decay=2,cut)"});
  CHECK(derivatives.count(2) == 1);
  CHECK(values > 2000);
}

// The MLS files (issue 15): plain MLS shape functions ([enrichment] mode =
// "mls"), p-independent, m = 1..4, both splines, non-uniform particles, K ≤ 2.
// Read from the committed files alone, their exact values must reproduce every
// degree ≤ m with its derivatives, Σ_j N_j^(k)(x) (x_j − x)^r = k! δ_rk, carry
// T = P(0) (the T entries 1 at r = k = 0, else 0) and no FE part; where the
// file holds diffuse operator coefficients (issue 32), they reproduce the
// derivatives too, Σ_j c_j^(k)(x) (x_j − x)^r = k! δ_rk, for every k ≤ D.
TEST_CASE("the MLS golden files cover m = 1..4 and reproduce degree m exactly") {
  std::set<int> ms;
  std::set<std::string> windows;
  int with_diffuse = 0;
  for (const char* name : scenes) {
    if (std::string(name).rfind("mls_", 0) != 0) continue;
    CAPTURE(name);
    const auto g = golden::read_golden("data/golden/" + std::string(name) + ".json");
    REQUIRE(g.problem["mode"] == "mls");
    const int m = g.problem["m"].get<int>(), K = g.problem["derivatives"].get<int>();
    const int D = g.problem.value("diffuse", -1);
    with_diffuse += D >= 0;
    // A file of MPFR reference values (the Gaussian) reproduces within its
    // stated error, summed over the terms (|x_j − x| ≤ 1, at most 11 of them).
    const Rational tolerance = g.problem.contains("reference")
                                   ? Rational(40) * *parse_rational(g.problem["reference"]["error"].get<std::string>())
                                   : Rational(0);
    ms.insert(m);
    windows.insert(g.problem["window"].get<std::string>());
    std::vector<Rational> xj;
    for (const auto& v : g.problem["particles"]) xj.push_back(*parse_rational(v.get<std::string>()));
    std::set<Rational> gaps;
    for (std::size_t j = 1; j < xj.size(); ++j) gaps.insert(xj[j] - xj[j - 1]);
    CHECK(gaps.size() > 1);  // non-uniform particles
    for (const auto& pt : g.points) {
      CAPTURE(rational_string(pt.x));
      // sums[r][k] = Σ_j N_j^(k) (x_j − x)^r
      std::vector<std::vector<Rational>> sums(static_cast<std::size_t>(m + 1), std::vector<Rational>(K + 1, Rational(0)));
      std::vector<std::vector<Rational>> diffuse(static_cast<std::size_t>(m + 1),
                                                 std::vector<Rational>(static_cast<std::size_t>(D + 1), Rational(0)));
      int t_entries = 0, n_entries = 0, c_entries = 0;
      for (const auto& v : pt.values) {
        CHECK(v.quantity != "N_h");
        CHECK(v.quantity != "S");
        if (v.quantity == "T") {
          ++t_entries;
          CHECK(v.exact == Rational(v.indices[0] == 0 && v.indices[1] == 0 ? 1 : 0));
        }
        if (v.quantity != "N_rho" && v.quantity != "diffuse") continue;
        auto& into = v.quantity == "N_rho" ? sums : diffuse;
        ++(v.quantity == "N_rho" ? n_entries : c_entries);
        Rational w(1);
        for (int r = 0; r <= m; ++r, w *= xj[static_cast<std::size_t>(v.indices[0])] - pt.x)
          into[static_cast<std::size_t>(r)][static_cast<std::size_t>(v.indices[1])] += w * v.exact;
      }
      CHECK(t_entries == (m + 1) * (K + 1));
      CHECK(n_entries > 0);
      CHECK((c_entries > 0) == (D >= 0));
      const int factorial[] = {1, 1, 2, 6, 24};
      for (int r = 0; r <= m; ++r) {
        CAPTURE(r);
        for (int k = 0; k <= K; ++k) {
          CAPTURE(k);
          CHECK(abs(Rational(sums[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)] - (r == k ? factorial[k] : 0))) <=
                tolerance);
        }
        for (int k = 0; k <= D; ++k) {
          CAPTURE(k);
          CHECK(abs(Rational(diffuse[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)] - (r == k ? factorial[k] : 0))) <=
                tolerance);
        }
      }
    }
  }
  CHECK(ms == std::set<int>{1, 2, 3, 4});
  CHECK(windows == std::set<std::string>{"cubic-spline", "quartic-spline", "wendland-c2", "wendland-c4", "wendland-c6",
                                         "power(2,3)", "power(1,2)", "piecewise(1/2:1,0,-6,6;1:2,-6,6,-2)",
                                         "gaussian(decay=2,cut)"});
  CHECK(with_diffuse == 6);
}

// A file of MPFR reference values (a Gaussian window): each value is within
// its stated error 10^-48 (1 + |v|) of the true one, and check and compare
// add that error to every allowance. In MPFR-256 (allowances near 10^-70) a
// value moved by 5·10^-50 therefore still passes and one moved by 10^-45
// fails; the exact engine cannot evaluate the window and refuses the file.
TEST_CASE("a golden file of MPFR reference values is checked within its stated error") {
  const std::string golden = "data/golden/mls_m2_medusa_gaussian.json";
  const auto g = golden::read_golden(golden);
  REQUIRE(g.problem.contains("reference"));
  CHECK(g.problem["reference"]["error"] == "1/1000000000000000000000000000000000000000000000000");
  CHECK_FALSE(golden::holds_exact_values(golden));
  CHECK(golden::holds_exact_values("data/golden/p2_quartic_nonuniform.json"));
  for (const char* engine : {"double", "mpfr:256"}) {
    CAPTURE(engine);
    CHECK_FALSE(golden::check_golden(golden, *EngineSpec::parse(engine)).failed());
  }
  CHECK_THROWS_AS(golden::check_golden(golden, *EngineSpec::parse("exact")), BadInput);
  // Over the catalogue the exact engine lists the two reference files as not checked, never as passed.
  const auto catalogue = run(enrich_tool() + " golden check --engine exact");
  CHECK(catalogue.code == 0);
  CHECK(catalogue.out.find("golden data/golden/mls_m2_medusa_gaussian.json: NOT CHECKED in exact") != std::string::npos);
  CHECK(catalogue.out.find("golden data/golden/p1_gaussian_uniform.json: NOT CHECKED in exact") != std::string::npos);
  CHECK(catalogue.out.find("golden data/golden/cloud_2d_m2_scattered_radial_wendland_c4.json: NOT CHECKED in exact") !=
        std::string::npos);
  CHECK(catalogue.out.find(", 4 not checked: all values within their allowances") != std::string::npos);
  auto moved = [&](const Rational& by) {
    auto h = g;
    for (auto& v : h.points[2].values)
      if (v.quantity == "diffuse" && v.indices == std::vector<int>{4, 1}) {
        v.exact += by * (1 + abs(v.exact));
        v.rounded = round_to_double(v.exact);
      }
    return golden::check_golden(write_pair("moved", h), *EngineSpec::parse("mpfr:256"));
  };
  Rational tiny(5), large(1);
  for (int i = 0; i < 50; ++i) tiny /= 10;
  for (int i = 0; i < 45; ++i) large /= 10;
  CHECK_FALSE(moved(tiny).failed());
  const auto out = moved(large);
  CHECK(out.failed());
  CHECK(out.exceeded() == 1);
}

TEST_CASE("golden check passes in double, MPFR and exact, and catches a perturbed value at its point") {
  const std::string golden = "data/golden/p2_quartic_nonuniform.json";
  for (const char* engine : {"double", "mpfr:128", "exact"}) {
    CAPTURE(engine);
    const auto out = golden::check_golden(golden, *EngineSpec::parse(engine));
    CHECK_FALSE(out.failed());
    CHECK(out.values.size() == 564);
  }

  // One N_j^ρ value moved by one part in 10^9, its double column kept consistent.
  auto g = golden::read_golden(golden);
  bool done = false;
  for (auto& pt : g.points)
    for (auto& v : pt.values)
      if (!done && pt.x == Rational(11, 32) && v.quantity == "N_rho" && v.indices == std::vector<int>{3, 1}) {
        v.exact += v.exact / 1000000000;
        v.rounded = round_to_double(v.exact);
        done = true;
      }
  REQUIRE(done);
  const std::string perturbed = write_pair("perturbed", g);
  for (const char* engine : {"double", "mpfr:128", "exact"}) {
    CAPTURE(engine);
    const std::string report = (scratch() / "check.json").string();
    const auto r = run(enrich_tool() + " golden check " + perturbed + " --engine " + engine + " --report " + report);
    CAPTURE(r.out);
    CHECK(r.code == 1);
    CHECK(r.out.find("EXCEEDED x=11/32 N_rho 3;1") != std::string::npos);
    CHECK(r.out.find("1 over their allowance") != std::string::npos);
    // The same in the JSON report: the file fails, one value named, exactly.
    const auto doc = nlohmann::json::parse(golden::read_bytes(report));
    CHECK(doc["result"] == "fail");
    REQUIRE(doc["files"].size() == 1);
    const auto& f = doc["files"][0];
    CHECK(f["compared"] == 564);
    REQUIRE(f["exceeded"].size() == 1);
    CHECK(f["exceeded"][0]["x"] == "11/32");
    CHECK(f["exceeded"][0]["quantity"] == "N_rho");
    CHECK(f["exceeded"][0]["indices"] == "3;1");
    long rows = 0, exceeded = 0;
    for (const auto& q : f["quantities"]) rows += q["values"].get<long>(), exceeded += q["exceeded"].get<long>();
    CHECK(rows == 564);
    CHECK(exceeded == 1);
  }

  // A hand edit of the double column alone is named too.
  g = golden::read_golden(golden);
  g.points[2].values[0].rounded = std::nextafter(g.points[2].values[0].rounded, 2.0);
  write_pair("perturbed", g);
  const auto r = run(enrich_tool() + " golden check " + perturbed + " --engine exact");
  CHECK(r.code == 1);
  CHECK(r.out.find("PROBLEM x=11/32 N_h") != std::string::npos);
}

// The point clouds' files: x a vector, every engine within its allowances,
// a moved value caught at its point in check and compare, another code's x
// written as doubles matched, and a positions CSV that changed refused.
TEST_CASE("point clouds' golden files: check in every engine, compare, and a changed positions CSV") {
  for (const char* name : cloud_scenes) {
    CAPTURE(name);
    const std::string golden = "data/golden/" + std::string(name) + ".json";
    for (const char* engine : {"double", "long-double", "mpfr:128", "exact"}) {
      CAPTURE(engine);
      if (std::string(engine) == "exact" && !golden::holds_exact_values(golden)) continue;
      const auto out = golden::check_golden(golden, *EngineSpec::parse(engine));
      CHECK_FALSE(out.failed());
      CHECK(out.compared() > 300);
    }
  }
  const std::string golden = "data/golden/cloud_2d_m2_lattice_radial_power.json";
  auto g = golden::read_golden(golden);
  REQUIRE(g.points[1].coords == std::vector<Rational>{Rational(1, 2), Rational(1, 2)});
  // ∂N_12/∂x at (1/2, 1/2) moved by one part in 10^9.
  bool done = false;
  for (auto& v : g.points[1].values)
    if (v.quantity == "N_rho" && v.indices == std::vector<int>{12, 1, 0}) {
      v.exact += Rational(1, 1000000000) * (1 + abs(v.exact));
      v.rounded = round_to_double(v.exact);
      done = true;
    }
  REQUIRE(done);
  const std::string moved = write_pair("cloud_moved", g);
  for (const char* engine : {"double", "exact"}) {
    const auto r = run(enrich_tool() + " golden check " + moved + " --engine " + engine);
    CAPTURE(r.out);
    CHECK(r.code == 1);
    CHECK(r.out.find("EXCEEDED x=1/2;1/2 N_rho 12;1;0") != std::string::npos);
    CHECK(r.out.find("1 over their allowance") != std::string::npos);
  }
  // Another code's CSV: the golden doubles with x as decimals, then one value moved.
  std::string rows = std::string(golden::csv_header) + "\n";
  const auto ref = golden::read_golden(golden);
  for (const auto& pt : ref.points)
    for (const auto& v : pt.values)
      rows += ref.name + "," + golden::double_text(round_to_double(pt.coords[0])) + ";" +
              golden::double_text(round_to_double(pt.coords[1])) + "," + v.quantity + "," +
              golden::indices_text(v.indices) + ",," + golden::double_text(v.rounded) + "\n";
  const std::string csv = (scratch() / "cloud_theirs.csv").string();
  std::ofstream(csv) << rows;
  const auto ok = run(enrich_tool() + " golden compare " + golden + " " + csv);
  CAPTURE(ok.out);
  CHECK(ok.code == 0);
  CHECK(ok.out.find("909 values compared, 0 over their allowance") != std::string::npos);
  const auto bad = run(enrich_tool() + " golden compare " + moved + " " + csv);
  CHECK(bad.code == 1);
  CHECK(bad.out.find("EXCEEDED x=1/2;1/2 N_rho 12;1;0") != std::string::npos);

  // A particle exactly on the support's edge (z = (4/10 − 3/10)/(1/10) = 1,
  // w = 0) that double's support test leaves out (z rounds to 1 + 2^-52):
  // its golden values are 0, and so are the engine's: no problem.
  const fs::path edge = scratch() / "cloud_edge";
  fs::create_directories(edge);
  std::ofstream((edge / "cloud_edge.toml").string())
      << "[cloud]\ndimension = 2\npositions = [[\"3/10\", \"0\"], [\"4/10\", \"0\"], [\"45/100\", \"0\"], [\"4/10\", \"5/100\"]]\n"
         "dilation = \"1/10\"\nwindow = \"power\"\nform = \"radial\"\n\n[window]\nexponents = [2, 3]\n\n"
         "[enrichment]\nconsistency = 1\n\n[sample]\npoints = [[\"4/10\", \"0\"]]\nderivatives = 1\n";
  REQUIRE(run(enrich_tool() + " golden generate " + (edge / "cloud_edge.toml").string() + " --out " + edge.string()).code == 0);
  const auto edge_golden = golden::read_golden((edge / "cloud_edge.json").string());
  long edge_values = 0;
  for (const auto& v : edge_golden.points[0].values)
    if (v.quantity == "N_rho" && v.indices[0] == 0) {
      CHECK(v.exact == 0);
      ++edge_values;
    }
  CHECK(edge_values == 3);
  const auto edge_check = run(enrich_tool() + " golden check " + (edge / "cloud_edge.json").string());
  CAPTURE(edge_check.out);
  CHECK(edge_check.code == 0);
  CHECK(edge_check.out.find("0 problem(s)") != std::string::npos);

  // The 3D file's particles come from a CSV beside its scene: a changed CSV
  // (the scene's own bytes unchanged) is refused, naming the particles.
  const fs::path dir = scratch() / "cloud_csv";
  fs::create_directories(dir);
  fs::copy_file("data/scenes/golden/cloud_3d_m2_scattered_tensor_quartic.toml", dir / "cloud_3d_m2_scattered_tensor_quartic.toml",
                fs::copy_options::overwrite_existing);
  std::string positions = golden::read_bytes("data/scenes/golden/cloud_3d_40.csv");
  positions.replace(positions.rfind("\n", positions.size() - 2) + 1, std::string::npos, "1/2,1/2,1/3\n");
  std::ofstream((dir / "cloud_3d_40.csv").string()) << positions;
  auto g3 = golden::read_golden("data/golden/cloud_3d_m2_scattered_tensor_quartic.json");
  g3.scene = (dir / "cloud_3d_m2_scattered_tensor_quartic.toml").string();
  const std::string stale = write_pair("cloud_stale", g3);
  const auto r = run(enrich_tool() + " golden check " + stale);
  CAPTURE(r.out);
  CHECK(r.code == 2);
  CHECK(r.out.find("problem.particles") != std::string::npos);
}

TEST_CASE("a golden file whose scene has changed is refused with exit 2") {
  auto g = golden::read_golden("data/golden/p1_cubic_uniform.json");
  g.scene_sha256 = std::string(64, '0');
  const std::string stale = write_pair("stale", g);
  const auto r = run(enrich_tool() + " golden check " + stale);
  CHECK(r.code == 2);
  CHECK(r.out.find("has changed since the golden file was made") != std::string::npos);
}

TEST_CASE("golden compare judges a CSV written by a separate program") {
  for (const char* name : scenes) {
    CAPTURE(name);
    const std::string golden = "data/golden/" + std::string(name) + ".json";
    const std::string csv = (scratch() / "theirs.csv").string();
    REQUIRE(run(std::string(GOLDEN_OTHER_CODE) + " " + golden + " > " + csv).code == 0);
    const std::string report = (scratch() / "compare.json").string();
    const auto ok = run(enrich_tool() + " golden compare " + golden + " " + csv + " --report " + report);
    CAPTURE(ok.out);
    CHECK(ok.code == 0);
    CHECK(ok.out.find("result: pass") != std::string::npos);
    const auto doc = nlohmann::json::parse(golden::read_bytes(report));
    CHECK(doc["command"] == "golden compare");
    CHECK(doc["result"] == "pass");
    CHECK(doc["exceeded"].empty());
    CHECK(doc["compared"].get<long>() > 200);

    REQUIRE(run(std::string(GOLDEN_OTHER_CODE) + " " + golden + " --perturb > " + csv).code == 0);
    const auto bad = run(enrich_tool() + " golden compare " + golden + " " + csv);
    CAPTURE(bad.out);
    CHECK(bad.code == 1);
    // The other program perturbs the second particle it lists at the second point.
    const auto g = golden::read_golden(golden);
    CHECK(bad.out.find("EXCEEDED x=" + rational_string(g.points[1].x) + " N_rho") != std::string::npos);
  }
}
