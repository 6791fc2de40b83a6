#pragma once
// Counts heap allocations in a region: global operator new (replaced in alloc_counter.cpp for
// the whole test binary) and Bullet's btAlignedAlloc (hooked while counting).
// Only one translation unit per binary may replace operator new: reuse this one.

namespace sh::test {

struct AllocationCount {
  long long operator_new = 0;
  long long bullet = 0;
};

/// Starts counting (resets the counts). Not reentrant; single-threaded use.
void start_counting_allocations() noexcept;
/// Stops counting and returns what was allocated since start_counting_allocations().
AllocationCount stop_counting_allocations() noexcept;

}  // namespace sh::test
