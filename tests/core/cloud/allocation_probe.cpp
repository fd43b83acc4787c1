// Replaceable operator new that notes the largest request while an AllocationProbe is alive on
// the calling thread. Thread-local, so other tests' threads are never measured or slowed.
#include "tests/core/cloud/allocation_probe.h"

#include <cstdlib>
#include <new>

namespace {
thread_local int probe_depth = 0;
thread_local std::size_t largest = 0;

void* allocate(std::size_t n) {
  if (probe_depth > 0 && n > largest) largest = n;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): left to the sanitizer's
// own operator new, their memory would reach the free() above, which ASan reports as a mismatch.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace furrow::test {
AllocationProbe::AllocationProbe() {
  if (probe_depth++ == 0) largest = 0;
}
AllocationProbe::~AllocationProbe() { --probe_depth; }
std::size_t AllocationProbe::largest_bytes() const { return largest; }
}  // namespace furrow::test
