#include "steadyhand/base/atomic_file.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/fnv1a.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <string>
#include <string_view>

namespace sh {

namespace {

// The temporary files alive in this process, so that SIGINT and SIGTERM remove them before the
// process ends: a fixed array of atomic pointers (no lock, no allocation: the handler may run at
// any moment). A file that finds the array full is simply not removed on a signal.
constexpr std::size_t kMaxLiveTemps = 64;
std::atomic<const char*> g_live_temps[kMaxLiveTemps];

extern "C" void remove_temps_and_reraise(int sig) {
  for (auto& slot : g_live_temps)
    if (const char* p = slot.exchange(nullptr)) ::unlink(p);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// The handler goes only where the signal has its default action: a program that handles the
// signal itself (the game, the experiment) ends normally, and its AtomicFiles clean up then.
void install_signal_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : {SIGINT, SIGTERM}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
      struct sigaction sa {};
      sa.sa_handler = remove_temps_and_reraise;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

void register_temp(const char* path) noexcept {
  for (auto& slot : g_live_temps) {
    const char* expected = nullptr;
    if (slot.compare_exchange_strong(expected, path)) return;
  }
}

void unregister_temp(const char* path) noexcept {
  for (auto& slot : g_live_temps) {
    const char* expected = path;
    if (slot.compare_exchange_strong(expected, nullptr)) return;
  }
}

// This machine's tag in the temporary names: 8 hex digits of the FNV-1a hash of its host name, so
// that a process id in a name is read only on the machine whose process it is (a folder shared
// over the network holds the temporaries of other machines too).
const std::string& host_tag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) name[0] = '\0';
    const std::uint32_t h = fnv1a32(name);
    static constexpr char kHex[] = "0123456789abcdef";
    std::string t(8, '0');
    for (int i = 0; i < 8; ++i) t[static_cast<std::size_t>(i)] = kHex[(h >> (28 - 4 * i)) & 0xFU];
    return t;
  }();
  return tag;
}

constexpr char kTempChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";

// "<path>.tmp-<host>-<pid>-XXXXXX", created exclusively with mode 0666 so that the umask applies
// as for any new file (mkstemp would force 0600), and locked (flock) while it is open: the host,
// the pid and the lock tell remove_stale_temps() whether its writer is still alive.
int create_temp(const std::string& path, std::string& tmp) {
  static constexpr const char* kChars = kTempChars;
  static constexpr std::size_t kCharCount = sizeof(kTempChars) - 1;
  static std::atomic<std::uint64_t> counter{0};
  std::uint64_t x = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                    (static_cast<std::uint64_t>(::getpid()) << 32);
  for (int attempt = 0; attempt < 100; ++attempt) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL + counter.fetch_add(1);
    tmp = path + ".tmp-" + host_tag() + "-" + std::to_string(::getpid()) + "-";
    for (int i = 0; i < 6; ++i) tmp += kChars[(x >> (10 + 6 * i)) % kCharCount];
    // Registered before it exists: a signal right after the open still finds it.
    register_temp(tmp.c_str());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      // A file system without locks refuses: then remove_stale_temps() cannot tell, and keeps it.
      (void)::flock(fd, LOCK_EX | LOCK_NB);
      return fd;
    }
    const int e = errno;
    unregister_temp(tmp.c_str());
    errno = e;
    if (e != EEXIST) return -1;
  }
  errno = EEXIST;
  return -1;
}

// The pid of "<host>-<pid>-XXXXXX" when `rest` is that, with this machine's host: else 0.
pid_t temp_owner(std::string_view rest) {
  const std::string& host = host_tag();
  if (rest.size() < host.size() + 1 + 1 + 1 + 6 || rest.substr(0, host.size()) != host || rest[host.size()] != '-')
    return 0;
  rest.remove_prefix(host.size() + 1);
  const std::string_view suffix = rest.substr(rest.size() - 6);
  if (rest[rest.size() - 7] != '-' || suffix.find_first_not_of(kTempChars) != std::string_view::npos) return 0;
  const std::string_view digits = rest.substr(0, rest.size() - 7);
  if (digits.empty() || digits.size() > 9 || digits[0] == '0' ||
      digits.find_first_not_of("0123456789") != std::string_view::npos)
    return 0;
  pid_t pid = 0;
  for (const char c : digits) pid = pid * 10 + (c - '0');
  return pid;
}

}  // namespace

std::size_t remove_stale_temps(const std::string& path) noexcept {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const std::string prefix = (slash == std::string::npos ? path : path.substr(slash + 1)) + ".tmp-";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return 0;
  const int dfd = ::dirfd(d);
  std::size_t removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view name = e->d_name;
    if (name.substr(0, prefix.size()) != prefix) continue;
    const pid_t pid = temp_owner(name.substr(prefix.size()));
    // A pid of this machine that still runs (or that we may not signal: EPERM) is alive.
    if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    const int fd = ::openat(dfd, e->d_name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    struct stat held {
    }, named{};
    // Ours alone, a regular file, unlocked (no process holds it open, in any pid namespace) and
    // still the file of that name when it is removed.
    if (::fstat(fd, &held) == 0 && S_ISREG(held.st_mode) && held.st_uid == ::geteuid() &&
        ::flock(fd, LOCK_EX | LOCK_NB) == 0 && ::fstatat(dfd, e->d_name, &named, AT_SYMLINK_NOFOLLOW) == 0 &&
        named.st_dev == held.st_dev && named.st_ino == held.st_ino && ::unlinkat(dfd, e->d_name, 0) == 0)
      ++removed;
    ::close(fd);
  }
  ::closedir(d);
  return removed;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  install_signal_handlers();
  const int fd = create_temp(path_, tmp_);
  if (fd < 0) throw InputError(path_ + ": cannot create the output file: " + std::strerror(errno));
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    const int e = errno;
    ::close(fd);
    unregister_temp(tmp_.c_str());
    ::unlink(tmp_.c_str());
    throw InputError(path_ + ": cannot open the output file: " + std::strerror(e));
  }
}

AtomicFile::~AtomicFile() {
  if (f_) std::fclose(f_);
  unregister_temp(tmp_.c_str());
  if (!committed_) ::unlink(tmp_.c_str());
}

void AtomicFile::copy_permissions_from(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot examine: " + std::strerror(errno));
  const int fd = ::fileno(f_);
  // The owner first: a change of owner may clear the set-id bits that fchmod then restores. Not
  // being allowed to give the file away (an ordinary user) is no error: it stays the caller's.
  if (::fchown(fd, st.st_uid, st.st_gid) != 0 && ::fchown(fd, static_cast<uid_t>(-1), st.st_gid) != 0) {
    // Neither: the file stays the caller's, with the original's mode.
  }
  if (::fchmod(fd, st.st_mode & 07777) != 0)
    throw InputError(path_ + ": cannot set the file's mode: " + std::strerror(errno));
}

void AtomicFile::write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size())
    throw InputError(path_ + ": write failed: " + write_error_text(errno));
}

void AtomicFile::commit() {
  if (std::fflush(f_) != 0 || ::fsync(::fileno(f_)) != 0)
    throw InputError(path_ + ": write failed: " + write_error_text(errno));
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (rc != 0) throw InputError(path_ + ": write failed: " + write_error_text(errno));
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw InputError(path_ + ": cannot rename the finished file into place: " + std::strerror(errno));
  committed_ = true;
  unregister_temp(tmp_.c_str());
}

void write_file_atomically(const std::string& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

}  // namespace sh
