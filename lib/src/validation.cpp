#include "detail/message.h"
#include "detail/disjoint_sets.h"

#include <lapdeform/errors.h>
#include <lapdeform/validation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <numeric>
#include <string>
#include <tuple>

namespace lapdeform {

namespace {

using detail::counted;
using detail::DisjointSets;

// "1.2e+155": magnitudes far from 1 in three significant digits.
std::string scientific(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
}

// Collects one kind's count and first examples; added to the report only when non-zero.
class Collector
{
  public:
    Collector(FindingKind kind, Severity severity, std::size_t max_examples)
        : max_examples_(max_examples)
    {
        finding_.kind = kind;
        finding_.severity = severity;
    }

    void add(std::vector<int> example)
    {
        ++finding_.count;
        if (finding_.examples.size() < max_examples_)
            finding_.examples.push_back(std::move(example));
    }

    void add_count(std::size_t n) { finding_.count += n; }

    void finish(MeshReport& report, std::string message)
    {
        if (finding_.count == 0)
            return;
        finding_.message = std::move(message);
        report.findings.push_back(std::move(finding_));
    }

    std::size_t count() const { return finding_.count; }

  private:
    Finding finding_;
    std::size_t max_examples_;
};

struct Triangle
{
    std::array<int, 3> v;  // file vertices, in the face's order
    int face;
};

// A face's directed edge u → v as an undirected key and its direction.
struct EdgeUse
{
    int a, b;      // a < b
    bool forward;  // the face goes a → b
    int face;

    bool operator<(const EdgeUse& o) const { return std::tie(a, b, face) < std::tie(o.a, o.b, o.face); }
};

// One corner of a face seen from its vertex: the opposite edge is part of the vertex's link.
struct Corner
{
    int vertex;
    int left, right;

