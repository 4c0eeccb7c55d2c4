// Counts heap allocations by replacing the global operator new and delete. Include it in exactly
// one file of a test executable of its own: the replacement is program-wide, and the sanitizers'
// allocator would fight it (those executables are not built under HANDSIM_SANITIZE).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace handsim_test {
/// Allocations made through operator new since the program started.
inline std::atomic<long> g_allocations{0};
}  // namespace handsim_test

// GCC cannot see that these replacements pair malloc with free consistently.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++handsim_test::g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
