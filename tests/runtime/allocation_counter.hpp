// A heap-allocation counter for the tests that assert step() does not allocate.
#pragma once

namespace afc::test {

/// False under AddressSanitizer, which owns malloc: the counting tests skip themselves there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kCountsAllocations = false;
#else
inline constexpr bool kCountsAllocations = true;
#endif

/// malloc, calloc and realloc calls so far in this process (all threads).
long allocations();

}  // namespace afc::test
