// STL: the reader (binary and ASCII) and the binary writer. Our own rather than OpenMesh's, so
// that a truncated file, a wrong triangle count or a non-finite corner each get their reason,
// and every byte written goes through the checked output.

#include "formats.h"

#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace lapdeform::io {
namespace {

constexpr std::size_t header_bytes = 80;
constexpr std::size_t triangle_bytes = 50;  // normal, 3 corners (12 floats), 16-bit attribute
constexpr std::size_t first_triangle = header_bytes + 4;

/// Merges corners with equal coordinates into one vertex, as STL stores each triangle's corners
/// apart: the half-edge mesh needs them shared.
class CornerMerger
{
  public:
    explicit CornerMerger(Mesh& mesh) : mesh_(mesh) {}

    int vertex(double x, double y, double z)
    {
        // + 0.0 turns −0 into +0, so both signs of zero are one point.
        const Key key = {bits(x + 0.0), bits(y + 0.0), bits(z + 0.0)};
        const auto [it, added] = index_.emplace(key, static_cast<int>(mesh_.n_vertices()));
        if (added)
            mesh_.add_vertex(Mesh::Point(x, y, z));
        return it->second;
    }

    void reserve(std::size_t corners) { index_.reserve(corners / 4); }

  private:
    using Key = std::array<std::uint64_t, 3>;

    struct Hash
    {
        std::size_t operator()(const Key& k) const
        {
            std::uint64_t h = 0x9e3779b97f4a7c15ull;
            for (const std::uint64_t v : k)
                h = (h ^ v) * 0x100000001b3ull + (h >> 29);
            return static_cast<std::size_t>(h);
        }
    };

    static std::uint64_t bits(double v)
    {
        std::uint64_t b = 0;
        std::memcpy(&b, &v, sizeof b);
        return b;
    }

    Mesh& mesh_;
    std::unordered_map<Key, int, Hash> index_;
};

std::uint32_t load_u32_le(const char* p)
{
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
        v = (v << 8) | static_cast<unsigned char>(p[i]);
    return v;
}

float load_f32_le(const char* p)
{
    const std::uint32_t bits = load_u32_le(p);
    float v = 0.0f;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}

RawFaces parse_binary(const std::string& name, std::string_view text, Mesh& mesh)
{
    const std::uint64_t declared = load_u32_le(text.data() + header_bytes);
    const std::size_t body = text.size() - first_triangle;
    const std::uint64_t held = body / triangle_bytes;
    if (declared == 0)
        fail(name, "no face (the header counts 0 triangles)");
    if (held < declared)
        fail(name, "truncated: the header counts " + std::to_string(declared) +
                       " triangles, the file holds " + counted(held, "whole one", "whole ones") +
                       " (" + std::to_string(body) + " bytes after the header for " +
                       std::to_string(declared * triangle_bytes) + ")");
    if (body != declared * triangle_bytes)
        fail(name, "wrong triangle count: the header counts " + std::to_string(declared) +
                       " triangles (" + std::to_string(declared * triangle_bytes) +
                       " bytes), but " + std::to_string(body) + " bytes follow the header");

    RawFaces raw;
    raw.stream.reserve(4 * declared);
    CornerMerger merger(mesh);
    merger.reserve(3 * declared);
    const char* p = text.data() + first_triangle;
    for (std::uint64_t k = 0; k < declared; ++k, p += triangle_bytes)
    {
        raw.begin_face();
        for (int c = 0; c < 3; ++c)
        {
            const char* corner = p + 12 * (c + 1);  // after the normal
            const double x = load_f32_le(corner);
            const double y = load_f32_le(corner + 4);
            const double z = load_f32_le(corner + 8);
            if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
                fail(name, "triangle " + std::to_string(k) + ": corner " + std::to_string(c) +
                               " has a non-finite coordinate");
            raw.add_index(merger.vertex(x, y, z));
        }
        raw.end_face();
    }
    return raw;
}

/// Reads the keyword `expected` of facet `facet`.
void expect(TextCursor& in, const std::string& name, std::string_view expected,
            std::size_t facet)
{
    const std::string_view token = in.token();
    if (token.empty())
        fail(name, "truncated: the file ends in facet " + std::to_string(facet) +
                       " (expected " + quote(expected) + ")");
    if (token != expected)
        fail_at(name, in.line(),
                "expected " + quote(expected) + ", found " + quote(token));
}

RawFaces parse_ascii(const std::string& name, std::string_view text, Mesh& mesh)
{
    RawFaces raw;
    CornerMerger merger(mesh);
    TextCursor in(text, false);
    std::size_t solids = 0;
    for (std::string_view token = in.token(); !token.empty(); token = in.token())
    {
        if (token != "solid")
            fail_at(name, in.line(), "expected 'solid', found " + quote(token));
        ++solids;
        in.rest_of_line();  // the solid's name
        for (;;)
        {
            token = in.token();
            if (token.empty())
                fail(name, "truncated: no 'endsolid' after " +
                               counted(raw.n_faces, "facet", "facets"));
            if (token == "endsolid")
            {
                in.rest_of_line();
                break;
            }
            if (token != "facet")
                fail_at(name, in.line(),
                        "expected 'facet' or 'endsolid', found " + quote(token));
            const std::size_t facet = raw.n_faces;
            const std::size_t line = in.line();
            in.rest_of_line();  // "normal nx ny nz": recomputed from the corners when written
            expect(in, name, "outer", facet);
            expect(in, name, "loop", facet);
            raw.begin_face();
            for (token = in.token(); token == "vertex"; token = in.token())
            {
                const double x = line_coordinate(in, name);
                const double y = line_coordinate(in, name);
                const double z = line_coordinate(in, name);
                raw.add_index(merger.vertex(x, y, z));
            }
            raw.end_face();
            raw.face_line.push_back(line);
            if (token.empty())
                fail(name, "truncated: the file ends in facet " + std::to_string(facet));
            if (token != "endloop")
                fail_at(name, in.line(),
                        "expected 'vertex' or 'endloop', found " + quote(token));
            expect(in, name, "endfacet", facet);
        }
    }
    if (solids == 0)
        fail(name, "not an STL file (empty)");
    if (raw.n_faces == 0)
        fail(name, "no face (the solid has no facet)");
    return raw;
}

/// An ASCII STL starts with "solid" and holds no zero byte; a binary one whose header starts
/// with "solid" (some exporters write that) nearly always has zeros in its counts.
bool is_ascii(std::string_view text)
{
    if (text.empty() || std::memchr(text.data(), '\0', text.size()) != nullptr)
        return false;
    text = without_bom(text);
    const std::size_t start = text.find_first_not_of(" \t\r\n");
    return start != std::string_view::npos && text.substr(start, 5) == "solid" &&
           (text.size() == start + 5 || std::isspace(static_cast<unsigned char>(text[start + 5])));
}

void put_float(Output& out, double v) { out.little_endian(static_cast<float>(v)); }

}  // namespace

