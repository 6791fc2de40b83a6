// AtomicFile under a file-size limit (issue 32 item 9): the write past it is one InputError naming
// the file and the limit, and the temporary is gone once the file is given up.
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"

#include "support/file_size_limit.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace sh {
namespace {

TEST(AtomicFile, AWritePastTheFileSizeLimitNamesTheFileAndTheLimitAndLeavesNoTemporary) {
  test::TempDir d;
  const std::string path = d / "x.csv";
  std::string message, temp;
  {
    std::optional<test::FileSizeLimit> limit(std::in_place, 4096);
    try {
      AtomicFile f(path);
      temp = f.temp_path();
      f.write(std::string(100'000, 'x'));
      f.commit();
      ADD_FAILURE() << "a file past the limit was written";
    } catch (const InputError& e) {
      message = e.what();
    }
  }
  EXPECT_EQ(message, path + ": write failed: file too large for the limit (ulimit -f)");
  EXPECT_FALSE(temp.empty());
  EXPECT_FALSE(std::filesystem::exists(temp));
  EXPECT_FALSE(std::filesystem::exists(path));
}

// The pid of a process that has ended (forked, exited and reaped).
pid_t ended_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

// "<path>.tmp-HOST-" of this machine, read off an AtomicFile's temporary.
std::string host_prefix(const std::string& path) {
  AtomicFile f(path);
  const std::string t = f.temp_path();
  return t.substr(0, t.find('-', (path + ".tmp-").size()) + 1);
}

void touch(const std::string& path) { std::ofstream(path) << "x"; }

TEST(AtomicFile, TheTemporaryOfAKilledWriterIsRemovedLaterAndALiveWritersIsKept) {
  test::TempDir d;
  const std::string path = d / "x.csv";
  // A writer killed outright (SIGKILL: no handler runs) leaves its temporary.
  int names[2];
  ASSERT_EQ(::pipe(names), 0);
  const pid_t killed = ::fork();
  if (killed == 0) {
    AtomicFile f(path);
    (void)!::write(names[1], f.temp_path().c_str(), f.temp_path().size() + 1);
    ::raise(SIGKILL);
  }
  char buf[4096] = {};
  ASSERT_GT(::read(names[0], buf, sizeof buf), 0);
  const std::string left = buf;
  int status = 0;
  ASSERT_EQ(::waitpid(killed, &status, 0), killed);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  ASSERT_TRUE(std::filesystem::exists(left));
  EXPECT_EQ(left.rfind(path + ".tmp-", 0), 0U) << left;
  EXPECT_NE(left.find("-" + std::to_string(killed) + "-"), std::string::npos) << left;

  // A writer still at work (another process, its file open) keeps its temporary.
  int go[2];
  ASSERT_EQ(::pipe(go), 0);
  const pid_t live = ::fork();
  if (live == 0) {
    {
      AtomicFile f(path);
      (void)!::write(names[1], f.temp_path().c_str(), f.temp_path().size() + 1);
      char c = 0;
      (void)!::read(go[0], &c, 1);
    }
    ::_exit(0);
  }
  std::fill(std::begin(buf), std::end(buf), '\0');
  ASSERT_GT(::read(names[0], buf, sizeof buf), 0);
  const std::string alive = buf;

  EXPECT_EQ(remove_stale_temps(path), 1U);
  EXPECT_FALSE(std::filesystem::exists(left));
  EXPECT_TRUE(std::filesystem::exists(alive));
  ASSERT_EQ(::write(go[1], "x", 1), 1);
  ASSERT_EQ(::waitpid(live, &status, 0), live);
  // It ended normally: its destructor removed its temporary itself.
  EXPECT_FALSE(std::filesystem::exists(alive));
  for (const int fd : {names[0], names[1], go[0], go[1]}) ::close(fd);
}

TEST(AtomicFile, RemovingStaleTemporariesKeepsEveryFileItCannotTellIsDead) {
  test::TempDir d;
  const std::string path = d / "x.csv";
  const std::string ours = host_prefix(path);  // "<path>.tmp-HOST-"
  const std::string host = ours.substr((path + ".tmp-").size(), 8);
  std::string other_host = host;
  other_host[0] = other_host[0] == '0' ? '1' : '0';
  const std::string dead = std::to_string(ended_pid());
  const std::string stale = ours + dead + "-abc123";
  const std::string kept[] = {
      path + ".tmp-abc123",                                  // the old names: no pid to tell by
      path + ".tmp-" + other_host + "-" + dead + "-abc123",  // another machine's process
      ours + std::to_string(::getpid()) + "-abc123",         // this process's own
      ours + "1-abc123",                                     // init: always running
      ours + dead + "-abc12",                                // not a temporary's name
      ours + "0" + dead + "-abc123",
      d / "y.csv.tmp-" + host + "-" + dead + "-abc123",  // another file's
      path + ".tmp-" + host + "-" + dead + "-abc123.csv",
  };
  for (const std::string& f : kept) touch(f);
  touch(stale);
  // A dead pid, but the file held locked: a live writer in another pid namespace.
  const std::string locked = ours + dead + "-lock12";
  touch(locked);
  const int fd = ::open(locked.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  // A symbolic link of a temporary's name is not followed nor removed.
  const std::string target = d / "precious";
  touch(target);
  const std::string link = ours + dead + "-link12";
  std::filesystem::create_symlink(target, link);

  EXPECT_EQ(remove_stale_temps(path), 1U);
  EXPECT_FALSE(std::filesystem::exists(stale));
  for (const std::string& f : kept) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  EXPECT_TRUE(std::filesystem::exists(locked));
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_TRUE(std::filesystem::exists(target));
  ::close(fd);
  // Unlocked, the same file is stale.
  EXPECT_EQ(remove_stale_temps(path), 1U);
  EXPECT_FALSE(std::filesystem::exists(locked));
  // A folder that does not exist: nothing, no error.
  EXPECT_EQ(remove_stale_temps(d / "missing/x.csv"), 0U);
}

TEST(WriteErrorText, SaysTheLimitForEfbigAndTheSystemsWordsOtherwise) {
  EXPECT_EQ(write_error_text(EFBIG), "file too large for the limit (ulimit -f)");
  EXPECT_EQ(write_error_text(ENOSPC), "No space left on device");
}

}  // namespace
}  // namespace sh