    bool operator<(const Corner& o) const { return vertex < o.vertex; }
};

// The number of connected pieces of a vertex's link (the opposite edges of its corners). One
// piece is a fan: a disk or a half-disk; more is a bowtie.
int fans(const Corner* begin, const Corner* end, std::vector<int>& ends)
{
    ends.clear();
    for (const Corner* c = begin; c != end; ++c)
    {
        ends.push_back(c->left);
        ends.push_back(c->right);
    }
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    const auto local = [&](int v)
    { return static_cast<int>(std::lower_bound(ends.begin(), ends.end(), v) - ends.begin()); };
    DisjointSets pieces(ends.size());
    for (const Corner* c = begin; c != end; ++c)
        pieces.unite(local(c->left), local(c->right));
    int n = 0;
    for (std::size_t i = 0; i < ends.size(); ++i)
        if (pieces.find(static_cast<int>(i)) == static_cast<int>(i))
            ++n;
    return n;
}

MeshReport validate(const Mesh& mesh, std::size_t n_file, const std::vector<int>& split_from,
                    const ValidationOptions& options)
{
    const std::size_t n = mesh.n_vertices();
    const std::size_t k = options.max_examples;
    MeshReport report;
    report.vertices = n;
    report.file_vertices = n_file;
    report.faces = mesh.n_faces();
    report.edges = mesh.n_edges();

    const auto file_vertex = [&](int v)
    { return static_cast<std::size_t>(v) < n_file ? v : split_from[v - n_file]; };

    Collector empty(FindingKind::EmptyMesh, Severity::Error, k);
    if (n == 0 || mesh.n_faces() == 0)
        empty.add_count(1);
    empty.finish(report, n == 0 ? "the mesh has no vertex" : "the mesh has no face");

    // Non-finite coordinates: the readers refuse them, but a mesh built in memory may have them
    // and every solve would spread them.
    Collector non_finite(FindingKind::NonFiniteCoordinates, Severity::Error, k);
    for (std::size_t i = 0; i < n; ++i)
    {
        const auto& p = mesh.point(Mesh::VertexHandle(static_cast<int>(i)));
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
            non_finite.add({static_cast<int>(i)});
    }
    non_finite.finish(report, counted(non_finite.count(), "vertex has", "vertices have") +
                                  " a NaN or infinite coordinate: deform refuses them");

    // The scale: coordinates so large or a mesh so small that the solve's lengths to the sixth
    // power leave the doubles' normal range.
    {
        report.scale = coordinate_scale(mesh);
        const CoordinateScale& scale = report.scale;
        Collector range(FindingKind::CoordinateRange, Severity::Error, k);
        const std::string problem = scale.problem();
        if (!problem.empty())
        {
            if (scale.largest_magnitude > kMaxCoordinate)
                range.add({scale.largest});
            else
                range.add_count(1);
        }
        range.finish(report, problem + "; deform refuses the mesh");
    }

    std::vector<Triangle> triangles;
    triangles.reserve(mesh.n_faces());
    std::vector<char> referenced(n, 0);
    const bool uniform = options.weighting == Weighting::Uniform;
    Collector degenerate(FindingKind::DegenerateTriangles,
                         options.degenerate == DegenerateTriangles::Error ? Severity::Error
                         : uniform                                        ? Severity::Note
                                                                          : Severity::Warning,
                         k);
    for (const auto f : mesh.faces())
    {
        Triangle t{{-1, -1, -1}, f.idx()};
        std::array<Vec3, 3> p;
        int c = 0;
        for (const auto v : f.vertices())
        {
            if (c == 3)
                throw InvalidInput("face " + std::to_string(f.idx()) +
                                   " is not a triangle");
            referenced[v.idx()] = 1;
            p[c] = point(mesh, v);
            t.v[c++] = file_vertex(v.idx());
        }
        if (is_degenerate_triangle(p[0], p[1], p[2], options.degenerate_tolerance))
            degenerate.add({f.idx()});
        triangles.push_back(t);
    }
    degenerate.finish(report,
                      counted(degenerate.count(), "degenerate triangle", "degenerate triangles") +
                          (options.degenerate == DegenerateTriangles::Error
                               ? ": refused with --degenerate error"
                           : uniform ? ": uniform weights do not depend on their shape"
                                     : ": they contribute no cotangent or mean-value weight"));

    // Duplicate vertices: sort the file's vertices by position; equal neighbours are duplicates.
    {
        std::vector<int> order(n_file);
        std::iota(order.begin(), order.end(), 0);
        const auto key = [&](int i)
        {
            const auto& p = mesh.point(Mesh::VertexHandle(i));
            return std::make_tuple(p[0], p[1], p[2]);
        };
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
        Collector duplicates(FindingKind::DuplicateVertices, Severity::Warning, k);
        std::vector<std::vector<int>> found;
        for (std::size_t i = 1, first = 0; i < order.size(); ++i)
        {
            if (key(order[i]) == key(order[first]))
                found.push_back({order[i], order[first]});
            else
                first = i;
        }
        std::sort(found.begin(), found.end());
        for (auto& d : found)
            duplicates.add(std::move(d));
        duplicates.finish(report, counted(duplicates.count(), "vertex is", "vertices are") +
                                      " at the position of an earlier vertex: they are not "
                                      "merged (a crack there is a seam the deformation may open)");
    }

    // Duplicate faces: equal sorted vertex triples. The edge and fan checks below skip the
    // repeats, so that a doubled face is reported once, not also as flipped or non-manifold.
    std::vector<char> repeat(triangles.size(), 0);
    {
        std::vector<std::pair<std::array<int, 3>, int>> keys;
        keys.reserve(triangles.size());
        for (const auto& t : triangles)
        {
            std::array<int, 3> s = t.v;
            std::sort(s.begin(), s.end());
            keys.push_back({s, t.face});
        }
        std::sort(keys.begin(), keys.end());
        Collector duplicates(FindingKind::DuplicateFaces, Severity::Warning, k);
        std::vector<std::vector<int>> found;
        for (std::size_t i = 1, first = 0; i < keys.size(); ++i)
        {
            if (keys[i].first == keys[first].first)
            {
                found.push_back({keys[i].second, keys[first].second});
                repeat[keys[i].second] = 1;
            }
            else
                first = i;
        }
        std::sort(found.begin(), found.end());
        for (auto& d : found)
            duplicates.add(std::move(d));
        duplicates.finish(report, counted(duplicates.count(), "face repeats", "faces repeat") +
                                      " the vertices of an earlier face");
    }

    Collector isolated(FindingKind::IsolatedVertices, Severity::Warning, k);
    for (std::size_t i = 0; i < n; ++i)
        if (!referenced[i])
            isolated.add({static_cast<int>(i)});
    isolated.finish(report, counted(isolated.count(), "vertex is", "vertices are") +
                                " referenced by no face: they keep their position");

    // Edges of the file's connectivity: more than two faces is non-manifold; two faces going the
    // same way is an orientation flip.
    {
        std::vector<EdgeUse> uses;
        uses.reserve(3 * triangles.size());
        for (const auto& t : triangles)
            for (int c = 0; c < 3 && !repeat[t.face]; ++c)
            {
                const int u = t.v[c], v = t.v[(c + 1) % 3];
                uses.push_back({std::min(u, v), std::max(u, v), u < v, t.face});
            }
        std::sort(uses.begin(), uses.end());
        Collector non_manifold(FindingKind::NonManifoldEdges, Severity::Warning, k);
        Collector flipped(FindingKind::InconsistentOrientation, Severity::Warning, k);
        for (std::size_t i = 0; i < uses.size();)
        {
            std::size_t j = i;
            while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b)
                ++j;
            const std::size_t faces = j - i;
            if (faces > 2)
                non_manifold.add({uses[i].a, uses[i].b, static_cast<int>(faces)});
            else if (faces == 2 && uses[i].forward == uses[i + 1].forward)
                flipped.add({uses[i].a, uses[i].b});
            i = j;
        }
        non_manifold.finish(report, counted(non_manifold.count(), "edge is", "edges are") +
                                        " shared by more than two faces");
        flipped.finish(report, counted(flipped.count(), "edge has", "edges have") +
                                   " two faces of opposite orientation");
    }

