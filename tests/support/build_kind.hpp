#pragma once
// Whether this test binary runs under AddressSanitizer, so that tests whose reference computations
// are slow there (brute force over every face) can cover a subset. The optimised builds cover all.

namespace penumbra::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool sanitized_build = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool sanitized_build = true;
#else
inline constexpr bool sanitized_build = false;
#endif
#else
inline constexpr bool sanitized_build = false;
#endif

} // namespace penumbra::test
