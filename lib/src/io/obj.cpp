// OBJ: the reader (vertices, faces, groups) and the writer.

#include "formats.h"

#include <lapdeform/errors.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <map>
#include <tuple>
#include <unordered_map>

namespace lapdeform::io {
namespace {

// The statements of the OBJ specification that carry nothing a deformed triangle mesh keeps
// (normals, lines, points, smoothing groups, free-form geometry): they are skipped with one
// notice that counts them. Any other keyword at the start of a line is reported with its first
// line: it may be a mangled vertex or face.
constexpr std::array<std::string_view, 31> skipped_keywords = {
    "vn",     "vp",     "l",        "p",        "s",    "maplib",     "usemap",
    "cstype", "deg",    "bmat",     "step",     "curv", "curv2",      "surf",
    "parm",   "trim",   "hole",     "scrv",     "sp",   "end",        "con",
    "mg",     "bevel",  "c_interp", "d_interp", "lod",  "shadow_obj", "trace_obj",
    "ctech",  "stech",  "call"};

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
            list += (list.empty() ? "" : ", ") + std::to_string(count.lines) + " " + quote(key);
        notices.push_back(name + ": skipped statements the mesh does not keep: " + list);
    }
    for (const auto& [key, count] : unknown)
        notices.push_back(name + ": line " + std::to_string(count.first_line) +
                          ": unknown statement " + quote(key) + " skipped" +
                          (count.lines > 1
                               ? " (" + std::to_string(count.lines) + " lines in all)"
                               : std::string()));
    if (more_unknown > 0)
        notices.push_back(name + ": " +
                          counted(more_unknown, "more unknown keyword", "more unknown keywords") +
                          " skipped");
}

/// The vt index of an `i/t`, `i/t/n` face entry, from 0 (relative ones resolved against the
/// `vt` lines so far), −1 for `i` and `i//n`.
int texture_index(const std::string& name, const TextCursor& in, std::string_view token,
                  std::int64_t textures_so_far)
{
    const std::size_t slash = token.find('/');
    if (slash == std::string_view::npos || slash + 1 == token.size() || token[slash + 1] == '/')
        return -1;
    std::int64_t t = 0;
    if (!parse_integer(token.substr(slash + 1), t, true))
        fail_at(name, in.line(), "cannot parse texture index in " + quote(token));
    if (t == 0)
        fail_at(name, in.line(), "texture index 0 (OBJ counts 'vt' lines from 1)");
    if (t < 0 && textures_so_far + t < 0)
        fail_at(name, in.line(),
                "relative texture index " + std::to_string(t) + " out of range (" +
                    std::to_string(textures_so_far) + " 'vt' lines so far)");
    const std::int64_t index = t > 0 ? t - 1 : textures_so_far + t;
    // Forward references are checked against the whole file once it is read.
    return index > INT_MAX ? INT_MAX : static_cast<int>(index);
}

/// Throws for the first face corner that refers to a `vt` line the file does not have.
void check_texture_indices(const std::string& name, const RawFaces& raw, std::size_t textures)
{
    if (raw.corner_texture.empty())
        return;
    raw.for_each_face(
        [&](std::size_t f, const int* begin, const int* end)
        {
            const auto offset = static_cast<std::size_t>(begin - raw.stream.data());
            for (std::size_t j = 0; j < static_cast<std::size_t>(end - begin); ++j)
            {
                const int t = raw.corner_texture[offset + j];
                if (t >= 0 && static_cast<std::size_t>(t) >= textures)
                    fail_at(name, raw.face_line[f],
                            "texture index " + std::to_string(std::int64_t{t} + 1) +
                                " out of range (" + counted(textures, "'vt' line", "'vt' lines") +
                                ")");
            }
        });
}

}  // namespace