    // Vertices whose faces form more than one fan.
    {
        std::vector<Corner> corners;
        corners.reserve(3 * triangles.size());
        for (const auto& t : triangles)
            for (int c = 0; c < 3 && !repeat[t.face]; ++c)
                corners.push_back({t.v[c], t.v[(c + 1) % 3], t.v[(c + 2) % 3]});
        std::stable_sort(corners.begin(), corners.end());
        Collector bowties(FindingKind::NonManifoldVertices, Severity::Warning, k);
        std::vector<int> scratch;
        for (std::size_t i = 0; i < corners.size();)
        {
            std::size_t j = i;
            while (j < corners.size() && corners[j].vertex == corners[i].vertex)
                ++j;
            const int pieces = fans(corners.data() + i, corners.data() + j, scratch);
            if (pieces > 1)
                bowties.add({corners[i].vertex, pieces});
            i = j;
        }
        bowties.finish(report, counted(bowties.count(), "vertex joins", "vertices join") +
                                   " several fans of faces");
    }

    Collector split(FindingKind::SplitVertices, Severity::Note, k);
    for (std::size_t i = 0; i < split_from.size(); ++i)
        split.add({static_cast<int>(n_file + i), split_from[i]});
    split.finish(report, counted(split.count(), "vertex was", "vertices were") +
                             " copied at non-manifold edges or vertices when reading, so that "
                             "the mesh is manifold");

