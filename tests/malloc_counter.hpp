// Counts every malloc of the test executable that includes this header (include it from exactly
// one file per executable: it defines malloc). Eigen allocates with std::malloc, not operator new,
// so the count is taken at malloc itself (libstdc++'s operator new calls malloc too); glibc
// supports replacing malloc, and we forward to its own. AddressSanitizer owns malloc, so under it
// nothing is replaced and MIMIC_COUNT_MALLOC stays undefined: tests skip.
#pragma once

#include <atomic>
#include <cstdlib>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if !defined(__SANITIZE_ADDRESS__)
#define MIMIC_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return __libc_malloc(size);
}
#endif
