// PLY: the reader (ascii, binary_little_endian, binary_big_endian) and the binary writer. The
// properties a deformation keeps (PlyAttributes) are held as the binary little-endian records the
// writer writes back, whichever format they were read from.

#include "formats.h"

#include <cfloat>
#include <climits>
#include <cstdint>
#include <cmath>
#include <iterator>
#include <optional>

namespace lapdeform::io {
namespace {

enum class Scalar  // in the order of kScalarTypes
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

struct ScalarType
{
    std::string_view name;  // as the writer declares it
    std::string_view alias; // the sized spelling a header may use instead
    std::size_t size;       // bytes in a binary record
};

/// Indexed by Scalar.
constexpr ScalarType kScalarTypes[] = {
    {"char", "int8", 1}, {"uchar", "uint8", 1}, {"short", "int16", 2},   {"ushort", "uint16", 2},
    {"int", "int32", 4}, {"uint", "uint32", 4}, {"float", "float32", 4}, {"double", "float64", 8},
};

const ScalarType& type_of(Scalar s)
{
    return kScalarTypes[static_cast<std::size_t>(s)];
}

std::optional<Scalar> scalar_named(std::string_view s)
{
    for (std::size_t i = 0; i < std::size(kScalarTypes); ++i)
        if (s == kScalarTypes[i].name || s == kScalarTypes[i].alias)
            return static_cast<Scalar>(i);
    return std::nullopt;
}

std::size_t size_of(Scalar s)
{
    return type_of(s).size;
}

bool is_integer(Scalar s)
{
    return s != Scalar::Float32 && s != Scalar::Float64;
}

std::string_view name_of(Scalar s)
{
    return type_of(s).name;
}

/// Whether the integer `v` is a value of the integer type `s`.
bool fits(Scalar s, std::int64_t v)
{
    switch (s)
    {
    case Scalar::Int8:
        return v >= INT8_MIN && v <= INT8_MAX;
    case Scalar::UInt8:
        return v >= 0 && v <= UINT8_MAX;
    case Scalar::Int16:
        return v >= INT16_MIN && v <= INT16_MAX;
    case Scalar::UInt16:
        return v >= 0 && v <= UINT16_MAX;
    case Scalar::Int32:
        return v >= INT32_MIN && v <= INT32_MAX;
    case Scalar::UInt32:
        return v >= 0 && v <= static_cast<std::int64_t>(UINT32_MAX);
    default:
        return true;
    }
}

bool host_is_little_endian()
{
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

template <typename T> void append_little_endian(std::string& record, T value)
{
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (!host_is_little_endian())
        std::reverse(bytes, bytes + sizeof(T));
    record.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

/// Appends `value` to a kept record as the little-endian bytes of `s`. An integer type's value
/// comes from a value of that type (through a double, exactly).
void append_value(std::string& record, Scalar s, double value)
{
    switch (s)
    {
    case Scalar::Int8:
        return append_little_endian(record, static_cast<std::int8_t>(value));
    case Scalar::UInt8:
        return append_little_endian(record, static_cast<std::uint8_t>(value));
    case Scalar::Int16:
        return append_little_endian(record, static_cast<std::int16_t>(value));
    case Scalar::UInt16:
        return append_little_endian(record, static_cast<std::uint16_t>(value));
    case Scalar::Int32:
        return append_little_endian(record, static_cast<std::int32_t>(value));
    case Scalar::UInt32:
        return append_little_endian(record, static_cast<std::uint32_t>(value));
    case Scalar::Float32:
        return append_little_endian(record, static_cast<float>(value));
    case Scalar::Float64:
        return append_little_endian(record, value);
    }
}

struct PlyProperty
{
    std::string name;
    Scalar type = Scalar::Float32;    // of the value, or of a list's items
    std::optional<Scalar> count_type; // set for a list

    /// As a header declares it after `property `, with the types' canonical names.
    std::string declaration() const
    {
        std::string d = count_type ? "list " + std::string(name_of(*count_type)) + " " : "";
        return d + std::string(name_of(type)) + " " + name;
    }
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

[[noreturn]] void fail_truncated(const std::string& name, const PlyElement& e, std::uint64_t k)
{
    fail(name, "truncated: only " + std::to_string(k) + " of " + std::to_string(e.count) + " " +
                   quote(e.name) + " elements");
}

// BinaryValues and AsciiValues serve read_ply_body, which walks the elements once for both
// formats: each reads a coordinate, a quality, an index count and an index, copies a kept property
// into its record, skips a dropped one, and says where a record was cut off.

/// Reads binary PLY values. A read past the end yields 0 and clears ok(): end_record() checks once
/// per record and then says which record was cut off.
class BinaryValues
{
  public:
    static constexpr bool binary = true;

    BinaryValues(const std::string& name, const char* begin, const char* end, bool swap)
        : name_(name), p_(begin), end_(end), swap_(swap)
    {
    }

    bool ok() const { return ok_; }
    std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

    void begin_record(const PlyElement& e, std::uint64_t k)
    {
        element_ = &e;
        record_ = k;
    }
    void begin_face(RawFaces&) {}
    void end_record() const
    {
        if (!ok_)
            fail_truncated(name_, *element_, record_);
    }

    double coordinate(const PlyProperty& p) { return real(p.type); }

    double quality(const PlyProperty& p, std::string& record)
    {
        const double value = real(p.type);
        append_value(record, p.type, value);
        return value;
    }

    std::int64_t index_count(const PlyProperty& p)
    {
        const std::int64_t n = integer(*p.count_type);
        if (n < 0)
            fail(name_, "face " + std::to_string(record_) + ": negative vertex count");
        if (static_cast<std::uint64_t>(n) > remaining() / size_of(p.type))
            fail_truncated(name_, *element_, record_);
        return n;
    }

    std::int64_t index(const PlyProperty& p) { return integer(p.type); }

    /// Reads property `p` (a value or a list) and appends it to `record` as the writer writes it.
    void copy(const PlyProperty& p, std::string& record)
    {
        std::int64_t n = 1;
        if (p.count_type)
        {
            n = integer(*p.count_type);
            if (n < 0 || static_cast<std::uint64_t>(n) > remaining() / size_of(p.type))
            {
                exhaust();
                return;
            }
            append_value(record, *p.count_type, static_cast<double>(n));
        }
        for (std::int64_t i = 0; i < n; ++i)
            append_value(record, p.type, real(p.type));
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

    const std::string& name_;
    const char* p_;
    const char* end_;
    bool swap_;
    bool ok_ = true;
    const PlyElement* element_ = nullptr;
    std::uint64_t record_ = 0;
};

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
                fail_at(name, line, "unknown PLY format " + quote(format));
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
                            "list count type " + quote(count_type) +
                                " is not an integer type");
                type = in.token_in_line();
            }
            const auto scalar = scalar_named(type);
            if (!scalar)
                fail_at(name, line, "unknown property type " + quote(type));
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
            fail_at(name, line, "unexpected " + quote(key) + " in PLY header");
    }
    fail(name, "PLY header has no end_header");
}

/// Per vertex property: where its value goes.
constexpr int kQuality = 3;  // 0, 1, 2: x, y, z
constexpr int kKept = -1;    // into the vertex's record (quality too)
constexpr int kNormal = -2;  // dropped

/// Where the vertex and face data sit in their elements' records.
struct PlyLayout
{
    const PlyElement* vertex = nullptr;
    const PlyElement* face = nullptr;
    std::vector<int> axis;   // per vertex property: 0, 1, 2, kQuality, kKept or kNormal
    std::size_t indices = 0; // position of the vertex index list among the face properties
    bool quality = false;    // a vertex property is kQuality
    bool normals = false;    // a vertex property is kNormal
    PlyAttributes kept;      // the declarations of the kept properties (no records)
};

PlyLayout ply_layout(const std::string& name, const PlyHeader& header)
{
    PlyLayout layout;
    for (const auto& e : header.elements)  // the first of each
        if (e.name == "vertex" && !layout.vertex)
            layout.vertex = &e;
        else if (e.name == "face" && !layout.face)
            layout.face = &e;
    if (!layout.vertex)
        fail(name, "PLY file has no vertex element");
    if (!layout.face)
        fail(name, "no face (PLY file has no face element)");
    if (layout.vertex->count > static_cast<std::uint64_t>(INT_MAX))
        fail(name, "too many vertices (" + std::to_string(layout.vertex->count) + ")");

    const auto& vertex_props = layout.vertex->properties;
    layout.axis.assign(vertex_props.size(), kKept);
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
        layout.axis[static_cast<std::size_t>(quality - vertex_props.begin())] = kQuality;
    layout.quality = quality != vertex_props.end();
    for (std::size_t j = 0; j < vertex_props.size(); ++j)
    {
        const PlyProperty& p = vertex_props[j];
        if (layout.axis[j] >= 0 && layout.axis[j] < 3)
            continue;
        if (!p.count_type && (p.name == "nx" || p.name == "ny" || p.name == "nz"))
        {
            layout.axis[j] = kNormal;
            layout.normals = true;
        }
        else
            layout.kept.vertex_properties.push_back(p.declaration());
    }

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
    for (std::size_t j = 0; j < props.size(); ++j)
        if (j != layout.indices)
            layout.kept.face_properties.push_back(props[j].declaration());
    return layout;
}

/// Reads ASCII PLY values. Every failure throws where it is found, naming the line or the record,
/// so ok() stays true.
class AsciiValues
{
  public:
    static constexpr bool binary = false;

