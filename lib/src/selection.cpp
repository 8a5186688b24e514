#include "io/text.h"

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace lapdeform {

namespace {

[[noreturn]] void fail(std::string_view spec, const std::string& what)
{
    throw InvalidInput("selection " + quote(spec) + ": " + what);
}

// Parses exactly `count` finite comma-separated numbers.
std::vector<double> parse_numbers(std::string_view spec, std::string_view text, std::size_t count)
{
    std::vector<double> values;
    std::size_t start = 0;
    while (true)
    {
        const std::size_t comma = text.find(',', start);
        const std::string_view token =
            text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
        double value = 0.0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (token.empty() || error != std::errc() || end != token.data() + token.size())
            fail(spec, quote(token) + " is not a number");
        if (!std::isfinite(value))
            fail(spec, quote(token) + " is not finite");
        values.push_back(value);
        if (comma == std::string_view::npos)
            break;
        start = comma + 1;
    }
    if (values.size() != count)
        fail(spec, "expected " + std::to_string(count) + " comma-separated numbers, got " +
                       std::to_string(values.size()));
    return values;
}

/// Removes a UTF-8 byte-order mark from the start of a file's first line.
// A UTF-8 byte-order mark at the start of a file's first line is not part of it.
void drop_bom(std::string& line) { line.erase(0, line.size() - io::without_bom(line).size()); }

/// Parses a whole token as a non-negative integer.
bool whole_unsigned(const std::string& token, unsigned long long& value)
{
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    return error == std::errc() && end == token.data() + token.size();
}

constexpr std::string_view kSlabAxisNames[] = {"x", "y", "z", "longest"};

std::string_view slab_axis_name(SlabAxis axis) { return kSlabAxisNames[static_cast<int>(axis)]; }

// The coordinate index a slab measures along in `mesh` (0, 1 or 2).
int slab_coordinate(SlabAxis axis, const Eigen::AlignedBox<double, 3>& box)
{
    if (axis != SlabAxis::Longest)
        return static_cast<int>(axis);
    int longest = 0;
    box.sizes().maxCoeff(&longest);  // the first maximum on a tie
    return longest;
}

Eigen::AlignedBox<double, 3> bounding_box(const Mesh& mesh)
{
    Eigen::AlignedBox<double, 3> box;
    for (auto v : mesh.vertices())
        box.extend(point(mesh, v));
    return box;
}

VertexIndices sorted_unique(VertexIndices v)
{
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
}

std::string describe(const Selection& selection)
{
    struct Describe
    {
        std::string operator()(const GroupSelection& s) const { return "group:" + s.name; }
        std::string operator()(const IdsSelection& s) const { return "ids:" + s.file.string(); }
        std::string operator()(const SphereSelection&) const { return "sphere"; }
        std::string operator()(const BoxSelection&) const { return "box"; }
        std::string operator()(const SlabSelection& s) const
        {
            return "slab:" + std::string(slab_axis_name(s.axis));
        }
        std::string operator()(const AllSelection&) const { return "all"; }
    };
    return std::visit(Describe{}, selection);
}

}  // namespace

Selection parse_selection(std::string_view spec)
{
    if (spec == "all")
        return AllSelection{};
    const std::size_t colon = spec.find(':');
    if (colon == std::string_view::npos)
        fail(spec, "expected group:NAME, ids:FILE, sphere:X,Y,Z,R, box:X0,Y0,Z0,X1,Y1,Z1, "
                   "slab:AXIS,T0,T1 or all");
    const std::string_view kind = spec.substr(0, colon);
    const std::string_view rest = spec.substr(colon + 1);
    if (kind == "group")
    {
        if (rest.empty())
            fail(spec, "the group name is empty");
        return GroupSelection{std::string(rest)};
    }
    if (kind == "ids")
    {
        if (rest.empty())
            fail(spec, "the file name is empty");
        return IdsSelection{std::filesystem::path(std::string(rest))};
    }
    if (kind == "sphere")
    {
        const auto v = parse_numbers(spec, rest, 4);
        if (v[3] < 0.0)
            fail(spec, "the radius is negative");
        return SphereSelection{Vec3(v[0], v[1], v[2]), v[3]};
    }
    if (kind == "box")
    {
        const auto v = parse_numbers(spec, rest, 6);
        const Vec3 lower(v[0], v[1], v[2]);
        const Vec3 upper(v[3], v[4], v[5]);
        if ((lower.array() > upper.array()).any())
            fail(spec, "the box's lower corner exceeds its upper corner");
        return BoxSelection{lower, upper};
    }
    if (kind == "slab")
    {
        const std::size_t comma = rest.find(',');
        const std::string_view axis_name = rest.substr(0, comma);
        const auto* name = std::find(std::begin(kSlabAxisNames), std::end(kSlabAxisNames), axis_name);
        if (name == std::end(kSlabAxisNames))
            fail(spec, "the axis " + quote(axis_name) + " is not x, y, z or longest");
        if (comma == std::string_view::npos)
            fail(spec, "expected slab:AXIS,T0,T1");
        const auto t = parse_numbers(spec, rest.substr(comma + 1), 2);
        if (t[0] < 0.0 || t[1] > 1.0)
            fail(spec, "the fractions must lie in [0, 1]");
        if (t[0] > t[1])
            fail(spec, "the slab's lower fraction exceeds its upper one");
        return SlabSelection{static_cast<SlabAxis>(name - std::begin(kSlabAxisNames)), t[0], t[1]};
    }
    fail(spec, "unknown kind " + quote(kind) +
                   " (expected group, ids, sphere, box, slab or all)");
}

VertexIndices read_vertex_ids(std::istream& in, std::string_view source, std::size_t n_vertices)
{
    VertexIndices ids;
    std::string line;
    for (std::size_t line_number = 1; std::getline(in, line); ++line_number)
    {
        if (line_number == 1)
            drop_bom(line);
        const std::size_t hash = line.find('#');
        if (hash != std::string::npos)
            line.resize(hash);
        std::istringstream tokens(line);
        std::string token;
        while (tokens >> token)
        {
            unsigned long long id = 0;
            const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), id);
            const std::string where = std::string(source) + ": line " + std::to_string(line_number);
            if (error == std::errc::result_out_of_range)
                throw InvalidInput(where + ": vertex index " + printable(token) + " out of range (" +
                                   std::to_string(n_vertices) + " vertices)");
            if (error != std::errc() || end != token.data() + token.size())
                throw InvalidInput(where + ": " + quote(token) + " is not a vertex index");
            if (id >= n_vertices)
                throw InvalidInput(where + ": vertex index " + printable(token) + " out of range (" +
                                   std::to_string(n_vertices) + " vertices)");
            ids.push_back(static_cast<int>(id));
        }
    }
    if (in.bad())
        throw IoError(std::string(source) + ": read error");
    return sorted_unique(std::move(ids));
}