    // Components of the mesh as read, through its faces (what a deformation sees), and of the
    // file's connectivity (the split copies merged back).
    {
        DisjointSets parts(n), file_parts(n_file);
        for (const auto f : mesh.faces())
        {
            const Triangle& t = triangles[f.idx()];
            const int first = f.halfedge().to().idx();
            for (const auto v : f.vertices())
                parts.unite(v.idx(), first);
            file_parts.unite(t.v[0], t.v[1]);
            file_parts.unite(t.v[0], t.v[2]);
        }
        std::vector<int> size(n, 0), smallest(n, -1);
        std::vector<char> file_root(n_file, 0);
        for (std::size_t i = 0; i < n; ++i)
            if (referenced[i])
            {
                const int root = parts.find(static_cast<int>(i));
                if (size[root]++ == 0)
                    smallest[root] = static_cast<int>(i);
                file_root[file_parts.find(file_vertex(static_cast<int>(i)))] = 1;
            }
        std::vector<std::vector<int>> found;
        for (std::size_t i = 0; i < n; ++i)
            if (size[i] > 0)
                found.push_back({size[i], smallest[i]});
        report.components = found.size();
        report.file_components =
            static_cast<std::size_t>(std::count(file_root.begin(), file_root.end(), 1));
        // The largest parts first: they are the ones a user recognises.
        std::sort(found.begin(), found.end(),
                  [](const auto& a, const auto& b) { return std::tie(b[0], a[1]) < std::tie(a[0], b[1]); });
        Collector components(FindingKind::Components, Severity::Warning, k);
        if (found.size() > 1)
            for (auto& c : found)
                components.add(std::move(c));
        std::string message = counted(components.count(), "connected part", "connected parts");
        if (report.file_components != report.components)
            message += " (" + std::to_string(report.file_components) +
                       " in the file's connectivity; the vertex copies made when reading "
                       "separate the others)";
        components.finish(report, message + ": deform needs a handle or fixed vertex in each");
    }

    // Boundary loops of the (manifold) half-edge mesh.
    {
        std::vector<char> seen(mesh.n_halfedges(), 0);
        Collector loops(FindingKind::BoundaryLoops, Severity::Note, k);
        for (const auto h : mesh.halfedges())
        {
            if (!h.is_boundary() || seen[h.idx()])
                continue;
            int length = 0;
            int smallest = h.from().idx();
            auto g = h;
            do
            {
                seen[g.idx()] = 1;
                ++length;
                smallest = std::min(smallest, g.from().idx());
                g = g.next();
            } while (g != h && !seen[g.idx()]);
            loops.add({length, smallest});
        }
        report.boundary_loops = loops.count();
        loops.finish(report, counted(loops.count(), "boundary loop", "boundary loops"));
    }

    std::stable_sort(report.findings.begin(), report.findings.end(),
                     [](const Finding& a, const Finding& b) { return a.kind < b.kind; });
    return report;
}

}  // namespace

double CoordinateScale::diagonal() const
{
    // Halved before the norm, so the diagonal of a box up to the largest double is finite.
    return 2.0 * (0.5 * box_max - 0.5 * box_min).stableNorm();
}

std::string CoordinateScale::problem() const
{
    if (largest_magnitude > kMaxCoordinate)
        return "a coordinate reaches " + scientific(largest_magnitude) + " (vertex " +
               std::to_string(largest) +
               "), beyond ±1e50: the volumes and their gradients in the solve would overflow (scale "
               "the mesh down)";
    const double d = diagonal();
    if (d > 0.0 && d < kMinDiagonal)
        return "the bounding-box diagonal is " + scientific(d) +
               ", below 1e-50: the volumes and their gradients in the solve would underflow (scale "
               "the mesh up)";
    return "";
}

CoordinateScale coordinate_scale(const Mesh& mesh)
{
    CoordinateScale s;
    bool any = false;
    for (const auto v : mesh.vertices())
    {
        const Vec3 p = point(mesh, v);
        if (!p.allFinite())
        {
            if (s.first_non_finite < 0)
                s.first_non_finite = v.idx();
            continue;
        }
        s.box_min = any ? s.box_min.cwiseMin(p) : p;
        s.box_max = any ? s.box_max.cwiseMax(p) : p;
        any = true;
        const double magnitude = p.cwiseAbs().maxCoeff();
        if (magnitude > s.largest_magnitude)
        {
            s.largest_magnitude = magnitude;
            s.largest = v.idx();
        }
    }
    return s;
}

