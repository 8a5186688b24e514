#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <random>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <utility>

namespace lapdeform {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Shared by the readers
// ---------------------------------------------------------------------------------------------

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
    int first_number = 0;        // how the format counts vertices and faces
    std::int64_t huge_index = 0; // the first index beyond int, stored as INT_MIN

    void begin_face()
    {
        count_at_ = stream.size();
        stream.push_back(0);
    }

    void add_index(std::int64_t index)
    {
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

/// OpenMesh reports every face that `add_face` refuses on omerr; we report them as one notice
/// or an exception instead. Restores the previous state, so a caller's own disable() survives.
class SilenceOmerr
{
  public:
    SilenceOmerr()
        : err_enabled_(::omerr().is_enabled()), log_enabled_(::omlog().is_enabled())
    {
        ::omerr().disable();
        ::omlog().disable();  // the STL writer announces itself there
    }
    ~SilenceOmerr()
    {
        if (err_enabled_)
            ::omerr().enable();
        if (log_enabled_)
            ::omlog().enable();
    }
    SilenceOmerr(const SilenceOmerr&) = delete;
    SilenceOmerr& operator=(const SilenceOmerr&) = delete;

  private:
    bool err_enabled_;
    bool log_enabled_;
};

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::string counted(std::size_t n, const char* one, const char* many)
{
    return std::to_string(n) + " " + (n == 1 ? one : many);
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

/// The whole file in memory: the parsers then run over it, and its size bounds every count.
/// Not a std::string, whose zero-filling would touch every page once more.
class FileText
{
  public:
    FileText(const fs::path& path, const std::string& name)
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

    std::string_view view() const { return {data_.get(), size_}; }

  private:
    std::unique_ptr<char[]> data_;
    std::size_t size_ = 0;
};

/// At most `declared`, and at most what `bytes` could hold at `min_record_bytes` per record:
/// a header may claim 10^12 vertices, and we must fail on the missing data, not on `reserve`.
std::size_t plausible(std::uint64_t declared, std::size_t bytes, std::size_t min_record_bytes)
{
    return static_cast<std::size_t>(
        std::min<std::uint64_t>(declared, bytes / std::max<std::size_t>(min_record_bytes, 1)));
}

/// Parses a whole token as a double (a leading '+' allowed, which from_chars refuses).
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

/// Parses a whole token (or, for OBJ's `i/t/n`, its part before the first '/') as an integer.
bool parse_integer(std::string_view token, std::int64_t& value, bool slash_ends = false)
{
    if (token.size() > 1 && token[0] == '+' && token[1] != '-')
        token.remove_prefix(1);
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    return ec == std::errc() && ptr != token.data() && (ptr == end || (slash_ends && *ptr == '/'));
}

/// A cursor over a text file that knows its line number, so that errors can name it.
class TextCursor
{
  public:
    TextCursor(std::string_view text, bool hash_comments)
        : p_(text.data()), end_(text.data() + text.size()), comments_(hash_comments)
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
double line_coordinate(TextCursor& in, const std::string& name)
{
    const std::string_view token = in.token_in_line();
    if (token.empty())
        fail_at(name, in.line(), "vertex has fewer than 3 coordinates");
    double value = 0.0;
    const std::errc ec = parse_double(token, value);
    if (ec == std::errc::result_out_of_range)
        fail_at(name, in.line(),
                "coordinate '" + std::string(token) + "' is out of the range of double");
    if (ec != std::errc())
        fail_at(name, in.line(), "cannot parse coordinate '" + std::string(token) + "'");
    if (!std::isfinite(value))
        fail_at(name, in.line(), "non-finite coordinate");
    return value;
}

// ---------------------------------------------------------------------------------------------
// OBJ
// ---------------------------------------------------------------------------------------------

RawFaces parse_obj(const std::string& name, std::string_view text, Mesh& mesh)
{
    RawFaces raw;
    raw.first_number = 1;
    std::unordered_map<std::string, int> group_of_name;
    int group = -1;

    TextCursor in(text, true);
    for (in.skip_blank(); !in.at_end(); in.next_line(), in.skip_blank())
    {
        const std::string_view key = in.token_in_line();
        if (key == "v")
        {
            const double x = line_coordinate(in, name);
            const double y = line_coordinate(in, name);
            mesh.add_vertex(Mesh::Point(x, y, line_coordinate(in, name)));
        }
        else if (key == "f")
        {
            const auto so_far = static_cast<std::int64_t>(mesh.n_vertices());
            raw.begin_face();
            for (std::string_view token = in.token_in_line(); !token.empty();
                 token = in.token_in_line())
            {
                std::int64_t index = 0;
                if (!parse_integer(token, index, true))
                    fail_at(name, in.line(),
                            "cannot parse face index '" + std::string(token) + "'");
                if (index == 0)
                    fail_at(name, in.line(), "face index 0 (OBJ counts vertices from 1)");
                if (index < 0 && so_far + index < 0)
                    fail_at(name, in.line(),
                            "relative face index " + std::to_string(index) + " out of range (" +
                                std::to_string(so_far) + " vertices so far)");
                raw.add_index(index > 0 ? index - 1 : so_far + index);
            }
            raw.end_face();
            raw.face_line.push_back(in.line());
            raw.face_group.push_back(group);
        }
        else if (key == "g" || key == "o")
        {
            const std::string group_name(in.rest_of_line());
            if (group_name.empty())
                group = -1;
            else
            {
                const auto [it, added] =
                    group_of_name.emplace(group_name, static_cast<int>(raw.group_names.size()));
                if (added)
                    raw.group_names.push_back(group_name);
                group = it->second;
            }
        }
        // Everything else (vt, vn, mtllib, usemtl, s, l, p, ...) carries nothing we keep.
    }
    if (mesh.n_vertices() == 0)
        fail(name, "not an OBJ file (no 'v' line)");
    return raw;
}

// ---------------------------------------------------------------------------------------------
// OFF
// ---------------------------------------------------------------------------------------------

/// Whether `keyword` is OFF with any of the prefixes ST, C and N (texture, colour, normal), in
/// the order Geomview's [ST][C][N]OFF gives them.
bool is_off_keyword(std::string_view keyword)
{
    for (const std::string_view prefix : {"ST", "C", "N"})
        if (keyword.substr(0, prefix.size()) == prefix)
            keyword.remove_prefix(prefix.size());
    return keyword == "OFF";
}

std::uint64_t off_count(TextCursor& in, const std::string& name, const char* what)
{
    const std::string_view token = in.token_in_line();
    std::int64_t count = 0;
    if (!parse_integer(token, count) || count < 0)
        fail_at(name, in.line(),
                std::string("bad ") + what + " count '" + std::string(token) + "' in OFF header");
    return static_cast<std::uint64_t>(count);
}

RawFaces parse_off(const std::string& name, std::string_view text, Mesh& mesh)
{
    TextCursor in(text, true);
    in.skip_blank();
    const std::string_view keyword = in.token_in_line();
    if (!is_off_keyword(keyword))
    {
        if (keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF")
            fail(name, "unsupported OFF variant '" + std::string(keyword) +
                           "' (only 3-D OFF with optional ST, C, N prefixes)");
        fail(name, "not an OFF file (no OFF keyword)");
    }
    // The counts may follow the keyword on its line or start a later one.
    TextCursor probe = in;
    const std::string_view next = probe.token_in_line();
    if (next == "BINARY")
        fail(name, "binary OFF is not supported");
    if (next.empty())
        in.skip_blank();

    const std::uint64_t n_vertices = off_count(in, name, "vertex");
    const std::uint64_t n_faces = off_count(in, name, "face");
    in.next_line(); // past the edge count, which is optional and unused
    if (n_vertices > static_cast<std::uint64_t>(INT_MAX))
        fail(name, "too many vertices (" + std::to_string(n_vertices) + ")");

    // The smallest vertex record is "0 0 0\n", the smallest face record "3 0 0 0\n".
    RawFaces raw;
    mesh.reserve(plausible(n_vertices, in.remaining(), 6), 0, 0);
    for (std::uint64_t k = 0; k < n_vertices; ++k)
    {
        in.skip_blank();
        if (in.at_end())
            fail(name, "truncated: only " + std::to_string(k) + " of " +
                           std::to_string(n_vertices) + " vertices");
        const double x = line_coordinate(in, name);
        const double y = line_coordinate(in, name);
        mesh.add_vertex(Mesh::Point(x, y, line_coordinate(in, name)));
        in.next_line(); // colours, normals, texture coordinates
    }

    const std::size_t faces = plausible(n_faces, in.remaining(), 8);
    raw.stream.reserve(4 * faces);
    raw.face_line.reserve(faces);
    for (std::uint64_t k = 0; k < n_faces; ++k)
    {
        in.skip_blank();
        if (in.at_end())
            fail(name, "truncated: only " + std::to_string(k) + " of " + std::to_string(n_faces) +
                           " faces");
        const std::size_t line = in.line();
        const std::string_view size_token = in.token_in_line();
        std::int64_t size = 0;
        if (!parse_integer(size_token, size) || size < 0)
            fail_at(name, line, "bad face vertex count '" + std::string(size_token) + "'");
        raw.begin_face();
        for (std::int64_t j = 0; j < size; ++j)
        {
            const std::string_view token = in.token_in_line();
            std::int64_t index = 0;
            if (token.empty())
                fail_at(name, line,
                        "face has fewer indices than its count " + std::to_string(size));
            if (!parse_integer(token, index))
                fail_at(name, line, "cannot parse face index '" + std::string(token) + "'");
            raw.add_index(index);
        }
        raw.end_face();
        raw.face_line.push_back(line);
        in.next_line(); // face colour
    }
    return raw;
}

// ---------------------------------------------------------------------------------------------
// PLY
// ---------------------------------------------------------------------------------------------

enum class Scalar
{
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Float32,
    Float64,
};

std::optional<Scalar> scalar_named(std::string_view s)
{
    if (s == "char" || s == "int8")
        return Scalar::Int8;
    if (s == "uchar" || s == "uint8")
        return Scalar::UInt8;
    if (s == "short" || s == "int16")
        return Scalar::Int16;
    if (s == "ushort" || s == "uint16")
        return Scalar::UInt16;
    if (s == "int" || s == "int32")
        return Scalar::Int32;
    if (s == "uint" || s == "uint32")
        return Scalar::UInt32;
    if (s == "float" || s == "float32")
        return Scalar::Float32;
    if (s == "double" || s == "float64")
        return Scalar::Float64;
    return std::nullopt;
}

std::size_t size_of(Scalar s)
{
    switch (s)
    {
    case Scalar::Int8:
    case Scalar::UInt8:
        return 1;
    case Scalar::Int16:
    case Scalar::UInt16:
        return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32:
        return 4;
    case Scalar::Float64:
        return 8;
    }
    return 0;
}

bool is_integer(Scalar s)
{
    return s != Scalar::Float32 && s != Scalar::Float64;
}

struct PlyProperty
{
    std::string name;
    Scalar type = Scalar::Float32;    // of the value, or of a list's items
    std::optional<Scalar> count_type; // set for a list
};

struct PlyElement
{
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;

    /// The fewest bytes a record can take: in binary the size of each value (of a list, its
    /// count alone); in ASCII a digit and a separator per property.
    std::size_t min_record_size(bool binary) const
    {
        std::size_t size = 0;
        for (const auto& p : properties)
            size += binary ? size_of(p.count_type.value_or(p.type)) : 2;
        return size;
    }
};

enum class PlyFormat
{
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
};

/// Reads binary PLY scalars. A read past the end yields 0 and clears ok(): the callers check
/// once per record and then say which record was cut off.
class ByteCursor
{
  public:
    ByteCursor(const char* begin, const char* end, bool swap) : p_(begin), end_(end), swap_(swap) {}

    bool ok() const { return ok_; }
    std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

    double real(Scalar s)
    {
        switch (s)
        {
        case Scalar::Float32:
            return load<float>();
        case Scalar::Float64:
            return load<double>();
        default:
            return static_cast<double>(integer(s));
        }
    }

    std::int64_t integer(Scalar s)
    {
        switch (s)
        {
        case Scalar::Int8:
            return load<std::int8_t>();
        case Scalar::UInt8:
            return load<std::uint8_t>();
        case Scalar::Int16:
            return load<std::int16_t>();
        case Scalar::UInt16:
            return load<std::uint16_t>();
        case Scalar::Int32:
            return load<std::int32_t>();
        case Scalar::UInt32:
            return load<std::uint32_t>();
        default:
            return 0; // the header check admits only integer types here
        }
    }

    void skip(const PlyProperty& p)
    {
        if (!p.count_type)
            skip(size_of(p.type));
        else
        {
            const std::int64_t n = integer(*p.count_type);
            if (n < 0 || static_cast<std::uint64_t>(n) > remaining() / size_of(p.type))
                exhaust();
            else
                skip(static_cast<std::size_t>(n) * size_of(p.type));
        }
    }

  private:
    void exhaust()
    {
        ok_ = false;
        p_ = end_;
    }

    void skip(std::size_t bytes)
    {
        if (bytes > remaining())
            exhaust();
        else
            p_ += bytes;
    }

    template <typename T> T load()
    {
        if (sizeof(T) > remaining())
        {
            exhaust();
            return T(0);
        }
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, p_, sizeof(T));
        p_ += sizeof(T);
        if (swap_)
            std::reverse(bytes, bytes + sizeof(T));
        T value;
        std::memcpy(&value, bytes, sizeof(T));
        return value;
    }

    const char* p_;
    const char* end_;
    bool swap_;
    bool ok_ = true;
};

bool host_is_little_endian()
{
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

struct PlyHeader
{
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
};

PlyHeader parse_ply_header(const std::string& name, TextCursor& in)
{
    if (in.token_in_line() != "ply" || !in.token_in_line().empty())
        fail(name, "not a PLY file (no 'ply' magic)");
    in.next_line();

    PlyHeader header;
    bool have_format = false;
    for (in.skip_blank(); !in.at_end(); in.next_line(), in.skip_blank())
    {
        const std::size_t line = in.line();
        const std::string_view key = in.token_in_line();
        if (key == "format")
        {
            const std::string_view format = in.token_in_line();
            if (format == "ascii")
                header.format = PlyFormat::Ascii;
            else if (format == "binary_little_endian")
                header.format = PlyFormat::BinaryLittleEndian;
            else if (format == "binary_big_endian")
                header.format = PlyFormat::BinaryBigEndian;
            else
                fail_at(name, line, "unknown PLY format '" + std::string(format) + "'");
            have_format = true;
        }
        else if (key == "element")
        {
            PlyElement element;
            element.name = std::string(in.token_in_line());
            const std::string_view count = in.token_in_line();
            std::int64_t n = 0;
            if (element.name.empty() || !parse_integer(count, n) || n < 0)
                fail_at(name, line, "bad element line");
            element.count = static_cast<std::uint64_t>(n);
            header.elements.push_back(std::move(element));
        }
        else if (key == "property")
        {
            if (header.elements.empty())
                fail_at(name, line, "property before any element");
            PlyProperty property;
            std::string_view type = in.token_in_line();
            if (type == "list")
            {
                const std::string_view count_type = in.token_in_line();
                property.count_type = scalar_named(count_type);
                if (!property.count_type || !is_integer(*property.count_type))
                    fail_at(name, line,
                            "list count type '" + std::string(count_type) +
                                "' is not an integer type");
                type = in.token_in_line();
            }
            const auto scalar = scalar_named(type);
            if (!scalar)
                fail_at(name, line, "unknown property type '" + std::string(type) + "'");
            property.type = *scalar;
            property.name = std::string(in.token_in_line());
            if (property.name.empty())
                fail_at(name, line, "property without a name");
            header.elements.back().properties.push_back(std::move(property));
        }
        else if (key == "end_header")
        {
            if (!have_format)
                fail(name, "PLY header has no format line");
            in.next_line();
            return header;
        }
        else if (key != "comment" && key != "obj_info")
            fail_at(name, line, "unexpected '" + std::string(key) + "' in PLY header");
    }
    fail(name, "PLY header has no end_header");
}

/// Where the vertex and face data sit in their elements' records.
struct PlyLayout
{
    const PlyElement* vertex = nullptr;
    const PlyElement* face = nullptr;
    std::vector<int> axis;   // per vertex property: 0, 1, 2 for x, y, z, 3 for quality, −1 for
                             // the others
    std::size_t indices = 0; // position of the vertex index list among the face properties

    bool has_quality() const { return std::find(axis.begin(), axis.end(), 3) != axis.end(); }
};

PlyLayout ply_layout(const std::string& name, const PlyHeader& header)
{
    PlyLayout layout;
    for (const auto& e : header.elements)
    {
        if (e.name == "vertex" && !layout.vertex)
            layout.vertex = &e;
        else if (e.name == "face" && !layout.face)
            layout.face = &e;
    }
    if (!layout.vertex)
        fail(name, "PLY file has no vertex element");
    if (!layout.face)
        fail(name, "no face (PLY file has no face element)");
    if (layout.vertex->count > static_cast<std::uint64_t>(INT_MAX))
        fail(name, "too many vertices (" + std::to_string(layout.vertex->count) + ")");

    const auto& vertex_props = layout.vertex->properties;
    layout.axis.assign(vertex_props.size(), -1);
    const char* axes[3] = {"x", "y", "z"};
    for (int c = 0; c < 3; ++c)
    {
        const auto it =
            std::find_if(vertex_props.begin(), vertex_props.end(),
                         [&](const PlyProperty& p) { return p.name == axes[c] && !p.count_type; });
        if (it == vertex_props.end())
            fail(name, std::string("vertex element has no scalar property '") + axes[c] + "'");
        layout.axis[static_cast<std::size_t>(it - vertex_props.begin())] = c;
    }
    const auto quality = std::find_if(vertex_props.begin(), vertex_props.end(), [](const PlyProperty& p)
                                      { return p.name == "quality" && !p.count_type; });
    if (quality != vertex_props.end())
        layout.axis[static_cast<std::size_t>(quality - vertex_props.begin())] = 3;

    const auto& props = layout.face->properties;
    const auto it = std::find_if(
        props.begin(), props.end(),
        [](const PlyProperty& p)
        { return p.count_type && (p.name == "vertex_indices" || p.name == "vertex_index"); });
    if (it == props.end())
        fail(name, "face element has no list property 'vertex_indices' or 'vertex_index'");
    if (!is_integer(it->type))
        fail(name, "face vertex indices are not of an integer type");
    layout.indices = static_cast<std::size_t>(it - props.begin());
    return layout;
}

[[noreturn]] void fail_truncated(const std::string& name, const PlyElement& e, std::uint64_t k)
{
    fail(name, "truncated: only " + std::to_string(k) + " of " + std::to_string(e.count) + " '" +
                   e.name + "' elements");
}

void read_ply_binary(const std::string& name, const PlyHeader& header, const PlyLayout& layout,
                     ByteCursor in, Mesh& mesh, RawFaces& raw, std::vector<double>& quality)
{
    for (const auto& e : header.elements)
    {
        // An element without properties takes no bytes however large its count.
        if (e.properties.empty())
            continue;
        const std::size_t plausible_count =
            plausible(e.count, in.remaining(), e.min_record_size(true));
        if (&e == layout.vertex)
        {
            mesh.reserve(plausible_count, 0, 0);
            for (std::uint64_t k = 0; k < e.count; ++k)
            {
                double xyzq[4] = {0.0, 0.0, 0.0, 0.0};
                for (std::size_t j = 0; j < e.properties.size(); ++j)
                {
                    if (layout.axis[j] >= 0)
                        xyzq[layout.axis[j]] = in.real(e.properties[j].type);
                    else
                        in.skip(e.properties[j]);
                }
                if (!in.ok())
                    fail_truncated(name, e, k);
                if (!std::isfinite(xyzq[0]) || !std::isfinite(xyzq[1]) || !std::isfinite(xyzq[2]))
                    fail(name, "vertex " + std::to_string(k) + ": non-finite coordinate");
                mesh.add_vertex(Mesh::Point(xyzq[0], xyzq[1], xyzq[2]));
                if (layout.has_quality())
                    quality.push_back(xyzq[3]);
            }
        }
        else if (&e == layout.face)
        {
            raw.stream.reserve(4 * plausible_count);
            for (std::uint64_t k = 0; k < e.count; ++k)
            {
                raw.begin_face();
                for (std::size_t j = 0; j < e.properties.size(); ++j)
                {
                    const auto& p = e.properties[j];
                    if (j != layout.indices)
                    {
                        in.skip(p);
                        continue;
                    }
                    const std::int64_t n = in.integer(*p.count_type);
                    if (n < 0)
                        fail(name, "face " + std::to_string(k) + ": negative vertex count");
                    if (static_cast<std::uint64_t>(n) > in.remaining() / size_of(p.type))
                        fail_truncated(name, e, k);
                    for (std::int64_t i = 0; i < n; ++i)
                        raw.add_index(in.integer(p.type));
                }
                if (!in.ok())
                    fail_truncated(name, e, k);
                raw.end_face();
            }
        }
        else
        {
            for (std::uint64_t k = 0; k < e.count && in.ok(); ++k)
                for (const auto& p : e.properties)
                    in.skip(p);
            if (!in.ok())
                fail(name, "truncated: the file ends in the '" + e.name + "' elements");
        }
    }
}

/// The next ASCII PLY value as a double; `k` and `e` name the record for a truncation error.
double ascii_real(const std::string& name, TextCursor& in, const PlyElement& e, std::uint64_t k)
{
    const std::string_view token = in.token();
    if (token.empty())
        fail_truncated(name, e, k);
    double value = 0.0;
    if (parse_double(token, value) != std::errc())
        fail_at(name, in.line(), "cannot parse number '" + std::string(token) + "'");
    return value;
}

std::int64_t ascii_integer(const std::string& name, TextCursor& in, const PlyElement& e,
                           std::uint64_t k)
{
    const std::string_view token = in.token();
    if (token.empty())
        fail_truncated(name, e, k);
    std::int64_t value = 0;
    if (!parse_integer(token, value))
        fail_at(name, in.line(), "cannot parse integer '" + std::string(token) + "'");
    return value;
}

void skip_ascii(const std::string& name, TextCursor& in, const PlyElement& e, std::uint64_t k,
                const PlyProperty& p)
{
    const std::int64_t n = p.count_type ? ascii_integer(name, in, e, k) : 1;
    for (std::int64_t i = 0; i < n; ++i)
        if (in.token().empty())
            fail_truncated(name, e, k);
}

void read_ply_ascii(const std::string& name, const PlyHeader& header, const PlyLayout& layout,
                    TextCursor& in, Mesh& mesh, RawFaces& raw, std::vector<double>& quality)
{
    for (const auto& e : header.elements)
    {
        if (e.properties.empty())
            continue;
        const std::size_t plausible_count =
            plausible(e.count, in.remaining(), e.min_record_size(false));
        if (&e == layout.vertex)
        {
            mesh.reserve(plausible_count, 0, 0);
            for (std::uint64_t k = 0; k < e.count; ++k)
            {
                double xyzq[4] = {0.0, 0.0, 0.0, 0.0};
                for (std::size_t j = 0; j < e.properties.size(); ++j)
                {
                    if (layout.axis[j] < 0)
                    {
                        skip_ascii(name, in, e, k, e.properties[j]);
                        continue;
                    }
                    xyzq[layout.axis[j]] = ascii_real(name, in, e, k);
                    if (layout.axis[j] < 3 && !std::isfinite(xyzq[layout.axis[j]]))
                        fail_at(name, in.line(), "non-finite coordinate");
                }
                mesh.add_vertex(Mesh::Point(xyzq[0], xyzq[1], xyzq[2]));
                if (layout.has_quality())
                    quality.push_back(xyzq[3]);
            }
        }
        else if (&e == layout.face)
        {
            raw.stream.reserve(4 * plausible_count);
            raw.face_line.reserve(plausible_count);
            for (std::uint64_t k = 0; k < e.count; ++k)
            {
                in.skip_blank();
                raw.face_line.push_back(in.line());
                raw.begin_face();
                for (std::size_t j = 0; j < e.properties.size(); ++j)
                {
                    const auto& p = e.properties[j];
                    if (j != layout.indices)
                    {
                        skip_ascii(name, in, e, k, p);
                        continue;
                    }
                    const std::int64_t n = ascii_integer(name, in, e, k);
                    if (n < 0)
                        fail_at(name, in.line(), "negative face vertex count");
                    for (std::int64_t i = 0; i < n; ++i)
                        raw.add_index(ascii_integer(name, in, e, k));
                }
                raw.end_face();
            }
        }
        else
        {
            for (std::uint64_t k = 0; k < e.count; ++k)
                for (const auto& p : e.properties)
                    skip_ascii(name, in, e, k, p);
        }
    }
}

RawFaces parse_ply(const std::string& name, std::string_view text, Mesh& mesh,
                   std::vector<double>& quality)
{
    TextCursor in(text, false);
    const PlyHeader header = parse_ply_header(name, in);
    const PlyLayout layout = ply_layout(name, header);
    RawFaces raw;
    if (header.format == PlyFormat::Ascii)
        read_ply_ascii(name, header, layout, in, mesh, raw, quality);
    else
    {
        const bool file_little = header.format == PlyFormat::BinaryLittleEndian;
        read_ply_binary(name, header, layout,
                        ByteCursor(in.position(), text.data() + text.size(),
                                   file_little != host_is_little_endian()),
                        mesh, raw, quality);
    }
    return raw;
}

// ---------------------------------------------------------------------------------------------
// STL
// ---------------------------------------------------------------------------------------------

/// Lets OpenMesh's STL reader (which merges equal corner points into shared vertices) add its
/// vertices to the mesh but only record its faces, so that STL faces go through the same checks
/// and non-manifold policy as every other format.
class StlRecorder : public OpenMesh::IO::ImporterT<Mesh>
{
  public:
    StlRecorder(Mesh& mesh, RawFaces& raw) : OpenMesh::IO::ImporterT<Mesh>(mesh), raw_(raw) {}

    using OpenMesh::IO::ImporterT<Mesh>::add_face;

    OpenMesh::FaceHandle add_face(const VHandles& corners) override
    {
        raw_.begin_face();
        for (const auto v : corners)
            raw_.add_index(v.idx());
        raw_.end_face();
        return OpenMesh::FaceHandle();
    }

  private:
    RawFaces& raw_;
};

RawFaces read_stl(const fs::path& path, const std::string& name, Mesh& mesh)
{
    check_openable(path, name);
    RawFaces raw;
    StlRecorder recorder(mesh, raw);
    OpenMesh::IO::Options options;
    bool read = false;
    {
        SilenceOmerr quiet;
        read = OpenMesh::IO::IOManager().read(path.string(), recorder, options);
    }
    if (!read)
        fail(name, "not a readable STL file");
    return raw;
}

// ---------------------------------------------------------------------------------------------
// Building the half-edge mesh
// ---------------------------------------------------------------------------------------------

bool repeats_vertex(const int* begin, const int* end, std::vector<int>& scratch)
{
    if (end - begin == 3)
        return begin[0] == begin[1] || begin[1] == begin[2] || begin[0] == begin[2];
    scratch.assign(begin, end);
    std::sort(scratch.begin(), scratch.end());
    return std::adjacent_find(scratch.begin(), scratch.end()) != scratch.end();
}

/// Adds the faces to `result.mesh`, which holds the file's vertices, and reports what it did.
void add_faces(const std::string& name, const RawFaces& raw, const ReadOptions& options,
               MeshFile& result)
{
    Mesh& mesh = result.mesh;
    const std::size_t n_file = mesh.n_vertices();
    if (raw.n_faces == 0)
        fail(name, "no face");
    if (n_file > static_cast<std::size_t>(INT_MAX))
        fail(name, "too many vertices (" + std::to_string(n_file) + ")");

    const auto where = [&](std::size_t f)
    {
        return raw.face_line.empty() ? "face " + std::to_string(f + raw.first_number)
                                     : "line " + std::to_string(raw.face_line[f]);
    };

    // Validate everything before building anything, and count the triangles for reserve().
    std::size_t n_triangles = 0;
    raw.for_each_face(
        [&](std::size_t f, const int* begin, const int* end)
        {
            const auto size = static_cast<std::size_t>(end - begin);
            if (size < 3)
                fail(name, where(f) + ": face has only " +
                               counted(size, "vertex index", "vertex indices"));
            for (const int* i = begin; i != end; ++i)
                if (*i < 0 || static_cast<std::size_t>(*i) >= n_file)
                {
                    const std::int64_t index = *i == INT_MIN ? raw.huge_index : *i;
                    fail(name, where(f) + ": face index " +
                                   std::to_string(index + raw.first_number) + " out of range (" +
                                   counted(n_file, "vertex", "vertices") + ")");
                }
            n_triangles += size - 2;
        });

    // A closed triangle mesh has 3F/2 edges; open ones have a few more, which reserve tolerates.
    mesh.reserve(n_file, n_triangles * 3 / 2 + 3, n_triangles);

    const bool grouped = !raw.group_names.empty();
    if (grouped)
        result.groups.of_face.reserve(n_triangles);
    std::size_t polygons = 0, polygon_triangles = 0, dropped = 0, split = 0;
    std::vector<int> scratch;
    {
        SilenceOmerr quiet;
        raw.for_each_face(
            [&](std::size_t f, const int* begin, const int* end)
            {
                if (repeats_vertex(begin, end, scratch))
                {
                    ++dropped;
                    return;
                }
                const auto size = static_cast<std::size_t>(end - begin);
                if (size > 3)
                {
                    ++polygons;
                    polygon_triangles += size - 2;
                }
                for (std::size_t i = 1; i + 1 < size; ++i)
                {
                    Mesh::VertexHandle triangle[3] = {Mesh::VertexHandle(begin[0]),
                                                      Mesh::VertexHandle(begin[i]),
                                                      Mesh::VertexHandle(begin[i + 1])};
                    if (!mesh.add_face(triangle[0], triangle[1], triangle[2]).is_valid())
                    {
                        if (options.non_manifold == NonManifoldPolicy::Refuse)
                            throw InvalidInput(
                                name + ": " + where(f) +
                                (raw.face_line.empty()
                                     ? std::string()
                                     : ": face " + std::to_string(f + raw.first_number)) +
                                " would make an edge or vertex non-manifold");
                        ++split;
                        for (auto& v : triangle)
                        {
                            result.split_from.push_back(v.idx());
                            const Mesh::Point p =
                                mesh.point(v); // a copy: add_vertex may reallocate
                            v = mesh.add_vertex(p);
                        }
                        mesh.add_face(triangle[0], triangle[1], triangle[2]);
                    }
                    if (grouped)
                        result.groups.of_face.push_back(raw.face_group[f]);
                }
            });
    }
    if (mesh.n_faces() == 0)
        fail(name, "no face left after dropping " + counted(dropped, "face that repeats a vertex",
                                                            "faces that repeat a vertex"));

    if (grouped)
        result.groups.names = raw.group_names;
    result.file_vertices = n_file;
    if (polygons > 0)
        result.notices.push_back(name + ": " + counted(polygons, "polygon", "polygons") +
                                 " with more than 3 vertices triangulated as fans into " +
                                 counted(polygon_triangles, "triangle", "triangles"));
    if (dropped > 0)
        result.notices.push_back(
            name + ": dropped " +
            counted(dropped, "face that repeats a vertex", "faces that repeat a vertex"));
    if (split > 0)
        result.notices.push_back(name + ": " + counted(split, "face", "faces") +
                                 " at non-manifold edges or vertices got their own copies of " +
                                 counted(result.split_from.size(), "vertex", "vertices") +
                                 " (appended after the file's " + std::to_string(n_file) + ")");
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

/// A new, empty file next to the target, named uniquely and ending in `extension` (OpenMesh
/// picks the STL writer by it). It is removed on destruction unless it was renamed over the
/// target, so no failure leaves a partial file behind.
class TempFile
{
  public:
    TempFile(const fs::path& target, const std::string& name, const std::string& extension)
        : name_(name)
    {
        std::random_device entropy;
        std::mt19937_64 random((static_cast<std::uint64_t>(entropy()) << 32) ^ entropy());
        for (int attempt = 0; attempt < 100; ++attempt)
        {
            char suffix[17];
            std::snprintf(suffix, sizeof suffix, "%016llx",
                          static_cast<unsigned long long>(random()));
            path_ = target.parent_path() /
                    ("." + target.filename().string() + ".tmp-" + suffix + extension);
            // "x": create exclusively, so that two writers never share a temporary file.
            if (std::FILE* file = std::fopen(path_.string().c_str(), "wbx"))
            {
                std::fclose(file);
                return;
            }
            if (errno != EEXIST)
                break;
        }
        const int error = errno;
        const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
        throw IoError(name_ + ": cannot write: cannot create a file in " + dir.string() + ": " +
                      errno_text(error));
    }

    ~TempFile()
    {
        if (!committed_)
        {
            std::error_code ec;
            fs::remove(path_, ec);
        }
    }

    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;

    const fs::path& path() const { return path_; }

    void rename_to(const fs::path& target)
    {
        std::error_code ec;
        fs::rename(path_, target, ec);
        if (ec)
            throw IoError(name_ + ": cannot write: cannot replace the file: " + ec.message());
        committed_ = true;
    }

  private:
    std::string name_;
    fs::path path_;
    bool committed_ = false;
};

[[noreturn]] void fail_writing(const std::string& name)
{
    const int error = errno;
    throw IoError(name + ": cannot write: " +
                  (error != 0 ? errno_text(error) : std::string("the output stream failed")));
}

/// Runs `write` on a binary stream into `temp`, then checks that everything reached the file.
void write_stream(const TempFile& temp, const std::string& name,
                  const std::function<void(std::ostream&)>& write)
{
    errno = 0;
    std::ofstream out(temp.path(), std::ios::binary | std::ios::trunc);
    if (!out)
        fail_writing(name);
    write(out);
    out.flush();
    if (!out)
        fail_writing(name);
    out.close();
    if (out.fail())
        fail_writing(name);
}

/// Buffers output and hands it to the stream in large chunks; numbers in shortest round-trip form.
class Output
{
  public:
    Output(std::ostream& out, const std::string& name) : out_(out), name_(name)
    {
        buffer_.reserve(chunk + 64);
    }

    void text(std::string_view s)
    {
        buffer_.append(s);
        drain_if_full();
    }

    void number(double x) { put_chars(x); }
    void number(std::size_t x) { put_chars(x); }
    void number(int x) { put_chars(x); }

    /// Appends the bytes of `value` in little-endian order whatever the host's order.
    template <typename T> void little_endian(T value)
    {
        static_assert(sizeof(T) == 1 || sizeof(T) == 4 || sizeof(T) == 8, "unsupported size");
        using Bits =
            std::conditional_t<sizeof(T) == 8, std::uint64_t,
                               std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint8_t>>;
        Bits bits;
        std::memcpy(&bits, &value, sizeof(T));
        for (std::size_t i = 0; i < sizeof(T); ++i)
            buffer_.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
        drain_if_full();
    }

    void drain()
    {
        out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
        if (!out_)
            fail_writing(name_);
        buffer_.clear();
    }

  private:
    static constexpr std::size_t chunk = std::size_t(1) << 20;

    template <typename T> void put_chars(T x)
    {
        char chars[32];
        const auto [end, ec] = std::to_chars(chars, chars + sizeof chars, x);
        buffer_.append(chars, end);
        drain_if_full();
    }

    void drain_if_full()
    {
        if (buffer_.size() >= chunk)
            drain();
    }

    std::ostream& out_;
    const std::string& name_;
    std::string buffer_;
};

Mesh::Point finite_point(const Mesh& mesh, std::size_t k, const std::string& name)
{
    const Mesh::Point& p = mesh.point(Mesh::VertexHandle(static_cast<int>(k)));
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        throw IoError(name + ": cannot write: vertex " + std::to_string(k) +
                      " has a non-finite coordinate");
    return p;
}

std::size_t count_faces(const Mesh& mesh)
{
    const auto faces = mesh.faces();
    return static_cast<std::size_t>(std::distance(faces.begin(), faces.end()));
}

void check_groups(const Mesh& mesh, const FaceGroups& groups, const std::string& name)
{
    if (groups.of_face.empty())
        return;
    if (groups.of_face.size() != mesh.n_faces())
        throw InvalidInput("write_mesh: " + name + ": groups.of_face has " +
                           std::to_string(groups.of_face.size()) + " entries for " +
                           std::to_string(mesh.n_faces()) + " faces");
    for (const int g : groups.of_face)
        if (g < -1 || g >= static_cast<int>(groups.names.size()))
            throw InvalidInput("write_mesh: " + name + ": groups.of_face holds " +
                               std::to_string(g) + " but there are " +
                               counted(groups.names.size(), "group name", "group names"));
    // read_mesh trims a `g` line and stops it at '#': other names would come back changed.
    const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
    const auto unreadable =
        std::find_if(groups.names.begin(), groups.names.end(),
                     [&](const std::string& group)
                     {
                         return group.empty() ||
                                group.find_first_of("#\r\n") != std::string::npos ||
                                is_space(group.front()) || is_space(group.back());
                     });
    if (unreadable != groups.names.end())
        throw InvalidInput(
            "write_mesh: " + name + ": group name '" + *unreadable +
            "' would not read back (empty, '#', line break or white space at an end)");
}

// "x y z\n" in shortest round-trip form: the vertex line of OBJ and OFF.
void ascii_point(Output& out, const Mesh::Point& p)
{
    out.number(p[0]);
    out.text(" ");
    out.number(p[1]);
    out.text(" ");
    out.number(p[2]);
    out.text("\n");
}

// " i j k\n", the face's vertex indices counted from `base` (1 for OBJ, 0 for OFF).
void ascii_face(Output& out, const Mesh& mesh, Mesh::FaceHandle f, int base)
{
    for (const auto v : mesh.fv_range(f))
    {
        out.text(" ");
        out.number(v.idx() + base);
    }
    out.text("\n");
}

void write_obj(Output& out, const Mesh& mesh, const FaceGroups& groups, const std::string& name)
{
    for (std::size_t k = 0; k < mesh.n_vertices(); ++k)
    {
        out.text("v ");
        ascii_point(out, finite_point(mesh, k, name));
    }
    const bool grouped = !groups.of_face.empty();
    int group = -1;
    for (const auto f : mesh.faces())
    {
        if (grouped && groups.of_face[static_cast<std::size_t>(f.idx())] != group)
        {
            group = groups.of_face[static_cast<std::size_t>(f.idx())];
            // A bare 'g' returns to "no group", as read_mesh reads it.
            out.text(group < 0 ? "g\n"
                               : "g " + groups.names[static_cast<std::size_t>(group)] + "\n");
        }
        out.text("f");
        ascii_face(out, mesh, f, 1);
    }
}

void write_off(Output& out, const Mesh& mesh, const std::string& name)
{
    out.text("OFF\n");
    out.number(mesh.n_vertices());
    out.text(" ");
    out.number(count_faces(mesh));
    out.text(" 0\n");
    for (std::size_t k = 0; k < mesh.n_vertices(); ++k)
        ascii_point(out, finite_point(mesh, k, name));
    for (const auto f : mesh.faces())
    {
        out.text("3");
        ascii_face(out, mesh, f, 0);
    }
}

void write_ply(Output& out, const Mesh& mesh, const std::string& name, const VertexField& field = {})
{
    const bool quality = !field.quality.empty();
    const bool color = !field.color.empty();
    out.text("ply\nformat binary_little_endian 1.0\nelement vertex ");
    out.number(mesh.n_vertices());
    out.text("\nproperty double x\nproperty double y\nproperty double z\n");
    if (quality)
        out.text("property double quality\n");
    if (color)
        out.text("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    out.text("element face ");
    out.number(count_faces(mesh));
    out.text("\nproperty list uchar int vertex_indices\nend_header\n");
    for (std::size_t k = 0; k < mesh.n_vertices(); ++k)
    {
        const Mesh::Point p = finite_point(mesh, k, name);
        out.little_endian(p[0]);
        out.little_endian(p[1]);
        out.little_endian(p[2]);
        if (quality)
            out.little_endian(field.quality[k]);
        if (color)
            for (std::uint8_t c : field.color[k])
                out.little_endian(c);
    }
    for (const auto f : mesh.faces())
    {
        out.little_endian(std::uint8_t{3});
        for (const auto v : mesh.fv_range(f))
            out.little_endian(static_cast<std::int32_t>(v.idx()));
    }
}

} // namespace

VertexIndices FaceGroups::vertices(const Mesh& mesh, std::string_view name) const
{
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
    {
        std::string message = "FaceGroups::vertices: no group '" + std::string(name) + "'";
        if (names.empty())
            message += "; there are no groups";
        else
        {
            constexpr std::size_t listed = 30;
            message += "; the groups are ";
            for (std::size_t k = 0; k < std::min(names.size(), listed); ++k)
            {
                if (k > 0)
                    message += ", ";
                message += names[k];
            }
            if (names.size() > listed)
                message += " and " + std::to_string(names.size() - listed) + " more";
        }
        throw InvalidInput(message);
    }
    if (of_face.size() != mesh.n_faces())
        throw InvalidInput("FaceGroups::vertices: of_face has " + std::to_string(of_face.size()) +
                           " entries for " + std::to_string(mesh.n_faces()) + " faces");

    const int group = static_cast<int>(it - names.begin());
    VertexIndices result;
    for (const auto f : mesh.faces())
        if (of_face[static_cast<std::size_t>(f.idx())] == group)
            for (const auto v : mesh.fv_range(f))
                result.push_back(v.idx());
    std::sort(result.begin(), result.end());
    result.erase(std::unique(result.begin(), result.end()), result.end());
    return result;
}

bool has_mesh_extension(const std::filesystem::path& path)
{
    const std::string extension = lower(path.extension().string());
    return extension == ".obj" || extension == ".off" || extension == ".ply" || extension == ".stl";
}

MeshFile read_mesh(const std::filesystem::path& path, const ReadOptions& options)
{
    const std::string name = path.string();
    const std::string extension = lower(path.extension().string());
    // The parsers add the vertices to the mesh at once (a Mesh cannot be moved, only copied);
    // the file's text is released before the faces are added.
    MeshFile result;
    RawFaces faces;
    if (extension == ".obj")
        faces = parse_obj(name, FileText(path, name).view(), result.mesh);
    else if (extension == ".off")
        faces = parse_off(name, FileText(path, name).view(), result.mesh);
    else if (extension == ".ply")
        faces = parse_ply(name, FileText(path, name).view(), result.mesh, result.quality);
    else if (extension == ".stl")
        faces = read_stl(path, name, result.mesh);
    else
        fail(name, "unknown extension '" + path.extension().string() +
                       "' (expected .obj, .off, .ply or .stl)");
    add_faces(name, faces, options, result);
    if (!result.quality.empty())
        for (const int original : result.split_from)
            result.quality.push_back(result.quality[static_cast<std::size_t>(original)]);
    return result;
}

void write_mesh(const std::filesystem::path& path, const Mesh& mesh, const FaceGroups& groups)
{
    const std::string name = path.string();
    const std::string extension = lower(path.extension().string());
    if (!has_mesh_extension(path))
        fail(name, "cannot write: unknown extension '" + path.extension().string() +
                       "' (expected .obj, .off, .ply or .stl)");
    if (extension == ".obj")
        check_groups(mesh, groups, name);

    TempFile temp(path, name, extension);
    if (extension == ".stl")
    {
        for (std::size_t k = 0; k < mesh.n_vertices(); ++k)
            finite_point(mesh, k, name);
        bool written = false;
        {
            SilenceOmerr quiet;
            written =
                OpenMesh::IO::write_mesh(mesh, temp.path().string(), OpenMesh::IO::Options::Binary);
        }
        if (!written)
            fail(name, "cannot write: OpenMesh's STL writer failed");
    }
    else
    {
        write_stream(temp, name,
                     [&](std::ostream& stream)
                     {
                         Output out(stream, name);
                         if (extension == ".obj")
                             write_obj(out, mesh, groups, name);
                         else if (extension == ".off")
                             write_off(out, mesh, name);
                         else
                             write_ply(out, mesh, name);
                         out.drain();
                     });
    }
    temp.rename_to(path);
}

void write_mesh_with_field(const std::filesystem::path& path, const Mesh& mesh,
                           const VertexField& field)
{
    const std::string name = path.string();
    if (lower(path.extension().string()) != ".ply")
        fail(name, "cannot write: vertex fields are written as PLY (expected .ply)");
    const std::size_t n = mesh.n_vertices();
    if ((!field.quality.empty() && field.quality.size() != n) ||
        (!field.color.empty() && field.color.size() != n))
        throw InvalidInput(name + ": cannot write: the vertex field has " +
                           std::to_string(std::max(field.quality.size(), field.color.size())) +
                           " values for " + std::to_string(n) + " vertices");
    for (std::size_t k = 0; k < field.quality.size(); ++k)
        if (!std::isfinite(field.quality[k]))
            throw InvalidInput(name + ": cannot write: the quality of vertex " + std::to_string(k) +
                               " is not finite");
    TempFile temp(path, name, ".ply");
    write_stream(temp, name,
                 [&](std::ostream& stream)
                 {
                     Output out(stream, name);
                     write_ply(out, mesh, name, field);
                     out.drain();
                 });
    temp.rename_to(path);
}

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write)
{
    const std::string name = path.string();
    TempFile temp(path, name, path.extension().string());
    write_stream(temp, name, write);
    temp.rename_to(path);
}

} // namespace lapdeform