VertexIndices read_dmat_ids(std::istream& in, std::string_view source, std::size_t n_vertices)
{
    std::string line;
    std::size_t line_number = 0;
    // The next line that is not a comment or blank; false at the end of the file.
    const auto next = [&]
    {
        while (std::getline(in, line))
        {
            if (++line_number == 1)
                drop_bom(line);
            const std::size_t start = line.find_first_not_of(" \t\r");
            if (start != std::string::npos && line[start] != '#')
                return true;
        }
        return false;
    };
    const auto where = [&] { return std::string(source) + ": line " + std::to_string(line_number); };
    if (!next())
        throw InvalidInput(std::string(source) + ": empty .dmat file (expected a header 'COLS ROWS')");
    std::istringstream header(line);
    std::string cols_token, rows_token, extra;
    unsigned long long cols = 0, rows = 0;
    if (!(header >> cols_token >> rows_token) || (header >> extra) ||
        !whole_unsigned(cols_token, cols) || !whole_unsigned(rows_token, rows))
        throw InvalidInput(where() + ": " + quote(line) + " is not a .dmat header 'COLS ROWS'");
    if (cols == 0 && rows == 0)
        throw InvalidInput(where() + ": binary .dmat files are not read (write it as ASCII)");
    if (cols != 1)
        throw InvalidInput(where() + ": the .dmat header gives " + std::to_string(cols) +
                           " columns; vertex ids are one column ('1 ROWS')");
    VertexIndices ids;
    while (next())
    {
        std::istringstream tokens(line);
        std::string token;
        tokens >> token;
        if (tokens >> extra)
            throw InvalidInput(where() + ": one value per line expected, found " + quote(line));
        double value = 0.0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size() || !(value >= 0.0) ||
            value != std::floor(value))
            throw InvalidInput(where() + ": " + quote(token) + " is not a vertex index");
        if (value >= static_cast<double>(n_vertices))
            throw InvalidInput(where() + ": vertex index " + printable(token) + " out of range (" +
                               std::to_string(n_vertices) + " vertices)");
        if (ids.size() == rows)
            throw InvalidInput(where() + ": more values than the header's " +
                               std::to_string(rows) + " rows");
        ids.push_back(static_cast<int>(value));
    }
    if (in.bad())
        throw IoError(std::string(source) + ": read error");
    if (ids.size() != rows)
        throw InvalidInput(std::string(source) + ": the header gives " + std::to_string(rows) +
                           " rows, the file holds " + std::to_string(ids.size()));
    return sorted_unique(std::move(ids));
}

