#include "output/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace otaform::output {

Progress::Progress(std::string label, int total, bool force)
    : label_(std::move(label)), total_(std::max(total, 1)), enabled_(force || isatty(2) == 1) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(int done, const std::string& note) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(50)) return;  // throttle
  last_draw_ = now;
  constexpr int kWidth = 30;
  const int filled = kWidth * std::min(done, total_) / total_;
  fmt::print(stderr, "\r{:<28} [{}{}] {:>5}/{} {}\x1b[K", label_, std::string(filled, '#'),
             std::string(kWidth - filled, '.'), done, total_, note);
  std::fflush(stderr);
}

void Progress::finish(const std::string& note) {
  finished_ = true;
  if (!enabled_) return;
  last_draw_ = {};
  update(total_, note);
  std::fputc('\n', stderr);
}

}  // namespace otaform::output