std::string_view to_string(FindingKind kind)
{
    switch (kind)
    {
        case FindingKind::EmptyMesh: return "empty_mesh";
        case FindingKind::NonFiniteCoordinates: return "non_finite_coordinates";
        case FindingKind::CoordinateRange: return "coordinate_range";
        case FindingKind::DegenerateTriangles: return "degenerate_triangles";
        case FindingKind::DuplicateVertices: return "duplicate_vertices";
        case FindingKind::DuplicateFaces: return "duplicate_faces";
        case FindingKind::IsolatedVertices: return "isolated_vertices";
        case FindingKind::NonManifoldEdges: return "non_manifold_edges";
        case FindingKind::NonManifoldVertices: return "non_manifold_vertices";
        case FindingKind::InconsistentOrientation: return "inconsistent_orientation";
        case FindingKind::SplitVertices: return "split_vertices";
        case FindingKind::Components: return "components";
        case FindingKind::BoundaryLoops: return "boundary_loops";
    }
    return "unknown";
}

std::string_view to_string(Severity severity)
{
    switch (severity)
    {
        case Severity::Note: return "note";
        case Severity::Warning: return "warning";
        case Severity::Error: return "error";
    }
    return "unknown";
}

const Finding* MeshReport::find(FindingKind kind) const
{
    for (const auto& f : findings)
        if (f.kind == kind)
            return &f;
    return nullptr;
}

std::size_t MeshReport::count(FindingKind kind) const
{
    const Finding* f = find(kind);
    return f == nullptr ? 0 : f->count;
}

bool MeshReport::deformable() const
{
    return std::none_of(findings.begin(), findings.end(),
                        [](const Finding& f) { return f.severity == Severity::Error; });
}

MeshReport validate_mesh(const MeshFile& file, const ValidationOptions& options)
{
    const std::size_t n = file.mesh.n_vertices();
    const std::size_t copies = file.split_from.size();
    if (copies > n || (file.file_vertices != 0 && file.file_vertices + copies != n))
        throw InvalidInput(std::to_string(copies) + " split vertices and " +
                           std::to_string(file.file_vertices) + " file vertices do not add up to " +
                           std::to_string(n) + " vertices");
    const std::size_t n_file = n - copies;
    for (int from : file.split_from)
        if (from < 0 || static_cast<std::size_t>(from) >= n_file)
            throw InvalidInput("split vertex copies vertex " + std::to_string(from) +
                               ", which is not one of the file's " + std::to_string(n_file));
    MeshReport report = validate(file.mesh, n_file, file.split_from, options);
    if (file.groups.of_face.size() == file.mesh.n_faces())
    {
        report.groups.resize(file.groups.names.size());
        std::vector<std::vector<int>> vertices(file.groups.names.size());
        for (const auto f : file.mesh.faces())
        {
            const int g = file.groups.of_face[static_cast<std::size_t>(f.idx())];
            if (g < 0 || static_cast<std::size_t>(g) >= report.groups.size())
                continue;
            ++report.groups[static_cast<std::size_t>(g)].faces;
            for (const auto v : file.mesh.fv_range(f))
                vertices[static_cast<std::size_t>(g)].push_back(v.idx());
        }
        for (std::size_t g = 0; g < report.groups.size(); ++g)
        {
            auto& v = vertices[g];
            std::sort(v.begin(), v.end());
            report.groups[g].name = file.groups.names[g];
            report.groups[g].vertices =
                static_cast<std::size_t>(std::unique(v.begin(), v.end()) - v.begin());
        }
    }
    return report;
}

MeshReport validate_mesh(const Mesh& mesh, const ValidationOptions& options)
{
    return validate(mesh, mesh.n_vertices(), {}, options);
}

}  // namespace lapdeform
