// Reliability of the `enrich` binary (issues 8 and 11): a SIGKILL at any
// moment of a run, in the middle of its report write included, leaves the
// previous file or the whole new one, and the next write removes the killed
// writer's temporary; the rename is made durable by an fsync of the
// directory; gnuplot failures are exit 3 and leave no partial PNG; a golden
// JSON/CSV pair interrupted between its renames is completed or refused by
// the next reader, never used mismatched; the same scene gives the same
// report bytes on every run; `golden generate` refuses to replace a different
// golden file without --update; a 1 GB scene is refused before it is read.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "arith/errors.hpp"
#include "golden/golden_file.hpp"
#include "run_enrich.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <utility>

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

// The temporary files write_file_atomically leaves next to `target`
// (.NAME.tmp.PID.XXXXXX); with `pid`, only that writer's.
std::vector<fs::path> temporaries(const fs::path& target, pid_t pid = 0) {
  std::vector<fs::path> out;
  const std::string name = target.filename().string();
  std::string prefix = "." + name + ".tmp.";
  if (pid) prefix += std::to_string(pid) + ".";
  for (const auto& e : fs::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  return out;
}

// Every file in `dir` whose name holds ".tmp." or ".pending." (left by an
// interrupted writer).
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos || name.find(".pending.") != std::string::npos) out.push_back(name);
  }
  return out;
}

using Env = std::vector<std::pair<std::string, std::string>>;

