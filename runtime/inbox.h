#pragma once
/// A blocking multi-producer queue: DDS callbacks push, the process's main loop pops. Keeps all
/// state of a process on one thread, so the laws need no locks.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

namespace otaform::runtime {

template <class T>
class Inbox {
 public:
  void push(T item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      items_.push_back(std::move(item));
    }
    ready_.notify_one();
  }

  /// Pushes every item of `items` in order, with one wake-up of the main loop (the messages of
  /// one sample of several agents).
  template <class Range>
  void push_all(Range&& items) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& item : items) items_.push_back(std::move(item));
    }
    ready_.notify_one();
  }

  /// The oldest item, or nullopt after `timeout`.
  template <class Rep, class Period>
  std::optional<T> pop_for(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return !items_.empty(); })) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
};

}  // namespace otaform::runtime
