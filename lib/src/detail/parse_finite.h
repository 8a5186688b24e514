#pragma once
// A number as a user types it in an option or a short file: the whole text, finite.

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

namespace lapdeform::detail {

/// Parses all of `text` as a finite double into `value`. \return false otherwise (`value` is
/// then unspecified)
inline bool parse_finite(std::string_view text, double& value)
{
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return ec == std::errc() && ptr == end && std::isfinite(value);
}

}  // namespace lapdeform::detail