RawFaces parse_obj(const std::string& name, std::string_view text, MeshFile& file)
{
    Mesh& mesh = file.mesh;
    ObjAttributes& obj = file.obj;
    RawFaces raw;
    raw.first_number = 1;
    std::unordered_map<std::string, int> group_of_name;
    int group = -1;
    std::unordered_map<std::string, int> material_of_name;
    int material = -1;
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
        else if (key == "vt")
            obj.texture_coordinates.emplace_back(in.rest_of_line());
        else if (key == "f")
        {
            const auto so_far = static_cast<std::int64_t>(mesh.n_vertices());
            const auto textures_so_far = static_cast<std::int64_t>(obj.texture_coordinates.size());
            raw.begin_face();
            for (std::string_view token = in.token_in_line(); !token.empty();
                 token = in.token_in_line())
            {
                std::int64_t index = 0;
                if (!parse_integer(token, index, true))
                    fail_at(name, in.line(),
                            "cannot parse face index " + quote(token));
                if (index == 0)
                    fail_at(name, in.line(), "face index 0 (OBJ counts vertices from 1)");
                if (index < 0 && so_far + index < 0)
                    fail_at(name, in.line(),
                            "relative face index " + std::to_string(index) + " out of range (" +
                                std::to_string(so_far) + " vertices so far)");
                raw.add_index(index > 0 ? index - 1 : so_far + index,
                              texture_index(name, in, token, textures_so_far));
            }
            raw.end_face();
            raw.face_line.push_back(in.line());
            raw.face_group.push_back(group);
            raw.face_material.push_back(material);
        }
        else if (key == "mtllib")
            obj.material_libraries.emplace_back(in.rest_of_line());
        else if (key == "usemtl")
        {
            const std::string material_name(in.rest_of_line());
            if (material_name.empty())
                material = -1;
            else
            {
                const auto [it, added] = material_of_name.emplace(
                    material_name, static_cast<int>(obj.materials.size()));
                if (added)
                    obj.materials.push_back(material_name);
                material = it->second;
            }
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
    check_texture_indices(name, raw, obj.texture_coordinates.size());
    if (obj.materials.empty())
        raw.face_material.clear();
    report_skipped(name, skipped, unknown, more_unknown, file.notices);
    return raw;
}

void check_groups(const Mesh& mesh, const FaceGroups& groups, const std::string& name)
{
    if (groups.of_face.empty())
        return;
    if (groups.of_face.size() != mesh.n_faces())
        throw InvalidInput(name + ": groups.of_face has " +
                           std::to_string(groups.of_face.size()) + " entries for " +
                           std::to_string(mesh.n_faces()) + " faces");
    for (const int g : groups.of_face)
        if (g < -1 || g >= static_cast<int>(groups.names.size()))
            throw InvalidInput(name + ": groups.of_face holds " +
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
            name + ": group name " + quote(*unreadable) +
            " would not read back (empty, '#', line break or white space at an end)");
}


void check_obj_attributes(const Mesh& mesh, const ObjAttributes& obj, const std::string& name)
{
    const auto refuse = [&](const std::string& what)
    { throw InvalidInput(name + ": " + what); };
    const auto per_face = [&](std::size_t size, const char* what)
    {
        if (size != 0 && size != mesh.n_faces())
            refuse(std::string(what) + " has " + std::to_string(size) + " entries for " +
                   std::to_string(mesh.n_faces()) + " faces");
    };
    per_face(obj.face_texture.size(), "obj.face_texture");
    per_face(obj.face_material.size(), "obj.face_material");
    for (const auto& corners : obj.face_texture)
        for (const int t : corners)
            if (t < -1 || (t >= 0 && static_cast<std::size_t>(t) >= obj.texture_coordinates.size()))
                refuse("obj.face_texture holds " + std::to_string(t) + " but there are " +
                       counted(obj.texture_coordinates.size(), "texture coordinate",
                               "texture coordinates"));
    for (const int m : obj.face_material)
        if (m < -1 || m >= static_cast<int>(obj.materials.size()))
            refuse("obj.face_material holds " + std::to_string(m) + " but there are " +
                   counted(obj.materials.size(), "material", "materials"));
    // read_mesh trims these lines and stops them at '#': other texts would come back changed.
    const auto unreadable = [](const std::string& s, bool may_be_empty)
    {
        const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
        return (s.empty() && !may_be_empty) || s.find_first_of("#\r\n") != std::string::npos ||
               (!s.empty() && (space(s.front()) || space(s.back())));
    };
    for (const auto& [texts, what, may_be_empty] :
         {std::tuple{&obj.texture_coordinates, "texture coordinate", true},
          std::tuple{&obj.material_libraries, "material library", false},
          std::tuple{&obj.materials, "material name", false}})
        for (const auto& s : *texts)
            if (unreadable(s, may_be_empty))
                refuse(std::string(what) + " " + quote(s) +
                       " would not read back (empty, '#', line break or white space at an end)");
}

void write_obj(Output& out, const Mesh& mesh, const FaceGroups& groups, const ObjAttributes& obj,
               const std::string& name)
{
    for (const auto& library : obj.material_libraries)
        out.text("mtllib " + library + "\n");
    for (std::size_t k = 0; k < mesh.n_vertices(); ++k)
    {
        out.text("v ");
        ascii_point(out, finite_point(mesh, k, name));
    }
    for (const auto& t : obj.texture_coordinates)
        out.text("vt " + t + "\n");
    const bool grouped = !groups.of_face.empty();
    int group = -1;
    int material = -1;
    for (const auto f : mesh.faces())
    {
        const auto face = static_cast<std::size_t>(f.idx());
        if (!obj.face_material.empty() && obj.face_material[face] != material)
        {
            material = obj.face_material[face];
            out.text(material < 0 ? "usemtl\n"
                                  : "usemtl " + obj.materials[static_cast<std::size_t>(material)] +
                                        "\n");
        }
        if (grouped && groups.of_face[static_cast<std::size_t>(f.idx())] != group)
        {
            group = groups.of_face[static_cast<std::size_t>(f.idx())];
            // A bare 'g' returns to "no group", as read_mesh reads it.
            out.text(group < 0 ? "g\n"
                               : "g " + groups.names[static_cast<std::size_t>(group)] + "\n");
        }
        if (obj.face_texture.empty())
        {
            out.text("f");
            ascii_face(out, mesh, f, 1);
            continue;
        }
        out.text("f");
        std::size_t corner = 0;
        for (const auto v : mesh.fv_range(f))
        {
            out.text(" ");
            out.number(v.idx() + 1);
            const int t = obj.face_texture[face][std::min<std::size_t>(corner++, 2)];
            if (t >= 0)
            {
                out.text("/");
                out.number(t + 1);
            }
        }
        out.text("\n");
    }
}

}  // namespace lapdeform::io
