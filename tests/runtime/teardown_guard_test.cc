/// runtime::arm_teardown_guard: once armed, an abort (a failed assertion inside Fast DDS while
/// the process leaves the domain) ends the process with kExitTeardownAbort and says so on
/// stderr; unarmed, an abort stays an abort.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "runtime/exit_codes.h"
#include "runtime/process_options.h"

namespace {

/// Forks, runs `body` in the child with stderr into a pipe; returns (wait status, stderr).
std::pair<int, std::string> in_child(void (*body)()) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[0]);
    body();
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string err;
  char buffer[256];
  for (ssize_t got; (got = ::read(fds[0], buffer, sizeof buffer)) > 0;) err.append(buffer, got);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {status, err};
}

TEST(TeardownGuard, AnArmedAbortExitsWithTheTeardownCodeAndSaysWhy) {
  const auto [status, err] = in_child([] {
    otaform::runtime::arm_teardown_guard();
    std::abort();
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), otaform::runtime::kExitTeardownAbort);
  EXPECT_NE(err.find("aborted while leaving the DDS domain after the run was complete"),
            std::string::npos)
      << err;
}

TEST(TeardownGuard, UnarmedAnAbortStaysAnAbort) {
  const auto [status, err] = in_child([] { std::abort(); });
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGABRT);
}

}  // namespace
