// A heap-allocation counter for the tests that assert step() does not allocate.
#pragma once

namespace afc::test {

// GCC defines __SANITIZE_ADDRESS__; clang reports it through __has_feature.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AFC_UNDER_ADDRESS_SANITIZER 1
#endif
#endif

/// False under AddressSanitizer, which owns malloc: the counting tests skip themselves there.
#if defined(__SANITIZE_ADDRESS__) || defined(AFC_UNDER_ADDRESS_SANITIZER)
inline constexpr bool kCountsAllocations = false;
#else
inline constexpr bool kCountsAllocations = true;
#endif

/// malloc, calloc and realloc calls so far in this process (all threads).
long allocations();

}  // namespace afc::test
