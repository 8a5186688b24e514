#pragma once
// The one-line rule every refusal keeps, whatever text it quotes: no line break, no other
// control character (lapdeform::printable escapes them).

#include <cstddef>
#include <cstdlib>
#include <string_view>

namespace lapdeform::fuzz {

/// Aborts unless `message` is one line of printable text: no ASCII control byte, no C1 control
/// (U+0080 to U+009F), no U+2028 or U+2029.
inline void check_one_line(std::string_view message)
{
    for (std::size_t k = 0; k < message.size(); ++k)
    {
        const auto byte = [&](std::size_t i) { return i < message.size() ? static_cast<unsigned char>(message[i]) : 0u; };
        if (byte(k) < 0x20 || byte(k) == 0x7f || (byte(k) == 0xc2 && byte(k + 1) >= 0x80 && byte(k + 1) < 0xa0) ||
            (byte(k) == 0xe2 && byte(k + 1) == 0x80 && (byte(k + 2) == 0xa8 || byte(k + 2) == 0xa9)))
            std::abort();
    }
}

}  // namespace lapdeform::fuzz
