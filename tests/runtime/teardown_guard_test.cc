/// runtime::arm_teardown_guard: once armed, an abort (a failed assertion inside Fast DDS while
/// the process leaves the domain) ends the process with kExitTeardownAbort and says so on
/// stderr; unarmed, an abort stays an abort. runtime::install_signal_handlers: a process still
/// running 2 s after SIGTERM ends itself with kExitStopDeadline; an exception that leaves a thread
/// ends it with kExitFailed (kExitTeardownAbort once the guard is armed), naming the exception.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "runtime/exit_codes.h"
#include "runtime/process_options.h"

namespace {

/// Forks, runs `body` in the child with stdout and stderr into a pipe; returns (wait status,
/// what it wrote).
std::pair<int, std::string> in_child(void (*body)()) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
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

TEST(TeardownGuard, AnArmedTeardownThatDoesNotEndExitsAtItsDeadlineAndSaysWhy) {
  const auto [status, err] = in_child([] {
    otaform::runtime::install_signal_handlers();
    otaform::runtime::arm_teardown_guard(1);
    std::this_thread::sleep_for(std::chrono::seconds(30));  // a teardown that does not end
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), otaform::runtime::kExitTeardownAbort);
  EXPECT_NE(err.find("still leaving the DDS domain after the run was complete"), std::string::npos)
      << err;
}

TEST(TeardownGuard, AnArmedTeardownThatEndsInTimeKeepsItsCode) {
  const auto [status, err] = in_child([] {
    otaform::runtime::install_signal_handlers();
    otaform::runtime::arm_teardown_guard(2);
    ::_exit(0);
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0) << err;
}

TEST(TeardownGuard, ArmedAfterSigtermTheStopDeadlineStands) {
  // The launchers kill 3 s after SIGTERM: a guard armed after it must not push its 2 s out.
  const auto [status, err] = in_child([] {
    otaform::runtime::install_signal_handlers();
    std::raise(SIGTERM);
    otaform::runtime::arm_teardown_guard(20);
    std::this_thread::sleep_for(std::chrono::seconds(30));  // a teardown that does not end
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), otaform::runtime::kExitStopDeadline);
  EXPECT_NE(err.find("still leaving the DDS domain 2 s after SIGINT / SIGTERM"), std::string::npos)
      << err;
}

TEST(TeardownGuard, UnarmedAnAbortStaysAnAbort) {
  const auto [status, err] = in_child([] { std::abort(); });
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), SIGABRT);
}

TEST(StopDeadline, AProcessStillRunningAfterSigtermEndsItselfAndSaysWhy) {
  const auto [status, err] = in_child([] {
    otaform::runtime::install_signal_handlers();
    std::raise(SIGTERM);
    if (!otaform::runtime::stop_requested()) ::_exit(90);
    std::this_thread::sleep_for(std::chrono::seconds(30));  // a teardown that does not end
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), otaform::runtime::kExitStopDeadline);
  EXPECT_NE(err.find("still leaving the DDS domain 2 s after SIGINT / SIGTERM"), std::string::npos)
      << err;
}

TEST(StopDeadline, AProcessThatEndsInTimeKeepsItsCode) {
  const auto [status, err] = in_child([] {
    otaform::runtime::install_signal_handlers();
    std::raise(SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::_exit(otaform::runtime::stop_requested() ? 0 : 91);
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0) << err;
  EXPECT_EQ(err, "");
}

void throw_in_a_thread() {
  std::thread([] {
    throw std::runtime_error(
        "Interprocess mutex timeout when locking. Possible deadlock: owner died without "
        "unlocking?");
  }).join();
}

TEST(TerminateHandler, AnExceptionLeavingAThreadExitsFailedAndNamesIt) {
  const auto [status, err] = in_child([] {
    otaform::runtime::install_signal_handlers();
    throw_in_a_thread();
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), otaform::runtime::kExitFailed);
  EXPECT_NE(err.find("an exception left a thread: 'Interprocess mutex timeout when locking"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("died holding the lock of a port"), std::string::npos) << err;
}

TEST(TerminateHandler, OnceTheTeardownGuardIsArmedItExitsWithTheTeardownCode) {
  const auto [status, err] = in_child([] {
    otaform::runtime::install_terminate_handler();
    otaform::runtime::arm_teardown_guard();
    throw_in_a_thread();
  });
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), otaform::runtime::kExitTeardownAbort);
  EXPECT_NE(err.find("while leaving the DDS domain after the run was complete"), std::string::npos)
      << err;
}

}  // namespace
