#include "steadyhand/base/atomic_file.hpp"

#include "steadyhand/base/errors.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include <cstdlib>
#include <vector>

namespace sh {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  std::vector<char> name(path_.begin(), path_.end());
  const char suffix[] = ".tmp-XXXXXX";
  name.insert(name.end(), suffix, suffix + sizeof(suffix));
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError(path_ + ": cannot create the output file: " + std::strerror(errno));
  tmp_ = name.data();
  // mkstemp creates 0600; a finished output file is an ordinary 0644 file.
  ::fchmod(fd, 0644);
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    ::close(fd);
    ::unlink(tmp_.c_str());
    throw InputError(path_ + ": cannot open the output file: " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (f_) std::fclose(f_);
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
    throw InputError(path_ + ": write failed: " + std::strerror(errno));
}

void AtomicFile::commit() {
  if (std::fflush(f_) != 0 || ::fsync(::fileno(f_)) != 0)
    throw InputError(path_ + ": write failed: " + std::strerror(errno));
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (rc != 0) throw InputError(path_ + ": write failed: " + std::strerror(errno));
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw InputError(path_ + ": cannot rename the finished file into place: " + std::strerror(errno));
  committed_ = true;
}

}  // namespace sh
