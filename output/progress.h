#pragma once
/// A one-line progress display for long runs: redrawn in place on a terminal, silent otherwise.

#include <chrono>
#include <string>

namespace otaform::output {

class Progress {
 public:
  /// Draws only when stderr is a terminal (or when forced, for tests).
  explicit Progress(std::string label, int total, bool force = false);
  ~Progress();
  void update(int done, const std::string& note = "");
  void finish(const std::string& note = "");

 private:
  std::string label_;
  int total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace otaform::output
