#include <lapdeform/errors.h>

#include <algorithm>
#include <cstdio>

namespace lapdeform {

namespace {

// The length of the valid UTF-8 sequence that starts `text[at]`, or 0 when none does (a
// continuation byte, an overlong form, a surrogate, a code point above U+10FFFF, a cut sequence).
std::size_t utf8_length(std::string_view text, std::size_t at)
{
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[at + k]); };
    const unsigned char lead = byte(0);
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xbf;  // the range of the second byte
    if (lead >= 0xc2 && lead <= 0xdf)
        length = 2;
    else if (lead >= 0xe0 && lead <= 0xef)
    {
        length = 3;
        if (lead == 0xe0)
            low = 0xa0;
        else if (lead == 0xed)
            high = 0x9f;
    }
    else if (lead >= 0xf0 && lead <= 0xf4)
    {
        length = 4;
        if (lead == 0xf0)
            low = 0x90;
        else if (lead == 0xf4)
            high = 0x8f;
    }
    if (length == 0 || at + length > text.size())
        return 0;
    if (byte(1) < low || byte(1) > high)
        return 0;
    for (std::size_t k = 2; k < length; ++k)
        if (byte(k) < 0x80 || byte(k) > 0xbf)
            return 0;
    return length;
}

}  // namespace

std::string printable(std::string_view text, std::size_t max_bytes)
{
    std::string out;
    out.reserve(std::min(text.size(), max_bytes) + 8);
    for (std::size_t at = 0; at < text.size();)
    {
        const unsigned char c = static_cast<unsigned char>(text[at]);
        std::string piece;
        std::size_t used = 1;
        if (c == '\n')
            piece = "\\n";
        else if (c == '\r')
            piece = "\\r";
        else if (c == '\t')
            piece = "\\t";
        else if (c < 0x20 || c == 0x7f)
            piece = "";
        else if (c < 0x80)
            piece.assign(1, static_cast<char>(c));
        else if ((used = utf8_length(text, at)) > 0)
        {
            // C1 controls (U+0080 to U+009F, NEL among them) and the line and paragraph
            // separators break lines in some readers too: escaped by their code point.
            const std::string_view sequence = text.substr(at, used);
            const unsigned second = static_cast<unsigned char>(sequence[1]);
            unsigned code = 0;
            if (used == 2 && c == 0xc2 && second < 0xa0)
                code = second;
            else if (sequence == "\xE2\x80\xA8" || sequence == "\xE2\x80\xA9")
                code = 0x2000 + static_cast<unsigned char>(sequence[2]) - 0x80;
            if (code != 0)
            {
                char hex[8];
                std::snprintf(hex, sizeof hex, "\\u%04X", code);
                piece = hex;
            }
            else
                piece.assign(sequence);
        }
        if (piece.empty())
        {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned>(c));
            piece = hex;
            used = 1;
        }
        if (out.size() + piece.size() > max_bytes)
            return out + "…";
        out += piece;
        at += used;
    }
    return out;
}

std::string quote(std::string_view text) { return "'" + printable(text) + "'"; }

}  // namespace lapdeform