    AsciiValues(const std::string& name, TextCursor& in) : name_(name), in_(in) {}

    bool ok() const { return true; }
    std::size_t remaining() const { return in_.remaining(); }

    void begin_record(const PlyElement& e, std::uint64_t k)
    {
        element_ = &e;
        record_ = k;
    }
    void begin_face(RawFaces& raw)
    {
        in_.skip_blank();
        raw.face_line.push_back(in_.line());
    }
    void end_record() const {}

    double coordinate(const PlyProperty&)
    {
        const double value = real();
        if (!std::isfinite(value))
            fail_at(name_, in_.line(), "non-finite coordinate");
        return value;
    }

    double quality(const PlyProperty& p, std::string& record) { return copy_value(p, p.type, record); }

    std::int64_t index_count(const PlyProperty&)
    {
        const std::int64_t n = integer();
        if (n < 0)
            fail_at(name_, in_.line(), "negative face vertex count");
        return n;
    }

    std::int64_t index(const PlyProperty&) { return integer(); }

    /// Reads property `p` and appends it to `record` as the writer writes it.
    /// \throw IoError as `copy_value`.
    void copy(const PlyProperty& p, std::string& record)
    {
        const double n = p.count_type ? copy_value(p, *p.count_type, record) : 1.0;
        for (double i = 0; i < n; ++i)
            copy_value(p, p.type, record);
    }