RawFaces parse_stl(const std::string& name, std::string_view text, Mesh& mesh)
{
    // A binary file whose size matches its count is binary even if its header starts with
    // "solid", as some exporters write.
    if (text.size() >= first_triangle &&
        text.size() - first_triangle ==
            std::uint64_t{load_u32_le(text.data() + header_bytes)} * triangle_bytes)
        return parse_binary(name, text, mesh);
    if (is_ascii(text))
        return parse_ascii(name, text, mesh);
    if (text.size() < first_triangle)
        fail(name, "not an STL file (" + counted(text.size(), "byte", "bytes") +
                       ": shorter than a binary header, and no 'solid')");
    return parse_binary(name, text, mesh);
}

void write_stl(Output& out, const Mesh& mesh, const std::string& name)
{
    constexpr double float_max = std::numeric_limits<float>::max();
    for (std::size_t k = 0; k < mesh.n_vertices(); ++k)
    {
        const Mesh::Point p = finite_point(mesh, k, name);
        if (std::abs(p[0]) > float_max || std::abs(p[1]) > float_max || std::abs(p[2]) > float_max)
            throw IoError(name + ": cannot write: vertex " + std::to_string(k) +
                          " has a coordinate beyond the range of float, which STL stores");
    }
    const std::size_t n_faces = count_faces(mesh);
    if (n_faces > std::numeric_limits<std::uint32_t>::max())
        throw IoError(name + ": cannot write: " + std::to_string(n_faces) +
                      " faces are more than binary STL can count");

    std::string header = "binary STL written by lapdeform";
    header.resize(header_bytes, ' ');
    out.text(header);
    out.little_endian(static_cast<std::uint32_t>(n_faces));
    for (const auto f : mesh.faces())
    {
        std::array<Mesh::Point, 3> corner;
        int c = 0;
        for (const auto v : mesh.fv_range(f))
            if (c < 3)
                corner[static_cast<std::size_t>(c++)] = mesh.point(v);
        Mesh::Point normal = OpenMesh::cross(corner[1] - corner[0], corner[2] - corner[0]);
        const double length = normal.norm();
        normal = length > 0.0 ? normal / length : Mesh::Point(0.0, 0.0, 0.0);
        for (int i = 0; i < 3; ++i)
            put_float(out, normal[i]);
        for (const auto& p : corner)
            for (int i = 0; i < 3; ++i)
                put_float(out, p[i]);
        out.little_endian(std::uint16_t{0});
    }
}

}  // namespace lapdeform::io