SelRoles read_sel(std::istream& in, std::string_view source, std::size_t n_vertices)
{
    SelRoles roles;
    std::size_t vertex = 0;
    std::string line;
    for (std::size_t line_number = 1; std::getline(in, line); ++line_number)
    {
        if (line_number == 1)
            drop_bom(line);
        const std::size_t start = line.find_first_not_of(" \t\r");
        if (start == std::string::npos || line[start] == '#')
            continue;
        const std::size_t end = line.find_last_not_of(" \t\r");
        const std::string value = line.substr(start, end + 1 - start);
        const std::string where = std::string(source) + ": line " + std::to_string(line_number);
        if (value != "0" && value != "1" && value != "2")
            throw InvalidInput(where + ": " + quote(value) +
                               " is not a role (0 fixed, 1 free, 2 handle)");
        if (vertex == n_vertices)
            throw InvalidInput(where + ": more values than the mesh's " +
                               std::to_string(n_vertices) + " vertices");
        const int v = static_cast<int>(vertex++);
        if (value == "0")
            roles.fixed.push_back(v);
        else
            roles.roi.push_back(v);
        if (value == "2")
            roles.handle.push_back(v);
    }
    if (in.bad())
        throw IoError(std::string(source) + ": read error");
    if (vertex != n_vertices)
        throw InvalidInput(std::string(source) + ": " + std::to_string(vertex) +
                           " values for the mesh's " + std::to_string(n_vertices) +
                           " vertices (a .sel file gives one per vertex)");
    if (roles.handle.empty())
        throw InvalidInput(std::string(source) + ": no vertex is marked 2 (handle)");
    return roles;
}

SelRoles read_sel_file(const std::filesystem::path& path, std::size_t n_vertices)
{
    std::ifstream in(path);
    if (!in)
        throw IoError(printable(path.string()) + ": cannot open the selection file");
    return read_sel(in, printable(path.string()), n_vertices);
}

VertexIndices select_vertices(const Selection& selection, const Mesh& mesh, const FaceGroups& groups)
{
    VertexIndices result;
    const auto pick = [&](auto&& inside) {
        for (auto v : mesh.vertices())
            if (inside(point(mesh, v)))
                result.push_back(v.idx());
    };
    if (const auto* s = std::get_if<GroupSelection>(&selection))
    {
        if (groups.empty())
            throw InvalidInput("selection " + quote("group:" + s->name) + ": the mesh has no groups "
                               "(only OBJ files carry them)");
        result = groups.vertices(mesh, s->name);
    }
    else if (const auto* s = std::get_if<IdsSelection>(&selection))
    {
        const std::string extension = io::lower(s->file.extension().string());
        if (extension == ".sel")
            throw InvalidInput(printable(s->file.string()) +
                               ": a .sel file gives the handle, fixed and region sets together, "
                               "not one set of ids");
        std::ifstream in(s->file);
        if (!in)
            throw IoError(printable(s->file.string()) + ": cannot open the vertex id file");
        result = extension == ".dmat" ? read_dmat_ids(in, printable(s->file.string()), mesh.n_vertices())
                                      : read_vertex_ids(in, printable(s->file.string()), mesh.n_vertices());
    }
    else if (const auto* s = std::get_if<SphereSelection>(&selection))
        pick([&](const Vec3& p) { return (p - s->center).squaredNorm() <= s->radius * s->radius; });
    else if (const auto* s = std::get_if<BoxSelection>(&selection))
        pick([&](const Vec3& p) {
            return (p.array() >= s->lower.array()).all() && (p.array() <= s->upper.array()).all();
        });
    else if (const auto* s = std::get_if<SlabSelection>(&selection))
    {
        const Eigen::AlignedBox<double, 3> box = bounding_box(mesh);
        const int c = slab_coordinate(s->axis, box);
        // (1 − t)·m + t·M is m at t = 0 and M at t = 1 exactly, so `slab:x,0,1` is every vertex.
        const double lo = (1.0 - s->lower) * box.min()[c] + s->lower * box.max()[c];
        const double hi = (1.0 - s->upper) * box.min()[c] + s->upper * box.max()[c];
        pick([&](const Vec3& p) { return p[c] >= lo && p[c] <= hi; });
    }
    else
        pick([](const Vec3&) { return true; });

    if (result.empty())
        throw InvalidInput("selection " + quote(describe(selection)) + " matches no vertex");
    return result;
}

int slab_coordinate(SlabAxis axis, const Mesh& mesh)
{
    if (axis != SlabAxis::Longest)
        return static_cast<int>(axis);
    return mesh.n_vertices() == 0 ? 0 : slab_coordinate(axis, bounding_box(mesh));
}

VertexIndices select_vertices(std::string_view spec, const Mesh& mesh, const FaceGroups& groups)
{
    return select_vertices(parse_selection(spec), mesh, groups);
}

VertexIndices select_union(const std::vector<std::string>& specs, const Mesh& mesh, const FaceGroups& groups)
{
    VertexIndices all;
    for (const auto& spec : specs)
    {
        const VertexIndices v = select_vertices(spec, mesh, groups);
        all.insert(all.end(), v.begin(), v.end());
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
}

}  // namespace lapdeform
