#pragma once
/// Starts another copy of this benchmark executable (/proc/self/exe) with `args` (args[0] is
/// the program name) and this process's environment: the benchmarks' helper processes.

#include <spawn.h>
#include <sys/types.h>

#include <string>
#include <vector>

extern char** environ;

namespace otaform::bench {

/// The child's pid, or -1 when it could not be started.
inline pid_t spawn_self(std::vector<std::string> args) {
  args.insert(args.begin(), "/proc/self/exe");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

}  // namespace otaform::bench
