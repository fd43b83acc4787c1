// Records the largest single heap allocation made while a probe is alive on this thread, so
// reader tests can show that a lying header allocates nothing large (operator new is replaced
// for the core test executable in allocation_probe.cpp).
#pragma once
#include <cstddef>

namespace furrow::test {

class AllocationProbe {
 public:
  AllocationProbe();
  ~AllocationProbe();
  std::size_t largest_bytes() const;
};

}  // namespace furrow::test