// Starts `enrich ARGS` with `env` added, its output discarded.
pid_t start_enrich(const std::vector<std::string>& args, const Env& env = {}) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    for (const auto& [name, value] : env) ::setenv(name.c_str(), value.c_str(), 1);
    (void)!std::freopen("/dev/null", "w", stdout);
    (void)!std::freopen("/dev/null", "w", stderr);
    std::vector<char*> argv{const_cast<char*>("enrich")};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(enrich_bin(), argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Waits until `ready()` holds (polling every 20 ms, at most 60 s), then
// SIGKILLs `pid`; returns whether it was ready and the wait status.
template <class Ready>
std::pair<bool, int> kill_when(pid_t pid, Ready ready) {
  bool reached = false;
  for (int i = 0; i < 3000 && !(reached = ready()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);
  return {reached, wait_for(pid)};
}

// Whether `pid` has exited (it stays to be waited for).
bool has_exited(pid_t pid) {
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid;
}

double milliseconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A file in PATH's place: `gnuplot` that prints a message, scribbles into
// every temporary of `plot_dir` (as a gnuplot dying halfway would) and
// exits 1.
fs::path failing_gnuplot(const fs::path& bin_dir, const fs::path& plot_dir) {
  fs::create_directories(bin_dir);
  const fs::path script = bin_dir / "gnuplot";
  spit(script, "#!/bin/sh\nfor f in '" + plot_dir.string() +
                   "'/.*.tmp.*; do [ -e \"$f\" ] && printf 'half a PNG' > \"$f\"; done\n"
                   "echo 'fake gnuplot: cannot open terminal' >&2\nexit 1\n");
  fs::permissions(script, fs::perms::owner_all);
  return bin_dir;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

const std::string golden_name = "p1_cubic_uniform";

// Two versions of the golden scene p1_cubic_uniform with other sample points
// (so other JSON and CSV bytes), DIR/v1/ and DIR/v2/p1_cubic_uniform.toml.
std::pair<std::string, std::string> golden_scene_versions(const fs::path& dir) {
  const std::string text = slurp("data/scenes/golden/" + golden_name + ".toml");
  const std::string points = "points = [\"0\", \"5/16\", \"1/2\", \"13/16\", \"1\"]";
  const auto at = text.find(points);
  REQUIRE(at != std::string::npos);
  std::vector<std::string> paths;
  for (const auto& [version, chosen] : std::vector<std::pair<std::string, std::string>>{
           {"v1", "points = [\"0\", \"1/2\", \"1\"]"}, {"v2", "points = [\"0\", \"5/16\", \"1\"]"}}) {
    fs::create_directories(dir / version);
    paths.push_back((dir / version / (golden_name + ".toml")).string());
    spit(paths.back(), std::string(text).replace(at, points.size(), chosen));
  }
  return {paths[0], paths[1]};
}

// The message of the BadInput that `f` throws ("" if none).
template <class F>
std::string bad_input_of(F f) {
  try {
    f();
  } catch (const enrich::BadInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("SIGKILL in the middle of writing a report leaves the previous report intact") {
  Scratch s("kill");
  const fs::path report = s.dir / "report.json";
  const std::string previous = "{\"previous\": \"report\"}\n";
  spit(report, previous);
  const std::string scene = "data/scenes/p1_m2_cubic_uniform.toml";

  // The writer pauses for 20 s after half the bytes (ENRICH_TEST_PAUSE_MID_WRITE).
  const pid_t pid = start_enrich({"run", scene, "--report", report.string()}, {{"ENRICH_TEST_PAUSE_MID_WRITE", "20000"}});
  // Wait until the temporary file holds part of the new report, then kill.
  const auto [mid_write, status] = kill_when(pid, [&] {
    for (const auto& t : temporaries(report))
      if (fs::file_size(t) > 0) return true;
    return false;
  });
  REQUIRE_MESSAGE(mid_write, "the run never reached the middle of its report write");
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGKILL);
  CHECK(slurp(report) == previous);  // the old report, byte for byte
  const auto tmp = temporaries(report);
  REQUIRE(tmp.size() == 1);
  const std::string partial = slurp(tmp.front());
  CHECK(!partial.empty());
  CHECK_THROWS(nlohmann::json::parse(partial));  // the part written really was a part

  // Without the pause the same run replaces the report by a complete one,
  // and removes the temporary of the killed run.
  const Outcome o = run("run " + scene + " --report '" + report.string() + "'", s.dir);
  CHECK(o.code == 0);
  CHECK(nlohmann::json::parse(slurp(report))["summary"]["fail"] == 0);
  CHECK(temporaries(report).empty());
}

TEST_CASE("SIGKILL at any moment of a run leaves either the old report or a whole new one") {
  Scratch s("killany");
  const fs::path report = s.dir / "report.json";
  const std::string previous = "{\"previous\": \"report\"}\n";
  const std::vector<std::string> args{"run", "data/scenes/p1_m2_cubic_uniform.toml", "--report", report.string()};
  // The whole new report, and how long the run computes before it writes.
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(wait_for(start_enrich(args)) == 0);
  const double compute_ms = milliseconds_since(t0);
  const std::string whole = slurp(report);
  REQUIRE(nlohmann::json::parse(whole).contains("summary"));
  // The report is written in microseconds: the writer pauses halfway for
  // twice as long as the run computes (ENRICH_TEST_PAUSE_MID_WRITE), so the
  // last two thirds of the run are the write, and kills at fractions of the
  // whole run land before, during and after it (during: unless a run
  // computes 2.7 times longer than the one measured).
  const long pause_ms = std::max(300L, static_cast<long>(2 * compute_ms));
  const double run_ms = compute_ms + static_cast<double>(pause_ms);
  int before = 0, during = 0, after = 0;
  for (double at : {0.05, 0.25, 0.45, 0.6, 0.7, 0.8, 0.9, 3.0}) {
    spit(report, previous);
    const pid_t pid = start_enrich(args, {{"ENRICH_TEST_PAUSE_MID_WRITE", std::to_string(pause_ms)}});
    const auto started = std::chrono::steady_clock::now();
    const int status = kill_when(pid, [&] { return milliseconds_since(started) >= at * run_ms || has_exited(pid); }).second;
    const std::string now = slurp(report);
    const auto mine = temporaries(report, pid);
    INFO("killed at " << at << " of " << run_ms << " ms (pause " << pause_ms << " ms)");
    if (WIFEXITED(status)) {
      ++after;  // it finished before the kill
      CHECK(WEXITSTATUS(status) == 0);
      CHECK(now == whole);
    } else if (!mine.empty()) {
      ++during;  // its temporary is there: the kill landed inside the write
      CHECK(now == previous);
      REQUIRE(mine.size() == 1);
      const std::string partial = slurp(mine.front());
      CHECK(partial.size() <= whole.size());  // complete, but not yet renamed, on a busy machine
      CHECK(whole.compare(0, partial.size(), partial) == 0);
    } else {
      ++before;  // killed before its temporary existed (or in the instant after its rename)
      CHECK((now == previous || now == whole));
    }
  }
  CHECK(before >= 1);
  CHECK(during >= 1);
  CHECK(after >= 1);
  // A clean run replaces the report and removes the killed writers' temporaries.
  REQUIRE(wait_for(start_enrich(args)) == 0);
  CHECK(slurp(report) == whole);
  CHECK(temporaries(report).empty());
}

TEST_CASE("a write removes the temporaries of killed writers of its file, never a live writer's") {
  Scratch s("stale");
  const fs::path report = s.dir / "report.json";
  const pid_t dead = ::fork();
  REQUIRE(dead >= 0);
  if (dead == 0) ::_exit(0);
  wait_for(dead);  // reaped: no process has this pid now
  const std::string live = std::to_string(::getpid());
  const std::vector<std::string> names{".report.json.tmp." + std::to_string(dead) + ".Ab12Cd",
                                       ".report.json.tmp." + live + ".Ef34Gh",  // a live writer's
                                       ".report.json.tmp.Ij56Kl",               // no pid: not recognisable
                                       ".other.json.tmp." + std::to_string(dead) + ".Mn78Op"};  // another file's
  for (const auto& n : names) spit(s.dir / n, "part");
  REQUIRE(wait_for(start_enrich({"run", "data/scenes/p1_m2_cubic_uniform.toml", "--report", report.string()})) == 0);
  CHECK(!fs::exists(s.dir / names[0]));
  CHECK(fs::exists(s.dir / names[1]));
  CHECK(fs::exists(s.dir / names[2]));
  CHECK(fs::exists(s.dir / names[3]));
  CHECK(nlohmann::json::parse(slurp(report)).contains("summary"));
}

TEST_CASE("the rename of a report is followed by an fsync of its directory") {
  REQUIRE_MESSAGE(std::system("command -v strace > /dev/null") == 0, "this test needs strace (apt-get install strace)");
  Scratch s("dirsync");
  const fs::path report = s.dir / "report.json", trace = s.dir / "trace";
  // LeakSanitizer cannot run under ptrace: a sanitizer build's leak check is
  // switched off for the traced child only.
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 strace -f -o '" + trace.string() + "' -e trace=rename,renameat,renameat2,openat,open,fsync '" +
                          enrich_bin() + "' run data/scenes/p1_m2_cubic_uniform.toml --report '" + report.string() +
                          "' > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  // After the rename onto report.json: the directory opened (fd N), fsync(N).
  std::istringstream lines(slurp(trace));
  std::string line, fd;
  bool renamed = false, synced = false;
  const std::regex opened("open(at)?\\(.*\"" + s.dir.string() + "\".*O_DIRECTORY.*\\) = ([0-9]+)");
  while (std::getline(lines, line) && !synced) {
    std::smatch m;
    if (line.find("rename") != std::string::npos && line.find(report.string() + "\"") != std::string::npos)
      renamed = line.find(" = 0") != std::string::npos;
    else if (renamed && std::regex_search(line, m, opened))
      fd = m[2];
    else if (renamed && !fd.empty() && std::regex_search(line, std::regex("fsync\\(" + fd + "\\) +=  *0")))
      synced = true;
  }
  INFO(slurp(trace));
  CHECK(renamed);
  CHECK(synced);
}

TEST_CASE("a failing gnuplot makes solve --plot and audit --plot exit 3 with its message, leaving no PNG") {
  Scratch s("gnuplotfail");
  const fs::path plots = s.dir / "plots";
  fs::create_directories(plots);
  const fs::path bin = failing_gnuplot(s.dir / "bin", plots);
  const std::string path = "PATH='" + bin.string() + ":" + std::getenv("PATH") + "' ";
  const std::vector<std::string> commands{
      "solve data/scenes/solve/sin_p1_m2.toml --levels 2 --quiet --plot '" + plots.string() + "'",
      "audit data/scenes/p1_m2_cubic_uniform.toml --samples 2 --quiet --plot '" + plots.string() + "'"};
  for (const auto& c : commands) {
    const std::string cmd = path + "'" + enrich_bin() + "' " + c + " > /dev/null 2> '" + (s.dir / "err").string() + "'";
    const int status = std::system(cmd.c_str());
    const std::string err = slurp(s.dir / "err");
    INFO(c << "\n" << err);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 3);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    CHECK(err.find("gnuplot failed on " + plots.string()) != std::string::npos);
    CHECK(err.find("fake gnuplot: cannot open terminal") != std::string::npos);
    for (const auto& f : files_in(plots)) {
      CAPTURE(f);
      CHECK(f.find(".png") == std::string::npos);  // neither a PNG nor a temporary of one
      CHECK(f.find(".log") == std::string::npos);
    }
    fs::remove_all(plots);
    fs::create_directories(plots);
  }
}

TEST_CASE("solve --plot and audit --plot leave their PNGs and no temporary or log beside them") {
  Scratch s("gnuplotok");
  const fs::path plots = s.dir / "plots";
  const Outcome solve = run("solve data/scenes/solve/sin_p1_m2.toml --levels 3 --quiet --plot '" + plots.string() + "'", s.dir);
  INFO(solve.err);
  CHECK(solve.code == 0);
  CHECK(solve.out.find("wrote " + plots.string() + "/sin_p1_m2_convergence.png") != std::string::npos);
  const Outcome audit = run("audit data/scenes/p1_m2_cubic_uniform.toml --samples 2 --plot '" + plots.string() + "'", s.dir);
  INFO(audit.err);
  CHECK(audit.code == 0);
  CHECK(files_in(plots) == std::vector<std::string>{"p1_m2_cubic_uniform_error.png", "p1_m2_cubic_uniform_errors.dat",
                                                     "p1_m2_cubic_uniform_kappa.dat", "p1_m2_cubic_uniform_kappa.png",
                                                     "p1_m2_cubic_uniform_marks.dat", "p1_m2_cubic_uniform_plots.gp",
                                                     "p1_m2_cubic_uniform_singular.dat", "sin_p1_m2_convergence.dat",
                                                     "sin_p1_m2_convergence.gp", "sin_p1_m2_convergence.png"});
  for (const char* png : {"sin_p1_m2_convergence.png", "p1_m2_cubic_uniform_kappa.png", "p1_m2_cubic_uniform_error.png"}) {
    CAPTURE(png);
    CHECK(slurp(plots / png).substr(1, 3) == "PNG");
  }
  // Errors of exactly 0 (this scene has some: log10 1e-2 = -2 in the data)
  // sit on a floor that the error plot draws and names.
  CHECK(slurp(plots / "p1_m2_cubic_uniform_errors.dat").find(" -2.000000") != std::string::npos);
  CHECK(slurp(plots / "p1_m2_cubic_uniform_plots.gp").find("set label 'error exactly 0: drawn at 1e-2 eps'") !=
        std::string::npos);
}

// Determinism is the property under test: the run is compared with itself.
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

TEST_CASE("a golden pair whose CSV is not the one its JSON records is refused by every reader, naming both files") {
  Scratch s("goldenpair");
  const auto [v1, v2] = golden_scene_versions(s.dir);
  const fs::path out = s.dir / "pair", other = s.dir / "other";
  REQUIRE(run("golden generate '" + v1 + "' --out '" + out.string() + "'", s.dir).code == 0);
  REQUIRE(run("golden generate '" + v2 + "' --out '" + other.string() + "'", s.dir).code == 0);
  const fs::path json = out / (golden_name + ".json"), csv = out / (golden_name + ".csv");
  const std::string old_csv = slurp(csv);
  // The new JSON beside the old CSV, no pending CSV: what a kill between two
  // plain renames leaves.
  fs::copy_file(other / (golden_name + ".json"), json, fs::copy_options::overwrite_existing);
  for (const std::string& reader :
       {"golden check '" + json.string() + "' --engine exact",
        "golden compare '" + json.string() + "' '" + (other / (golden_name + ".csv")).string() + "'",
        "golden generate '" + v2 + "' --out '" + out.string() + "'"}) {
    const Outcome o = run(reader, s.dir);
    INFO(reader << "\n" << o.err);
    CHECK(o.code == 2);
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    CHECK(o.err.find("mismatched golden pair") != std::string::npos);
    CHECK(o.err.find(json.string()) != std::string::npos);
    CHECK(o.err.find(csv.string()) != std::string::npos);
    CHECK(o.err.find("--update") != std::string::npos);
    CHECK(slurp(csv) == old_csv);
  }
  CHECK(bad_input_of([&] { enrich::golden::read_golden(json.string()); }).find("mismatched golden pair") !=
        std::string::npos);

  // A JSON edited alone (one index changed) no longer renders to the CSV it records.
  REQUIRE(run("golden generate '" + v1 + "' --out '" + out.string() + "' --update", s.dir).code == 0);
  std::string edited = slurp(json);
  const std::string index = "\"indices\":[0,0]";
  const auto at = edited.find(index);
  REQUIRE(at != std::string::npos);
  spit(json, edited.replace(at, index.size(), "\"indices\":[0,9]"));
  const Outcome o = run("golden check '" + json.string() + "' --engine exact", s.dir);
  INFO(o.err);
  CHECK(o.code == 2);
  CHECK(o.err.find(json.string() + ": csv_sha256") != std::string::npos);
  CHECK(o.err.find("do not render to the CSV it records") != std::string::npos);
}

TEST_CASE("SIGKILL between the golden JSON and CSV renames: the next reader completes the pair or refuses it") {
  Scratch s("goldenkill");
  const auto [v1, v2] = golden_scene_versions(s.dir);
  const fs::path out = s.dir / "pair", ref1 = s.dir / "ref1", ref2 = s.dir / "ref2";
  REQUIRE(run("golden generate '" + v1 + "' --out '" + ref1.string() + "'", s.dir).code == 0);
  REQUIRE(run("golden generate '" + v2 + "' --out '" + ref2.string() + "'", s.dir).code == 0);
  const fs::path json = out / (golden_name + ".json"), csv = out / (golden_name + ".csv");
  const auto ref = [&](const fs::path& dir, const char* ext) { return slurp(dir / (golden_name + ext)); };
  // `golden generate SCENE --update` killed once its JSON is in place, its
  // CSV not yet (ENRICH_TEST_PAUSE_BETWEEN_GOLDEN_RENAMES).
  const auto interrupted = [&](const std::string& scene, const fs::path& expected) {
    const pid_t pid = start_enrich({"golden", "generate", scene, "--out", out.string(), "--update"},
                                   {{"ENRICH_TEST_PAUSE_BETWEEN_GOLDEN_RENAMES", "20000"}});
    const auto [reached, status] = kill_when(pid, [&] { return slurp(json) == ref(expected, ".json"); });
    REQUIRE_MESSAGE(reached, "the new JSON never appeared");
    CHECK(WIFSIGNALED(status));
    CHECK(leftovers(out).size() == 1);  // the pending CSV
  };

  // The first write into an empty directory: read_golden puts the CSV in place.
  interrupted(v1, ref1);
  CHECK(!fs::exists(csv));
  CHECK(enrich::golden::read_golden(json.string()).points.size() == 3);
  CHECK(slurp(csv) == ref(ref1, ".csv"));
  CHECK(leftovers(out).empty());

  // v2 over v1: the new JSON beside the old CSV; `golden check` completes it.
  interrupted(v2, ref2);
  CHECK(slurp(csv) == ref(ref1, ".csv"));
  const Outcome checked = run("golden check '" + json.string() + "' --engine exact", s.dir);
  INFO(checked.err);
  CHECK(checked.code == 0);
  CHECK(slurp(csv) == ref(ref2, ".csv"));
  CHECK(leftovers(out).empty());

  // v1 over v2: `golden generate` of the same values, without --update, completes it.
  interrupted(v1, ref1);
  CHECK(run("golden generate '" + v1 + "' --out '" + out.string() + "'", s.dir).code == 0);
  CHECK(slurp(csv) == ref(ref1, ".csv"));
  CHECK(leftovers(out).empty());

  // v2 over v1 again, and the pending CSV lost: refused, never used.
  interrupted(v2, ref2);
  for (const auto& f : leftovers(out)) fs::remove(out / f);
  const Outcome refused = run("golden compare '" + json.string() + "' '" + (ref2 / (golden_name + ".csv")).string() + "'", s.dir);
  INFO(refused.err);
  CHECK(refused.code == 2);
  CHECK(refused.err.find("mismatched golden pair") != std::string::npos);
  CHECK(slurp(csv) == ref(ref1, ".csv"));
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
