#include "output/atomic_write.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string_view>
#include <thread>

namespace enrich {

namespace {

namespace fs = std::filesystem;

fs::path directory_of(const fs::path& target) {
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

std::string temporary_prefix(const fs::path& target) { return "." + target.filename().string() + ".tmp."; }

// The writer's pid in a temporary's name PREFIX PID.XXXXXX (mkstemp's six
// characters), or 0 when `name` is not such a temporary.
pid_t writer_of(const std::string& name, const std::string& prefix) {
  if (name.rfind(prefix, 0) != 0) return 0;
  const std::string_view rest = std::string_view(name).substr(prefix.size());
  const auto dot = rest.find('.');
  if (dot == std::string_view::npos || rest.size() - dot - 1 != 6) return 0;
  pid_t pid = 0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + dot, pid);
  return ec == std::errc() && end == rest.data() + dot && pid > 0 ? pid : 0;
}

// Removes the temporaries of `target` whose writer no longer exists: kill(pid,
// 0) fails with ESRCH only then (EPERM is another user's live process). A pid
// reused by an unrelated process keeps its temporary until that one ends too.
// Best effort: the write at hand does not depend on it.
void remove_stale_temporaries(const fs::path& target) {
  const std::string prefix = temporary_prefix(target);
  std::error_code ec;
  for (fs::directory_iterator it(directory_of(target), ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t pid = writer_of(it->path().filename().string(), prefix);
    std::error_code ignored;
    if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(it->path(), ignored);
  }
}

WriteFailed write_failed(const std::string& target, int err) {
  return WriteFailed("cannot write " + target + ": " + std::strerror(err));
}

// Writes all of `content` to `fd`; returns 0 or the errno of the failure.
int write_all(int fd, std::string_view content) {
  // Test hook (tests/test_reliability.cpp): ENRICH_TEST_PAUSE_MID_WRITE=MS
  // pauses after half the bytes are written, so a test can SIGKILL the
  // process in the middle of a write and check the old file is intact.
  const char* pause_ms = std::getenv("ENRICH_TEST_PAUSE_MID_WRITE");
  const std::size_t half = content.size() / 2;
  std::size_t done = 0;
  while (done < content.size()) {
    if (pause_ms && done == half) {
      std::this_thread::sleep_for(std::chrono::milliseconds(std::atol(pause_ms)));
      pause_ms = nullptr;
    }
    const std::size_t until = pause_ms ? half : content.size();
    const ssize_t n = ::write(fd, content.data() + done, until - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

// fsync of a file or directory by path; EINVAL means the filesystem cannot
// sync this kind of file, and there is nothing more to do.
void sync_path(const fs::path& path, int flags, const std::string& target) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) throw write_failed(target, errno);
  const bool ok = ::fsync(fd) == 0 || errno == EINVAL;
  const int err = errno;
  ::close(fd);
  if (!ok) throw write_failed(target, err);
}

}  // namespace

Temporary create_temporary(const std::string& target) {
  remove_stale_temporaries(target);
  const fs::path t(target);
  std::string name = (directory_of(t) / (temporary_prefix(t) + std::to_string(::getpid()) + ".XXXXXX")).string();
  // O_CLOEXEC: a child (gnuplot) must not hold the descriptor.
  const int fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) throw write_failed(target, errno);
  // mkstemp makes the file 0600; the renamed file gets the mode any new file
  // gets (0666 less the umask, which can only be read by setting it: enrich
  // writes from one thread).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) {
    const int err = errno;
    ::close(fd);
    std::remove(name.c_str());
    throw write_failed(target, err);
  }
  return {name, fd};
}

void rename_durably(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) throw write_failed(to, errno);
  // The rename is an entry in the directory: without this fsync a crash can
  // lose it, leaving the old file (or none) after the command said it wrote.
  sync_path(directory_of(to), O_DIRECTORY, to);
}

void commit_temporary(const std::string& tmp, const std::string& target) {
  try {
    sync_path(tmp, 0, target);
    rename_durably(tmp, target);
  } catch (const WriteFailed&) {
    std::remove(tmp.c_str());  // nothing partial is left beside the target
    throw;
  }
}

std::string write_temporary(const std::string& target, const std::string& content) {
  const Temporary tmp = create_temporary(target);
  int err = write_all(tmp.fd, content);
  if (::close(tmp.fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::remove(tmp.path.c_str());
    throw write_failed(target, err);
  }
  return tmp.path;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  commit_temporary(write_temporary(path, content), path);
}

}  // namespace enrich
