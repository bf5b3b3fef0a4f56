#include "output/gnuplot_runner.hpp"

#include "output/atomic_write.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

extern char** environ;

namespace enrich {

namespace {

struct Finished {
  int status = 0;      ///< as from waitpid
  std::string output;  ///< stdout and stderr, interleaved
};

// Runs `gnuplot ARGS` from the PATH with its stdout and stderr captured and
// stdin empty; a spawn failure (gnuplot missing) throws WriteFailed.
Finished run_captured(const std::vector<std::string>& args, const std::string& script) {
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw WriteFailed("cannot run gnuplot on " + script + ": " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, out[1], 2);
  std::vector<char*> argv{const_cast<char*>("gnuplot")};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  if (spawned != 0) {
    ::close(out[0]);
    throw WriteFailed("cannot run gnuplot on " + script + " (install the Debian package gnuplot-nox): " +
                      std::strerror(spawned));
  }
  Finished f;
  char buf[4096];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) != 0;) {
    if (n > 0) f.output.append(buf, static_cast<std::size_t>(n));
    else if (errno != EINTR) break;
  }
  ::close(out[0]);
  while (::waitpid(pid, &f.status, 0) < 0 && errno == EINTR) {
  }
  return f;
}

// gnuplot's output on one line (the error message is one line): its
// non-blank lines trimmed and joined by " | ", at most 600 characters.
std::string one_line(const std::string& output) {
  std::istringstream in(output);
  std::string line, joined;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r"), e = line.find_last_not_of(" \t\r");
    if (b == std::string::npos) continue;
    joined += (joined.empty() ? "" : " | ") + line.substr(b, e - b + 1);
  }
  if (joined.size() > 600) joined = joined.substr(0, 600) + " ...";
  return joined.empty() ? "(no output)" : joined;
}

std::string how_it_ended(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

std::string output_variable(std::size_t i) { return "output_" + std::to_string(i); }

std::string script_text(const GnuplotScript& s) {
  std::ostringstream gp;
  gp << "# Run by enrich, which sets output_0, ... to temporaries and renames them into place\n"
     << "# once gnuplot has succeeded; run by hand, it draws the PNGs named here.\n";
  for (std::size_t i = 0; i < s.figures.size(); ++i)
    gp << "if (!exists(\"" << output_variable(i) << "\")) " << output_variable(i) << " = "
       << gnuplot_quoted(s.figures[i].png) << "\n";
  gp << s.setup;
  for (std::size_t i = 0; i < s.figures.size(); ++i)
    gp << "set output " << output_variable(i) << "\n" << s.figures[i].commands << "unset output\n";
  return gp.str();
}

bool is_empty_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) != 0 || st.st_size == 0;
}

}  // namespace

std::string gnuplot_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void run_gnuplot(const GnuplotScript& s) {
  write_file_atomically(s.path, script_text(s));
  std::vector<std::string> temporaries;
  std::string assignments;
  try {
    for (std::size_t i = 0; i < s.figures.size(); ++i) {
      const Temporary t = create_temporary(s.figures[i].png);
      ::close(t.fd);  // gnuplot opens it by name
      temporaries.push_back(t.path);
      assignments += output_variable(i) + " = " + gnuplot_quoted(t.path) + "; ";
    }
    const Finished f = run_captured({"-e", assignments, s.path}, s.path);
    if (f.status != 0)
      throw WriteFailed("gnuplot failed on " + s.path + " (" + how_it_ended(f.status) + "): " + one_line(f.output));
    for (std::size_t i = 0; i < s.figures.size(); ++i)
      if (is_empty_file(temporaries[i]))
        throw WriteFailed("gnuplot drew nothing into " + s.figures[i].png + " (" + s.path + "): " + one_line(f.output));
    for (std::size_t i = 0; i < s.figures.size(); ++i) commit_temporary(temporaries[i], s.figures[i].png);
  } catch (const WriteFailed&) {
    // Those already renamed into place are no longer there to remove.
    for (const auto& t : temporaries) std::remove(t.c_str());
    throw;
  }
}

std::string gnuplot_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace enrich
