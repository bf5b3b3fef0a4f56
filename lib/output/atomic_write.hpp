// Atomic file writes: a reader sees the old file or the whole new one.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>

namespace enrich {

/// A report file could not be written; nothing (not even a partial file) is
/// left at the destination.
struct WriteFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `content` to `path` through a temporary file in the same directory
/// (create_temporary), fsync and a rename, then fsyncs the directory: readers
/// see the old file or the whole new one, never a part, and after a crash the
/// rename is not lost.
void write_file_atomically(const std::string& path, const std::string& content);

/// An empty file beside `target` for its new content, named
/// `.NAME.tmp.PID.XXXXXX`. The pid marks it as its writer's: temporaries of
/// `target` whose writer no longer exists (a killed run leaves its temporary
/// behind, SIGKILL cannot be caught) are removed first; a live writer's never.
struct Temporary {
  std::string path;
  int fd = -1;  ///< open for writing; the caller closes it
};
Temporary create_temporary(const std::string& target);

/// Writes `content` into a new temporary of `target` (create_temporary) and
/// closes it; returns its path. Throws WriteFailed, leaving nothing behind.
std::string write_temporary(const std::string& target, const std::string& content);

/// fsyncs the closed temporary `tmp`, renames it to `target` and fsyncs the
/// directory. On failure removes `tmp` and throws WriteFailed naming `target`.
void commit_temporary(const std::string& tmp, const std::string& target);

/// rename(from, to) made durable by an fsync of the directory of `to`
/// (both in the same directory). Throws WriteFailed naming `to`.
void rename_durably(const std::string& from, const std::string& to);

}  // namespace enrich