    void skip(const PlyProperty& p)
    {
        const std::int64_t n = p.count_type ? integer() : 1;
        for (std::int64_t i = 0; i < n; ++i)
            if (in_.token().empty())
                fail_truncated(name_, *element_, record_);
    }

  private:
    double real()
    {
        const std::string_view token = in_.token();
        if (token.empty())
            fail_truncated(name_, *element_, record_);
        double value = 0.0;
        if (parse_double(token, value) != std::errc())
            fail_at(name_, in_.line(), "cannot parse number " + quote(token));
        return value;
    }

    std::int64_t integer()
    {
        const std::string_view token = in_.token();
        if (token.empty())
            fail_truncated(name_, *element_, record_);
        std::int64_t value = 0;
        if (!parse_integer(token, value))
            fail_at(name_, in_.line(), "cannot parse integer " + quote(token));
        return value;
    }

    /// Reads one value of type `type` (property `p`'s, or its list count's) and appends it to
    /// `record` as the writer writes it. \return the value
    /// \throw IoError when the value does not fit its type (the binary record could not hold it).
    double copy_value(const PlyProperty& p, Scalar type, std::string& record)
    {
        const auto refuse = [&](const std::string& value) {
            fail_at(name_, in_.line(),
                    value + " does not fit property " + quote(p.name) + " (" + std::string(name_of(type)) + ")");
        };
        double value = 0.0;
        if (is_integer(type))
        {
            const std::int64_t v = integer();
            if (!fits(type, v))
                refuse(std::to_string(v));
            value = static_cast<double>(v);
        }
        else
        {
            value = real();
            if (type == Scalar::Float32 && std::isfinite(value) && std::abs(value) > FLT_MAX)
                refuse(detail::shown(value));
        }
        append_value(record, type, value);
        return value;
    }

