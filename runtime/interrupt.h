#pragma once
/// SIGINT and SIGTERM noted instead of ending the process, for the commands that then stop at
/// their next step and record the run as interrupted: the launchers (`otaform run`, `otaform
/// host`) and `otaform sim`. (The DDS processes have their own handlers with a stop deadline:
/// runtime/process_options.h.)

#include <string>

namespace otaform::runtime {

/// From now on SIGINT and SIGTERM set the interrupt (the first signal is kept).
void catch_interrupts();
/// The first SIGINT / SIGTERM since catch_interrupts, or 0.
int interrupt_signal();
/// "<who> was interrupted by signal 2 (Interrupt)": the failure's reason in summary.json.
std::string interrupted_reason(const std::string& who, int signal);

}  // namespace otaform::runtime
