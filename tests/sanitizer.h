// Whether this test binary runs under AddressSanitizer (the debug preset): the statistical
// tests then run a few seeds and check what does not need many, the release run checks the rest.
#pragma once

namespace furrow::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderSanitizer = true;  // gcc
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kUnderSanitizer = true;  // clang
#else
inline constexpr bool kUnderSanitizer = false;
#endif
#else
inline constexpr bool kUnderSanitizer = false;
#endif

}  // namespace furrow::test
