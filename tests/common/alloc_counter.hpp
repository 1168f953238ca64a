#pragma once
// Counts heap allocations (malloc, hence operator new and Eigen), for the tests that check a
// real-time path allocates nothing. Link `clearance_alloc_counter` into the test binary to activate
// it.

#include <cstddef>

namespace clearance::testing {

/// Number of heap allocations (malloc family, hence also operator new) since the program started.
std::size_t allocationCount();

/// Heap allocations made by the calling thread: for code that runs beside library threads of its
/// own (Fast DDS's reception and timer threads allocate whenever they like).
std::size_t threadAllocationCount();

/// Counts the calling thread's allocations while it is alive.
class ThreadAllocationScope {
 public:
  ThreadAllocationScope() : start_(threadAllocationCount()) {}
  std::size_t allocations() const { return threadAllocationCount() - start_; }

 private:
  std::size_t start_;
};

/// Counts allocations made while it is alive.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) {}
  std::size_t allocations() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace clearance::testing
