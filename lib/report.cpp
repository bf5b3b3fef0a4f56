#include "report.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <unistd.h>

namespace enrich {

void write_file_atomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw WriteFailed("cannot write " + path + ": " + std::strerror(errno));
  const char* data = content.data();
  std::size_t left = content.size();
  bool ok = true;
  // Test hook (tests/test_reliability.cpp): ENRICH_TEST_PAUSE_MID_WRITE=MS
  // pauses after half the bytes are written, so a test can SIGKILL the
  // process in the middle of a write and check the old file is intact.
  const char* pause_ms = std::getenv("ENRICH_TEST_PAUSE_MID_WRITE");
  std::size_t pause_at = pause_ms ? content.size() / 2 : 0;
  while (left > 0 && ok) {
    if (pause_ms && content.size() - left >= pause_at) {
      ::usleep(static_cast<useconds_t>(std::atol(pause_ms)) * 1000);
      pause_ms = nullptr;
    }
    const ssize_t n = ::write(fd, data, pause_ms ? std::min(left, pause_at - (content.size() - left)) : left);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) {
      data += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  const int saved = errno;
  ok = ok && ::fsync(fd) == 0;
  ok = (::close(fd) == 0) && ok;
  if (!ok || std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int err = ok ? errno : saved;
    std::remove(tmpl.c_str());
    throw WriteFailed("cannot write " + path + ": " + std::strerror(err));
  }
}

namespace {
std::string fmt(const std::optional<double>& v) {
  if (!v) return "-";
  std::ostringstream os;
  os << std::setprecision(3) << *v;
  return os.str();
}
}  // namespace

void print_table(std::ostream& os, const SceneReport& report) {
  os << "scene " << report.scene << "\n";
  os << std::left << "  " << std::setw(13) << "check" << std::setw(12) << "engine" << std::setw(8)
     << "status" << std::right << std::setw(7) << "points" << std::setw(8) << "values" << "  "
     << std::left << std::setw(14) << "worst x" << std::setw(20) << "at" << std::right
     << std::setw(10) << "|resid|" << std::setw(10) << "/allow" << std::setw(10) << "sharp"
     << std::setw(10) << "fwd(eps)" << "  note\n";
  for (const auto& r : report.results) {
    os << "  " << std::left << std::setw(13) << r.check << std::setw(12) << r.engine << std::setw(8)
       << to_string(r.status) << std::right << std::setw(7) << r.points << std::setw(8) << r.values
       << "  " << std::left << std::setw(14) << r.worst_x.substr(0, 13) << std::setw(20)
       << r.worst_at.substr(0, 19) << std::right << std::setw(10) << fmt(r.residual)
       << std::setw(10) << fmt(r.allowance_ratio) << std::setw(10) << fmt(r.sharpness)
       << std::setw(10) << fmt(r.forward_error_eps) << "  " << r.note << "\n";
  }
}

void RunSummary::add(const SceneReport& r) {
  ++scenes;
  for (const auto& c : r.results) {
    if (c.status == CheckStatus::pass) ++pass;
    if (c.status == CheckStatus::fail) ++fail;
    if (c.status == CheckStatus::not_applicable) ++not_applicable;
    if (c.status == CheckStatus::partial) ++partial;
  }
}

std::string RunSummary::line() const {
  return std::to_string(scenes) + " scene(s), " + std::to_string(pass + fail + not_applicable + partial) +
         " check result(s): " + std::to_string(pass) + " pass, " + std::to_string(fail) + " fail, " +
         std::to_string(not_applicable) + " n/a" + (partial ? ", " + std::to_string(partial) + " partial" : "");
}

}  // namespace enrich
