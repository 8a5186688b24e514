// OFF: the reader (Geomview's [ST][C][N]OFF, 3-D, ASCII) and the writer.

#include "formats.h"

#include <climits>

namespace lapdeform::io {
namespace {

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
                std::string("bad ") + what + " count " + quote(token) + " in OFF header");
    return static_cast<std::uint64_t>(count);
}

}  // namespace

RawFaces parse_off(const std::string& name, std::string_view text, Mesh& mesh)
{
    TextCursor in(text, true);
    in.skip_blank();
    const std::string_view keyword = in.token_in_line();
    if (!is_off_keyword(keyword))
    {
        if (keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF")
            fail(name, "unsupported OFF variant " + quote(keyword) +
                           " (only 3-D OFF with optional ST, C, N prefixes)");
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
            fail_at(name, line, "bad face vertex count " + quote(size_token));
        raw.begin_face();
        for (std::int64_t j = 0; j < size; ++j)
        {
            const std::string_view token = in.token_in_line();
            std::int64_t index = 0;
            if (token.empty())
                fail_at(name, line,
                        "face has fewer indices than its count " + std::to_string(size));
            if (!parse_integer(token, index))
                fail_at(name, line, "cannot parse face index " + quote(token));
            raw.add_index(index);
        }
        raw.end_face();
        raw.face_line.push_back(line);
        in.next_line(); // face colour
    }
    return raw;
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

}  // namespace lapdeform::io
