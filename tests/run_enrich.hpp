// Runs the `enrich` binary (its path in $ENRICH, set by ctest) in a scratch
// directory and collects exit code, stdout and stderr: the harness of the
// command-line tests (test_cli, test_reliability).
#pragma once

#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace enrich::test {

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline const char* enrich_bin() {
  const char* bin = std::getenv("ENRICH");
  REQUIRE_MESSAGE(bin, "ENRICH must name the enrich binary (ctest sets it)");
  return bin;
}

/// A fresh scratch directory, removed at the end.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& tag)
      : dir(fs::temp_directory_path() / ("enrich-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

/// `enrich ARGS` (a shell word list), its output captured in `scratch`.
inline Outcome run(const std::string& args, const fs::path& scratch) {
  const std::string cmd = std::string("'") + enrich_bin() + "' " + args + " > '" + (scratch / "out").string() +
                          "' 2> '" + (scratch / "err").string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(scratch / "out"), slurp(scratch / "err")};
}

/// The same in a scratch directory of its own.
inline Outcome run(const std::string& args) {
  const Scratch s("cli");
  return run(args, s.dir);
}

}  // namespace enrich::test
