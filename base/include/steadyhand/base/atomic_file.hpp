#pragma once
/// Writing a file so that it either appears whole or not at all: a temporary name beside the
/// target, fsync, then rename. An unfinished AtomicFile removes its temporary on destruction, and
/// on SIGINT or SIGTERM when the program leaves those signals their default action; one that a
/// process killed outright (SIGKILL, a crash) left behind, remove_stale_temps() removes later.
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace sh {

class AtomicFile {
 public:
  /// Creates "<path>.tmp-HOST-PID-XXXXXX" beside path (HOST: 8 hex digits of this machine's
  /// name; PID: this process's), mode 0666 less the umask, as any new file, and holds a lock
  /// (flock) on it while it is open. Throws InputError when it cannot.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Gives the file the permission bits of the file at `path` and, where the process may, its
  /// owner and group (a repaired file keeps the original's). Throws InputError when `path` cannot
  /// be examined.
  void copy_permissions_from(const std::string& path);
  /// Appends bytes. Throws InputError on a write error (disk full, …).
  void write(std::string_view bytes);
  /// Flushes, fsyncs and renames over the target. Throws InputError on failure.
  void commit();

  const std::string& path() const noexcept { return path_; }
  const std::string& temp_path() const noexcept { return tmp_; }

 private:
  std::string path_;
  std::string tmp_;
  std::FILE* f_ = nullptr;
  bool committed_ = false;
};

/// Removes the temporaries of `path` that writers which are gone left behind (killed with SIGKILL,
/// crashed): "<path>.tmp-HOST-PID-XXXXXX" files of this machine's HOST whose PID no longer runs,
/// owned by this user, and that no process holds locked. Any other temporary (another machine's,
/// a live process's, one of another name) is kept. Returns how many it removed; never throws.
std::size_t remove_stale_temps(const std::string& path) noexcept;

/// `text` written to `path` through an AtomicFile: the file there is the whole text or the one
/// before it. Throws InputError as AtomicFile does.
void write_file_atomically(const std::string& path, std::string_view text);

}  // namespace sh
