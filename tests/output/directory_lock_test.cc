#include "output/directory_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "output/file_io.h"
#include "test_files.h"

namespace otaform::output {
namespace {

using testing::temp_dir;

/// A child process that takes the lock of `dir` as "otaform run", says so through a pipe and
/// waits to be killed. Returns its pid once it holds the lock.
pid_t hold_in_child(const std::filesystem::path& dir) {
  int ready[2];
  EXPECT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(ready[0]);
    try {
      const DirectoryLock lock(dir, "otaform run");
      const char ok = 1;
      if (::write(ready[1], &ok, 1) != 1) ::_exit(2);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(1);
    }
  }
  ::close(ready[1]);
  char ok = 0;
  EXPECT_EQ(::read(ready[0], &ok, 1), 1) << "the child could not take the lock";
  ::close(ready[0]);
  return pid;
}

void kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

TEST(DirectoryLock, ASecondWriterIsRefusedNamingTheFirstAndTheLockGoesWithItsHolder) {
  const auto dir = temp_dir("lock_busy") / "out";
  const pid_t holder = hold_in_child(dir);
  try {
    const DirectoryLock second(dir, "otaform sim");
    ADD_FAILURE() << "a second writer took the lock of " << dir;
  } catch (const DirectoryBusy& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("output directory " + dir.string() + " is in use by otaform run (pid " +
                        std::to_string(holder) + "), started "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("give this run another --out"), std::string::npos) << what;
  }
  // kill -9 of the holder releases it: no stale lock to clean up by hand.
  kill_and_reap(holder);
  const DirectoryLock after(dir, "otaform sim");
  EXPECT_FALSE(after.shared_with_parent());
  EXPECT_EQ(
      testing::slurp(dir / ".otaform.lock").rfind(std::to_string(::getpid()) + " otaform sim ", 0),
      0u);
}

TEST(DirectoryLock, AChildOfTheHolderSharesItsLock) {
  const auto dir = temp_dir("lock_child");
  const DirectoryLock lock(dir, "otaform run");
  const pid_t child = ::fork();
  if (child == 0) {  // the launcher's orchestrator
    try {
      const DirectoryLock shared(dir, "otaform-orchestrator");
      ::_exit(shared.shared_with_parent() ? 0 : 3);
    } catch (...) {
      ::_exit(4);
    }
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(DirectoryLock, ADirectoryThatCannotBeCreatedIsAWriteError) {
  const auto dir = temp_dir("lock_file");
  { std::ofstream(dir / "file") << "x"; }
  EXPECT_THROW(DirectoryLock lock(dir / "file" / "out", "otaform sim"), WriteError);
}

}  // namespace
}  // namespace otaform::output
