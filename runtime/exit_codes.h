#pragma once
/// Exit codes of the otaform processes and launchers (README, "Exit codes"). Header only: the
/// launcher (deploy/) reads its children's codes without linking the runtime.

namespace otaform::runtime {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;           ///< the run failed, or a process did
inline constexpr int kExitInvalidScenario = 2;  ///< the message names field, value, expectation
inline constexpr int kExitRefused = 3;  ///< orchestrator: a process missing, or a hash differs
/// An agent or the channel service stopped by the orchestrator's "abort" Control: the run failed
/// elsewhere. (A "shutdown" Control, or SIGINT / SIGTERM, ends them with kExitOk.)
inline constexpr int kExitAborted = 4;
/// An agent or the channel service whose orchestrator vanished without "shutdown" or "abort"
/// (runtime/lifecycle.h).
inline constexpr int kExitOrphaned = 5;
/// A process that aborted while leaving the DDS domain after its part of a run was complete
/// (Fast DDS 2.9 as Debian builds it asserts in participant teardown at times, seen with 100
/// agents; runtime/process_options.h, arm_teardown_guard). The results stand: launchers warn.
inline constexpr int kExitTeardownAbort = 6;
/// A process still running kStopDeadlineSeconds after SIGINT / SIGTERM ended itself without the
/// rest of its DDS teardown (runtime/process_options.h, install_signal_handlers): a send of
/// Fast DDS's shared-memory transport blocks a second per attempt on the port of a process killed
/// while it held the port's lock. What the process had to write is written.
inline constexpr int kExitStopDeadline = 7;
/// A bad command-line option or environment variable (e.g. $OTAFORM_DOMAIN), refused before
/// anything runs; the message names the option or variable, the value and what was expected
/// (sysexits.h EX_USAGE). --help and --version exit kExitOk.
inline constexpr int kExitUsage = 64;
/// A process the launcher could not start: its executable could not be run (the launcher's
/// child logs why), or the launcher died while starting it (the shell's convention).
inline constexpr int kExitCannotStart = 127;
inline constexpr int kExitInterrupted = 130;  ///< a launcher stopped by SIGINT / SIGTERM

}  // namespace otaform::runtime
