#pragma once
// What the readers share: the file in memory, the tokenizer, number parsing, the faces as
// found before the half-edge mesh is built, and the messages' shape.

#include "../detail/message.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <algorithm>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace lapdeform::io {

/// A file's faces as the parsers find them, before any is added to the mesh (the parsers add
/// the vertices straight away). One flat int array, as compact as the file itself: memory that
/// is touched for the first time is a large part of the time of reading a big mesh.
struct RawFaces
{
    std::vector<int> stream; // per face: its vertex count, then its vertex indices from 0
    std::size_t n_faces = 0;
    std::vector<std::size_t> face_line; // line of each face in a text file; empty if binary
    std::vector<int> face_group;        // OBJ group of each face, −1 for none
    std::vector<std::string> group_names;
    std::vector<int> corner_texture;    // OBJ: beside `stream`, each corner's vt index from 0
                                        // (−1 none, and at the counts); empty while none has one
    std::vector<int> face_material;     // OBJ material of each face, −1 for none
    std::vector<std::string> face_record; // PLY: each face's kept properties (PlyAttributes)
    int first_number = 0;        // how the format counts vertices and faces
    std::int64_t huge_index = 0; // the first index beyond int, stored as INT_MIN

    void begin_face()
    {
        count_at_ = stream.size();
        stream.push_back(0);
        if (!corner_texture.empty())
            corner_texture.push_back(-1);
    }

    void add_index(std::int64_t index, int texture = -1)
    {
        if (texture >= 0 && corner_texture.empty())
            corner_texture.assign(stream.size(), -1);
        if (!corner_texture.empty())
            corner_texture.push_back(texture);
        if (index <= INT_MIN || index > INT_MAX)
        {
            if (huge_index == 0) // a huge index is never 0, so 0 means none yet
                huge_index = index;
            index = INT_MIN;
        }
        stream.push_back(static_cast<int>(index));
    }

    void end_face()
    {
        stream[count_at_] = static_cast<int>(stream.size() - count_at_ - 1);
        ++n_faces;
    }

    /// Calls `visit(f, begin, end)` for each face f with its vertex indices [begin, end).
    template <typename Visit> void for_each_face(Visit&& visit) const
    {
        const int* p = stream.data();
        for (std::size_t f = 0; f < n_faces; ++f)
        {
            const int* begin = p + 1;
            p = begin + *p;
            visit(f, begin, p);
        }
    }

  private:
    std::size_t count_at_ = 0;
};

std::string lower(std::string s);

using detail::counted;

std::string errno_text(int err);

[[noreturn]] void fail(const std::string& name, const std::string& what);

[[noreturn]] void fail_at(const std::string& name, std::size_t line, const std::string& what);

void check_openable(const std::filesystem::path& path, const std::string& name);

/// The whole file in memory: the parsers then run over it, and its size bounds every count.
/// Not a std::string, whose zero-filling would touch every page once more.
class FileText
{
  public:
    FileText(const std::filesystem::path& path, const std::string& name);

    std::string_view view() const { return {data_.get(), size_}; }

  private:
    std::unique_ptr<char[]> data_;
    std::size_t size_ = 0;
};

/// `text` without a UTF-8 byte-order mark at its start (editors on Windows write one).
std::string_view without_bom(std::string_view text);

/// At most `declared`, and at most what `bytes` could hold at `min_record_bytes` per record:
/// a header may claim 10^12 vertices, and we must fail on the missing data, not on `reserve`.
std::size_t plausible(std::uint64_t declared, std::size_t bytes, std::size_t min_record_bytes);

/// Parses a whole token as a double (a leading '+' allowed, which from_chars refuses).
std::errc parse_double(std::string_view token, double& value);

/// Parses a whole token (or, for OBJ's `i/t/n`, its part before the first '/') as an integer.
bool parse_integer(std::string_view token, std::int64_t& value, bool slash_ends = false);

/// A cursor over a text file that knows its line number, so that errors can name it.
class TextCursor
{
  public:
    /// Skips a byte-order mark at the start of `text`.
    TextCursor(std::string_view text, bool hash_comments)
        : p_(without_bom(text).data()), end_(text.data() + text.size()), comments_(hash_comments)
    {
    }

    std::size_t line() const { return line_; }
    bool at_end() const { return p_ == end_; }
    const char* position() const { return p_; }
    std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

    /// Skips white space, line breaks and comments.
    void skip_blank()
    {
        while (p_ != end_)
        {
            if (*p_ == '\n')
            {
                ++line_;
                ++p_;
            }
            else if (is_space(*p_))
                ++p_;
            else if (*p_ == '#' && comments_)
                skip_to_newline();
            else
                break;
        }
    }

    /// \return the next token on the current line, empty at the line's end or at a comment.
    std::string_view token_in_line()
    {
        while (p_ != end_ && is_space(*p_))
            ++p_;
        if (p_ == end_ || *p_ == '\n' || (comments_ && *p_ == '#'))
            return {};
        const char* begin = p_;
        while (p_ != end_ && !is_space(*p_) && *p_ != '\n')
            ++p_;
        return {begin, static_cast<std::size_t>(p_ - begin)};
    }

    /// \return the next token, on this line or a later one; empty at the end of the text.
    std::string_view token()
    {
        skip_blank();
        return token_in_line();
    }

    /// \return the rest of the current line without surrounding white space or comment.
    std::string_view rest_of_line()
    {
        while (p_ != end_ && is_space(*p_))
            ++p_;
        const char* begin = p_;
        skip_to_newline();
        const char* end = p_;
        if (comments_)
            end = std::find(begin, end, '#');
        while (end != begin && is_space(end[-1]))
            --end;
        return {begin, static_cast<std::size_t>(end - begin)};
    }

    /// Moves to the start of the next line.
    void next_line()
    {
        skip_to_newline();
        if (p_ != end_)
        {
            ++p_;
            ++line_;
        }
    }

  private:
    static bool is_space(char c)
    {
        return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    }

    void skip_to_newline()
    {
        const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
        p_ = nl ? static_cast<const char*>(nl) : end_;
    }

    const char* p_;
    const char* end_;
    bool comments_;
    std::size_t line_ = 1;
};


/// Reads one coordinate of a vertex that must lie on the current line.
double line_coordinate(TextCursor& in, const std::string& name);

}  // namespace lapdeform::io
