#pragma once
// The pieces of messages: counts ("1 vertex", "3 vertices") and numbers as a user reads them.

#include <cstddef>
#include <cstdio>
#include <string>

namespace lapdeform::detail {

/// `n` followed by `one` when n is 1, by `many` otherwise.
inline std::string counted(std::size_t n, const char* one, const char* many)
{
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// `value` in six significant digits ("%g": "1e+08", "0.25").
inline std::string shown(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

}  // namespace lapdeform::detail
