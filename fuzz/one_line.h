#pragma once
// The one-line rule every refusal keeps, whatever text it quotes: no line break, no other
// control byte (lapdeform::printable escapes them).

#include <cstdlib>
#include <string_view>

namespace lapdeform::fuzz {

/// Aborts unless `message` is one line of printable text.
inline void check_one_line(std::string_view message)
{
    for (const char c : message)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            std::abort();
}

}  // namespace lapdeform::fuzz
