#include "runtime/interrupt.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <string>

namespace otaform::runtime {
namespace {

std::atomic<int> g_signal{0};
extern "C" void on_interrupt(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);
}

}  // namespace

void catch_interrupts() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

int interrupt_signal() { return g_signal.load(); }

std::string interrupted_reason(const std::string& who, int signal) {
  return who + " was interrupted by signal " + std::to_string(signal) + " (" + ::strsignal(signal) +
         ")";
}

}  // namespace otaform::runtime
