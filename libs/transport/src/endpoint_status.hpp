#pragma once
// What the listeners of a writer or reader record: match count (waitable) and event counters.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace clearance::transport::detail {

class MatchCount {
 public:
  /// From Fast DDS's listener thread: the current number of matched peers.
  void set(int current) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      current_ = current;
    }
    changed_.notify_all();
  }
  int get() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return current_;
  }
  bool waitFor(int count, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return current_ >= count; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int current_ = 0;
};

/// Totals reported by Fast DDS's status callbacks (each status carries its running total).
struct EventCounts {
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint64_t> deadlines_missed{0};
  std::atomic<std::uint64_t> samples_lost{0};
};

}  // namespace clearance::transport::detail
