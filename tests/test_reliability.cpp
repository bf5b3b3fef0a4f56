// Reliability of the `enrich` binary (issue 8): a SIGKILL in the middle of a
// report write leaves the previous file intact; the same scene gives the same
// report bytes on every run; `golden generate` refuses to replace a different
// golden file without --update; a 1 GB scene is refused before it is read.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "run_enrich.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;
using enrich::test::enrich_bin;
using enrich::test::Outcome;
using enrich::test::run;
using enrich::test::Scratch;
using enrich::test::slurp;

namespace {

void spit(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// The temporary files write_file_atomically leaves next to `target`.
std::vector<fs::path> temporaries(const fs::path& target) {
  std::vector<fs::path> out;
  const std::string prefix = "." + target.filename().string() + ".tmp.";
  for (const auto& e : fs::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  return out;
}

}  // namespace

TEST_CASE("SIGKILL in the middle of writing a report leaves the previous report intact") {
  Scratch s("kill");
  const fs::path report = s.dir / "report.json";
  const std::string previous = "{\"previous\": \"report\"}\n";
  spit(report, previous);
  const std::string scene = "data/scenes/p1_m2_cubic_uniform.toml";

  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // The writer pauses for 20 s after half the bytes (ENRICH_TEST_PAUSE_MID_WRITE).
    ::setenv("ENRICH_TEST_PAUSE_MID_WRITE", "20000", 1);
    const fs::path null = "/dev/null";
    (void)!std::freopen(null.c_str(), "w", stdout);
    (void)!std::freopen(null.c_str(), "w", stderr);
    ::execl(enrich_bin(), "enrich", "run", scene.c_str(), "--report", report.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until the temporary file holds part of the new report, then kill.
  bool mid_write = false;
  for (int i = 0; i < 1200 && !mid_write; ++i) {
    for (const auto& t : temporaries(report)) mid_write = mid_write || fs::file_size(t) > 0;
    if (!mid_write) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE_MESSAGE(mid_write, "the run never reached the middle of its report write");
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGKILL);
  CHECK(slurp(report) == previous);  // the old report, byte for byte
  const auto tmp = temporaries(report);
  REQUIRE(tmp.size() == 1);
  const std::string partial = slurp(tmp.front());
  CHECK(!partial.empty());
  CHECK_THROWS(nlohmann::json::parse(partial));  // the part written really was a part

  // Without the pause the same run replaces the report by a complete one.
  const Outcome o = run("run " + scene + " --report '" + report.string() + "'", s.dir);
  CHECK(o.code == 0);
  CHECK(nlohmann::json::parse(slurp(report))["summary"]["fail"] == 0);
}

TEST_CASE("SIGKILL at any moment of a run leaves either the old report or a whole new one") {
  Scratch s("killany");
  const fs::path report = s.dir / "report.json";
  const std::string previous = "{\"previous\": \"report\"}\n";
  const std::string scene = "data/scenes/p2_m4_quartic_graded_mesh.toml";
  for (int delay_ms : {5, 20, 60, 150, 400}) {
    spit(report, previous);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      (void)!std::freopen("/dev/null", "w", stdout);
      (void)!std::freopen("/dev/null", "w", stderr);
      ::execl(enrich_bin(), "enrich", "run", scene.c_str(), "--report", report.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    const std::string now = slurp(report);
    INFO("killed after " << delay_ms << " ms");
    if (now != previous) CHECK(nlohmann::json::parse(now).contains("summary"));
  }
}

TEST_CASE("the same scenes give the same report bytes on every run") {
  Scratch s("det");
  const std::string scenes = "data/scenes/p1_m2_cubic_uniform.toml data/scenes/p2_m3_gaussian.toml "
                             "data/scenes/p3_m5_cubic_scattered_particles.toml";
  std::string first;
  for (int i = 0; i < 3; ++i) {
    const fs::path report = s.dir / ("report" + std::to_string(i) + ".json");
    const Outcome o = run("run " + scenes + " --report '" + report.string() + "'", s.dir);
    REQUIRE(o.code == 0);
    const std::string bytes = slurp(report);
    CHECK(!bytes.empty());
    if (i == 0) first = bytes;
    CHECK(bytes == first);
  }
  // The same holds for the engine override and the printed table.
  const Outcome a = run("run " + scenes + " --engines double,exact", s.dir);
  const Outcome b = run("run " + scenes + " --engines double,exact", s.dir);
  CHECK(a.out == b.out);
}

TEST_CASE("golden generate is deterministic and never replaces a different golden file without --update") {
  Scratch s("golden");
  const std::string scene = "data/scenes/golden/p1_cubic_uniform.toml";
  const fs::path one = s.dir / "one", two = s.dir / "two";
  REQUIRE(run("golden generate " + scene + " --out '" + one.string() + "'", s.dir).code == 0);
  REQUIRE(run("golden generate " + scene + " --out '" + two.string() + "'", s.dir).code == 0);
  const fs::path json = one / "p1_cubic_uniform.json", csv = one / "p1_cubic_uniform.csv";
  REQUIRE(fs::exists(json));
  REQUIRE(fs::exists(csv));
  CHECK(slurp(json) == slurp(two / "p1_cubic_uniform.json"));
  CHECK(slurp(csv) == slurp(two / "p1_cubic_uniform.csv"));

  // Regenerating identical values over them is fine.
  CHECK(run("golden generate " + scene + " --out '" + one.string() + "'", s.dir).code == 0);

  // A committed file that differs (here: edited by hand) is left alone...
  const std::string generated = slurp(json);
  const std::string edited = generated + " ";
  spit(json, edited);
  const Outcome refused = run("golden generate " + scene + " --out '" + one.string() + "'", s.dir);
  CHECK(refused.code == 2);
  CHECK(refused.out.empty());
  CHECK(std::count(refused.err.begin(), refused.err.end(), '\n') == 1);
  CHECK(refused.err.find("p1_cubic_uniform.json") != std::string::npos);
  CHECK(refused.err.find("--update") != std::string::npos);
  CHECK(slurp(json) == edited);
  // ...unless --update says so.
  CHECK(run("golden generate " + scene + " --out '" + one.string() + "' --update", s.dir).code == 0);
  CHECK(slurp(json) == generated);
}

TEST_CASE("a 1 GB scene is refused by its size before it is read, naming the file") {
  Scratch s("huge");
  const fs::path scene = s.dir / "huge.toml";
  { std::ofstream f(scene); }
  fs::resize_file(scene, 1ull << 30);  // sparse: takes no disk space
  for (const std::string cmd : {"run", "eval"}) {
    const Outcome o = run(cmd + " '" + scene.string() + "'" + (cmd == "eval" ? " --x 0" : ""), s.dir);
    INFO(cmd << ": " << o.err);
    CHECK(o.code == 2);
    CHECK(o.out.empty());
    CHECK(o.err.find("huge.toml") != std::string::npos);
    CHECK(o.err.find("64 MiB") != std::string::npos);
  }
  // A directory given as a scene is bad input too, not a crash.
  const Outcome d = run("run '" + s.dir.string() + "'", s.dir);
  CHECK(d.code == 2);
  CHECK(d.out.empty());
  CHECK(d.err.find("not a regular file") != std::string::npos);
}
