#include "text.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <fstream>

namespace lapdeform::io {

namespace fs = std::filesystem;

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::string errno_text(int err)
{
    return err != 0 ? std::generic_category().message(err) : std::string("unknown error");
}

[[noreturn]] void fail(const std::string& name, const std::string& what)
{
    throw IoError(name + ": " + what);
}

[[noreturn]] void fail_at(const std::string& name, std::size_t line, const std::string& what)
{
    throw IoError(name + ": line " + std::to_string(line) + ": " + what);
}

void check_openable(const fs::path& path, const std::string& name)
{
    std::error_code ec;
    if (fs::is_directory(path, ec))
        fail(name, "cannot open: is a directory");
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
        fail(name, "cannot open: " + errno_text(errno));
}

FileText::FileText(const fs::path& path, const std::string& name)
{
    check_openable(path, name);
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in.tellg();
    if (size < 0)
        fail(name, "cannot read: cannot tell the file size");
    size_ = static_cast<std::size_t>(size);
    data_.reset(new char[size_]);
    in.seekg(0);
    if (!in.read(data_.get(), size))
        fail(name, "cannot read: " + errno_text(errno));
}

std::string_view without_bom(std::string_view text)
{
    constexpr std::string_view bom = "\xEF\xBB\xBF";
    if (text.substr(0, bom.size()) == bom)
        text.remove_prefix(bom.size());
    return text;
}

std::size_t plausible(std::uint64_t declared, std::size_t bytes, std::size_t min_record_bytes)
{
    return static_cast<std::size_t>(
        std::min<std::uint64_t>(declared, bytes / std::max<std::size_t>(min_record_bytes, 1)));
}

std::errc parse_double(std::string_view token, double& value)
{
    if (token.size() > 1 && token[0] == '+' && token[1] != '-')
        token.remove_prefix(1);
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    if (ec == std::errc() && ptr != end)
        return std::errc::invalid_argument;
    return ec;
}

bool parse_integer(std::string_view token, std::int64_t& value, bool slash_ends)
{
    if (token.size() > 1 && token[0] == '+' && token[1] != '-')
        token.remove_prefix(1);
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    return ec == std::errc() && ptr != token.data() && (ptr == end || (slash_ends && *ptr == '/'));
}

double line_coordinate(TextCursor& in, const std::string& name)
{
    const std::string_view token = in.token_in_line();
    if (token.empty())
        fail_at(name, in.line(), "vertex has fewer than 3 coordinates");
    double value = 0.0;
    const std::errc ec = parse_double(token, value);
    if (ec == std::errc::result_out_of_range)
        fail_at(name, in.line(),
                "coordinate " + quote(token) + " is out of the range of double");
    if (ec != std::errc())
        fail_at(name, in.line(), "cannot parse coordinate " + quote(token));
    if (!std::isfinite(value))
        fail_at(name, in.line(), "non-finite coordinate");
    return value;
}

}  // namespace lapdeform::io