    const std::string& name_;
    TextCursor& in_;
    const PlyElement* element_ = nullptr;
    std::uint64_t record_ = 0;
};

/// Reads the elements after the header through `in` (BinaryValues or AsciiValues): the vertices'
/// coordinates, quality and kept records, the faces' indices and kept records; other elements are
/// skipped.
template <typename Values>
void read_ply_body(const std::string& name, const PlyHeader& header, const PlyLayout& layout,
                   Values& in, MeshFile& file, RawFaces& raw)
{
    for (const auto& e : header.elements)
    {
        // An element without properties takes no bytes however large its count.
        if (e.properties.empty())
            continue;
        const std::size_t plausible_count =
            plausible(e.count, in.remaining(), e.min_record_size(Values::binary));
        if (&e == layout.vertex)
        {
            file.mesh.reserve(plausible_count, 0, 0);
            const bool keep = !layout.kept.vertex_properties.empty();
            for (std::uint64_t k = 0; k < e.count; ++k)
            {
                in.begin_record(e, k);
                double xyzq[4] = {0.0, 0.0, 0.0, 0.0};
                std::string record;
                for (std::size_t j = 0; j < e.properties.size(); ++j)
                {
                    const PlyProperty& p = e.properties[j];
                    const int to = layout.axis[j];
                    if (to == kNormal)
                        in.skip(p);
                    else if (to == kKept)
                        in.copy(p, record);
                    else if (to == kQuality)
                        xyzq[to] = in.quality(p, record);
                    else
                        xyzq[to] = in.coordinate(p);
                }
                in.end_record();
                // ASCII has refused a non-finite coordinate on its line already; binary data has
                // no lines, so its check waits for the whole record.
                if (!std::isfinite(xyzq[0]) || !std::isfinite(xyzq[1]) || !std::isfinite(xyzq[2]))
                    fail(name, "vertex " + std::to_string(k) + ": non-finite coordinate");
                file.mesh.add_vertex(Mesh::Point(xyzq[0], xyzq[1], xyzq[2]));
                if (layout.quality)
                    file.quality.push_back(xyzq[3]);
                if (keep)
                    file.ply.vertex_records.push_back(std::move(record));
            }
        }
        else if (&e == layout.face)
        {
            raw.stream.reserve(4 * plausible_count);
            if constexpr (!Values::binary)
                raw.face_line.reserve(plausible_count);
            const bool keep = !layout.kept.face_properties.empty();
            for (std::uint64_t k = 0; k < e.count; ++k)
            {
                in.begin_record(e, k);
                in.begin_face(raw);
                raw.begin_face();
                std::string record;
                for (std::size_t j = 0; j < e.properties.size(); ++j)
                {
                    const auto& p = e.properties[j];
                    if (j != layout.indices)
                    {
                        in.copy(p, record);
                        continue;
                    }
                    const std::int64_t n = in.index_count(p);
                    for (std::int64_t i = 0; i < n; ++i)
                        raw.add_index(in.index(p));
                }
                in.end_record();
                raw.end_face();
                if (keep)
                    raw.face_record.push_back(std::move(record));
            }
        }
        else
        {
            for (std::uint64_t k = 0; k < e.count && in.ok(); ++k)
            {
                in.begin_record(e, k);
                for (const auto& p : e.properties)
                    in.skip(p);
            }
            if (!in.ok())
                fail(name, "truncated: the file ends in the " + quote(e.name) + " elements");
        }
    }
}

}  // namespace

RawFaces parse_ply(const std::string& name, std::string_view text, MeshFile& file)
{
    TextCursor in(text, false);
    const PlyHeader header = parse_ply_header(name, in);
    const PlyLayout layout = ply_layout(name, header);
    file.ply = layout.kept;
    if (layout.normals)
        file.notices.push_back(name + ": vertex normals (nx, ny, nz) dropped: a deformation invalidates them");
    RawFaces raw;
    if (header.format == PlyFormat::Ascii)
    {
        AsciiValues values(name, in);
        read_ply_body(name, header, layout, values, file, raw);
    }
    else
    {
        const bool file_little = header.format == PlyFormat::BinaryLittleEndian;
        BinaryValues values(name, in.position(), text.data() + text.size(),
                            file_little != host_is_little_endian());
        read_ply_body(name, header, layout, values, file, raw);
    }
    return raw;
}

void check_ply_attributes(const Mesh& mesh, const PlyAttributes& ply, const std::string& name)
{
    const auto check = [&](const std::vector<std::string>& properties, const std::vector<std::string>& records,
                           std::size_t n, const char* what) {
        if (!properties.empty() && records.size() != n)
            throw InvalidInput(name + ": cannot write: " + std::to_string(records.size()) + " " + what +
                               " records of PLY properties for " + std::to_string(n) + " " + what + "s");
        for (const std::string& p : properties)
            if (p.empty() || p.find('\n') != std::string::npos || p.find('\r') != std::string::npos)
                throw InvalidInput(name + ": cannot write: a PLY property declaration is empty or has a line break");
    };
    check(ply.vertex_properties, ply.vertex_records, mesh.n_vertices(), "vertex");
    check(ply.face_properties, ply.face_records, mesh.n_faces(), "face");
}

void write_ply(Output& out, const Mesh& mesh, const std::string& name, const VertexField& field,
               const PlyAttributes& ply)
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
    for (const std::string& p : ply.vertex_properties)
        out.text("property " + p + "\n");
    out.text("element face ");
    out.number(count_faces(mesh));
    out.text("\nproperty list uchar int vertex_indices\n");
    for (const std::string& p : ply.face_properties)
        out.text("property " + p + "\n");
    out.text("end_header\n");
    const bool vertex_records = !ply.vertex_properties.empty();
    const bool face_records = !ply.face_properties.empty();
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
        if (vertex_records)
            out.text(ply.vertex_records[k]);
    }
    for (const auto f : mesh.faces())
    {
        out.little_endian(std::uint8_t{3});
        for (const auto v : mesh.fv_range(f))
            out.little_endian(static_cast<std::int32_t>(v.idx()));
        if (face_records)
            out.text(ply.face_records[static_cast<std::size_t>(f.idx())]);
    }
}

}  // namespace lapdeform::io
