// OBJ: the reader (vertices, faces, groups) and the writer.

#include "formats.h"

#include <lapdeform/errors.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <map>
#include <unordered_map>

namespace lapdeform::io {
namespace {

// The statements of the OBJ specification (and the MTL-free extensions common tools write)
// that carry nothing a triangle mesh keeps: they are skipped with one notice that counts them.
// Any other keyword at the start of a line is reported by its first line: it may be a
// mangled vertex or face.
constexpr std::array<std::string_view, 31> skipped_keywords = {
    "vt",     "vn",     "vp",      "l",       "p",    "s",     "mtllib", "usemtl",
    "maplib", "usemap", "cstype",  "deg",     "bmat", "step",  "curv",   "curv2",
    "surf",   "parm",   "trim",    "hole",    "scrv", "sp",    "end",    "con",
    "mg",     "bevel",  "c_interp", "d_interp", "lod", "shadow_obj", "trace_obj"};

bool is_skipped_keyword(std::string_view key)
{
    return std::find(skipped_keywords.begin(), skipped_keywords.end(), key) !=
           skipped_keywords.end();
}

// At most this many unknown keywords get a notice of their own; a binary file named .obj
// would otherwise give thousands.
constexpr std::size_t reported_unknown_keywords = 10;

struct KeywordCount
{
    std::size_t first_line = 0;
    std::size_t lines = 0;
};

void report_skipped(const std::string& name, const std::map<std::string, KeywordCount>& skipped,
                    const std::vector<std::pair<std::string, KeywordCount>>& unknown,
                    std::size_t more_unknown, std::vector<std::string>& notices)
{
    if (!skipped.empty())
    {
        std::string list;
        for (const auto& [key, count] : skipped)
            list += (list.empty() ? "" : ", ") + std::to_string(count.lines) + " '" + key + "'";
        notices.push_back(name + ": skipped statements the mesh does not keep: " + list);
    }
    for (const auto& [key, count] : unknown)
        notices.push_back(name + ": line " + std::to_string(count.first_line) +
                          ": unknown statement '" + key + "' skipped" +
                          (count.lines > 1
                               ? " (" + std::to_string(count.lines) + " lines in all)"
                               : std::string()));
    if (more_unknown > 0)
        notices.push_back(name + ": " +
                          counted(more_unknown, "more unknown keyword", "more unknown keywords") +
                          " skipped");
}

}  // namespace

RawFaces parse_obj(const std::string& name, std::string_view text, Mesh& mesh,
                   std::vector<std::string>& notices)
{
    RawFaces raw;
    raw.first_number = 1;
    std::unordered_map<std::string, int> group_of_name;
    int group = -1;
    std::map<std::string, KeywordCount> skipped;
    std::vector<std::pair<std::string, KeywordCount>> unknown;
    std::size_t more_unknown = 0;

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
        else
        {
            const auto note = [&](KeywordCount& count)
            {
                if (count.lines++ == 0)
                    count.first_line = in.line();
            };
            if (is_skipped_keyword(key))
                note(skipped[std::string(key)]);
            else
            {
                const auto it = std::find_if(unknown.begin(), unknown.end(),
                                             [&](const auto& entry) { return entry.first == key; });
                if (it != unknown.end())
                    note(it->second);
                else if (unknown.size() < reported_unknown_keywords)
                {
                    unknown.emplace_back(std::string(key), KeywordCount{});
                    note(unknown.back().second);
                }
                else
                    ++more_unknown;
            }
        }
    }
    if (mesh.n_vertices() == 0)
        fail(name, "not an OBJ file (no 'v' line)");
    report_skipped(name, skipped, unknown, more_unknown, notices);
    return raw;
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

}  // namespace lapdeform::io
