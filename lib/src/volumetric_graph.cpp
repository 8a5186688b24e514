#include <lapdeform/volumetric_graph.h>

#include "detail/disjoint_sets.h"
#include "detail/graph_shell.h"
#include "detail/huge_pages.h"
#include "detail/message.h"
#include "detail/progress_scope.h"
#include "detail/signed_volume.h"

#include <lapdeform/bvh.h>
#include <lapdeform/errors.h>
#include <lapdeform/timing.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <future>
#include <limits>
#include <numeric>
#include <optional>
#include <string>

namespace lapdeform {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

using detail::Part;
using detail::Shell;

double signed_volume_of(const Positions& x, const std::vector<Triangle>& triangles,
                        const std::vector<int>& faces)
{
    std::vector<Triangle> part;
    part.reserve(faces.size());
    for (const int f : faces)
        part.push_back(triangles[static_cast<std::size_t>(f)]);
    return detail::six_signed_volume(x, part) / 6.0;
}

// The mesh's connected parts, after checking that the graph can be built on it.
std::vector<Part> closed_parts(const Mesh& mesh, const Positions& p, const std::vector<Triangle>& triangles)
{
    if (mesh.n_vertices() == 0 || mesh.n_faces() == 0)
        throw InvalidInput("the mesh is empty");
    if (!p.allFinite())
        throw InvalidInput("the mesh has a non-finite coordinate");
    int boundary = 0, boundary_vertex = -1;
    for (const auto h : mesh.halfedges())
        if (mesh.is_boundary(h) && boundary++ == 0)
            boundary_vertex = mesh.to_vertex_handle(h).idx();
    if (boundary > 0)
        throw InvalidInput("the mesh is open (" + std::to_string(boundary) +
                           " boundary edges, one at vertex " + std::to_string(boundary_vertex) +
                           "): the graph needs a closed surface");
    for (const auto v : mesh.vertices())
        if (mesh.is_isolated(v))
            throw InvalidInput("vertex " + std::to_string(v.idx()) + " is on no face");

    const int n = static_cast<int>(mesh.n_vertices());
    detail::DisjointSets sets(n);
    for (const Triangle& t : triangles)
    {
        sets.unite(t[0], t[1]);
        sets.unite(t[0], t[2]);
    }
    std::vector<int> part_of_root(n, -1);
    std::vector<Part> parts;
    for (int v = 0; v < n; ++v)
    {
        const int root = sets.find(v);
        if (part_of_root[root] < 0)
        {
            part_of_root[root] = static_cast<int>(parts.size());
            parts.emplace_back();
        }
        parts[part_of_root[root]].vertices.push_back(v);
    }
    for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
        parts[part_of_root[sets.find(triangles[f][0])]].faces.push_back(f);
    for (Part& part : parts)
    {
        Box3 box;
        for (int v : part.vertices)
            box.extend(Vec3(p.row(v).transpose()));
        part.diagonal = box.diagonal().norm();
        const double volume = signed_volume_of(p, triangles, part.faces);
        // A closed surface of zero volume (flat, or folded onto itself) has no inside.
        if (!(std::abs(volume) > 1e-12 * std::pow(part.diagonal, 3)))
            throw InvalidInput("the component of vertex " + std::to_string(part.vertices.front()) +
                               " encloses no volume");
        part.orientation = volume > 0.0 ? 1 : -1;
    }
    return parts;
}


// The lattice of one part: nodes, edges among them and to the inner shell, anchors.
struct Lattice
{
    std::vector<Vec3> nodes;
    std::vector<double> clearance;             // distance to M_in (∞ beyond the search radius)
    std::vector<std::array<int, 2>> edges;     // node–node, local indices
    std::vector<std::array<int, 2>> to_shell;  // {node, shell vertex}
    std::vector<int> anchor;                   // nearest surface vertex per node
};

// `part`: a part of the mesh the inner shell `inner` offsets (its `triangles`); `surface_vertices`:
// the vertices of the surface part it belongs to, whose nearest one anchors each node.
Lattice build_lattice(const Part& part, const Positions& inner, const std::vector<Triangle>& triangles,
                      const std::vector<int>& surface_vertices, const Positions& surface_points, double h,
                      const VolumetricGraphOptions& options)
{
    Lattice lattice;
    std::vector<Triangle> part_triangles;
    part_triangles.reserve(part.faces.size());
    for (int f : part.faces)
        part_triangles.push_back(triangles[f]);
    const TriangleBvh shell(inner, std::move(part_triangles));

    Box3 box;
    for (int v : part.vertices)
        box.extend(Vec3(inner.row(v).transpose()));
    Eigen::Array3i m;
    Vec3 origin;
    for (int k = 0; k < 3; ++k)
    {
        m[k] = static_cast<int>(std::floor(box.sizes()[k] / h)) + 1;
        origin[k] = box.center()[k] - 0.5 * h * (m[k] - 1);
    }
    // Node ids: grid points (i, j, k), i < m, then cell centres (i, j, k), i < m − 1.
    const Eigen::Array3i mc = (m - 1).max(0);
    const std::size_t grid_count = static_cast<std::size_t>(m.prod());
    auto grid_index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * m[1] + j) * m[0] + i; };
    auto centre_index = [&](int i, int j, int k) {
        return grid_count + (static_cast<std::size_t>(k) * mc[1] + j) * mc[0] + i;
    };
    std::vector<int> node_of(grid_count + static_cast<std::size_t>(mc.prod()), -1);

    const double clearance = options.lattice_clearance * h;
    const double radius = options.shell_connection_radius * h;
    const double search = std::max(radius, h);
    auto keep_line = [&](double y, double z, int count, double x0, auto index_of) {
        const std::vector<LineCrossing> crossings = shell.x_line_crossings(y, z);
        // Winding number at x: the signed crossings beyond x.
        int winding = 0;
        for (const LineCrossing& c : crossings)
            winding += c.sign;
        std::size_t next = 0;
        for (int i = 0; i < count; ++i)
        {
            const double x = x0 + h * i;
            while (next < crossings.size() && crossings[next].x <= x)
                winding -= crossings[next++].sign;
            if (winding == 0)
                continue;
            const Vec3 q(x, y, z);
            const NearestPoint near = shell.nearest(q, search);
            if (near.triangle >= 0 && near.distance < clearance)
                continue;
            node_of[index_of(i)] = static_cast<int>(lattice.nodes.size());
            lattice.nodes.push_back(q);
            lattice.clearance.push_back(near.triangle >= 0 ? near.distance : infinity);
        }
    };
    for (int k = 0; k < m[2]; ++k)
        for (int j = 0; j < m[1]; ++j)
            keep_line(origin.y() + h * j, origin.z() + h * k, m[0], origin.x(),
                      [&](int i) { return grid_index(i, j, k); });
    for (int k = 0; k < mc[2]; ++k)
        for (int j = 0; j < mc[1]; ++j)
            keep_line(origin.y() + h * (j + 0.5), origin.z() + h * (k + 0.5), mc[0], origin.x() + 0.5 * h,
                      [&](int i) { return centre_index(i, j, k); });

    // An edge of length ℓ can only cross M_in when M_in comes within ℓ/2 of one of its ends.
    auto join = [&](int a, int b) {
        if (a < 0 || b < 0)
            return;
        const double length = (lattice.nodes[a] - lattice.nodes[b]).norm();
        const double ca = lattice.clearance[a], cb = lattice.clearance[b];
        const bool safe = ca >= length || cb >= length || (ca > 0.5 * length && cb > 0.5 * length);
        if (safe || !shell.intersects_segment(lattice.nodes[a], lattice.nodes[b]))
            lattice.edges.push_back({std::min(a, b), std::max(a, b)});
    };
    for (int k = 0; k < m[2]; ++k)
        for (int j = 0; j < m[1]; ++j)
            for (int i = 0; i < m[0]; ++i)
            {
                const int a = node_of[grid_index(i, j, k)];
                if (a < 0)
                    continue;
                if (i + 1 < m[0])
                    join(a, node_of[grid_index(i + 1, j, k)]);
                if (j + 1 < m[1])
                    join(a, node_of[grid_index(i, j + 1, k)]);
                if (k + 1 < m[2])
                    join(a, node_of[grid_index(i, j, k + 1)]);
            }
    for (int k = 0; k < mc[2]; ++k)
        for (int j = 0; j < mc[1]; ++j)
            for (int i = 0; i < mc[0]; ++i)
            {
                const int a = node_of[centre_index(i, j, k)];
                if (a < 0)
                    continue;
                if (i + 1 < mc[0])
                    join(a, node_of[centre_index(i + 1, j, k)]);
                if (j + 1 < mc[1])
                    join(a, node_of[centre_index(i, j + 1, k)]);
                if (k + 1 < mc[2])
                    join(a, node_of[centre_index(i, j, k + 1)]);
                for (int corner = 0; corner < 8; ++corner)
                    join(a, node_of[grid_index(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1))]);
            }

    // Nodes near M_in to the M_in vertices they see within the radius.
    Positions part_inner(part.vertices.size(), 3), part_surface(surface_vertices.size(), 3);
    for (std::size_t k = 0; k < part.vertices.size(); ++k)
        part_inner.row(k) = inner.row(part.vertices[k]);
    for (std::size_t k = 0; k < surface_vertices.size(); ++k)
        part_surface.row(k) = surface_points.row(surface_vertices[k]);
    const PointTree inner_tree(std::move(part_inner));
    const PointTree surface_tree(std::move(part_surface));
    std::vector<int> near;
    int previous = -1;
    for (int a = 0; a < static_cast<int>(lattice.nodes.size()); ++a)
    {
        // Nodes come line by line, so the previous node's anchor is a close first guess.
        previous = surface_tree.nearest(lattice.nodes[a], previous);
        lattice.anchor.push_back(surface_vertices[previous]);
        if (lattice.clearance[a] > radius)
            continue;
        inner_tree.within(lattice.nodes[a], radius, near);
        for (int local : near)
        {
            const int v = part.vertices[local];
            if (!shell.intersects_segment(lattice.nodes[a], inner.row(v).transpose(), v))
                lattice.to_shell.push_back({a, v});
        }
    }

    // A lattice part that reaches no shell vertex is joined by its node nearest to M_in.
    detail::DisjointSets sets(lattice.nodes.size() + 1);
    const int shell_set = static_cast<int>(lattice.nodes.size());
    for (const auto& e : lattice.edges)
        sets.unite(e[0], e[1]);
    for (const auto& e : lattice.to_shell)
        sets.unite(e[0], shell_set);
    std::vector<int> closest(lattice.nodes.size(), -1);  // per root: its node nearest to M_in
    for (int a = 0; a < static_cast<int>(lattice.nodes.size()); ++a)
    {
        const int root = sets.find(a);
        if (root == sets.find(shell_set))
            continue;
        if (closest[root] < 0 || lattice.clearance[a] < lattice.clearance[closest[root]])
            closest[root] = a;
    }
    for (int a : closest)
        if (a >= 0)
            lattice.to_shell.push_back({a, part.vertices[inner_tree.nearest(lattice.nodes[a])]});
    return lattice;
}

// The mesh the shells offset: the surface itself or its simplified copy. Its vertex v is
// surface vertex origin[v].
struct ShellBase
{
    std::optional<detail::SimplifiedSurface> simplified;
    std::vector<int> origin;
    Positions p;
    std::vector<Triangle> triangles;
    std::vector<Part> parts;
};

// For every surface vertex, the shell-base vertex nearest to it among those of its own part.
std::vector<int> nearest_shell_vertex(const Positions& p, const std::vector<Part>& parts, const ShellBase& base)
{
    std::vector<int> part_of(p.rows());
    for (int k = 0; k < static_cast<int>(parts.size()); ++k)
        for (int v : parts[k].vertices)
            part_of[v] = k;
    std::vector<int> nearest(p.rows(), -1);
    for (const Part& shell_part : base.parts)
    {
        Positions x(shell_part.vertices.size(), 3);
        for (std::size_t k = 0; k < shell_part.vertices.size(); ++k)
            x.row(k) = base.p.row(shell_part.vertices[k]);
        const PointTree tree(std::move(x));
        int previous = -1;
        for (int u : parts[part_of[base.origin[shell_part.vertices.front()]]].vertices)
        {
            previous = tree.nearest(p.row(u).transpose(), previous);
            nearest[u] = shell_part.vertices[previous];
        }
    }
    return nearest;
}

}  // namespace

void validate(const VolumetricGraphOptions& o)
{
    const auto refuse = [](const char* field, const std::string& reason, double value) {
        throw InvalidOption("VolumetricGraphOptions", field, reason + ", not " + detail::shown(value));
    };
    const auto positive = [&](double value, const char* field) {
        if (!(value > 0.0) || !std::isfinite(value))
            refuse(field, "must be positive and finite", value);
    };
    const auto non_negative = [&](double value, const char* field) {
        if (!(value >= 0.0) || !std::isfinite(value))
            refuse(field, "must be non-negative and finite", value);
    };
    positive(o.inner_thickness_fraction, "inner_thickness_fraction");
    positive(o.inner_max_offset, "inner_max_offset");
    positive(o.outer_thickness_fraction, "outer_thickness_fraction");
    non_negative(o.outer_max_offset, "outer_max_offset");
    non_negative(o.offset_slope, "offset_slope");
    positive(o.lattice_spacing, "lattice_spacing");
    non_negative(o.lattice_budget, "lattice_budget");
    non_negative(o.lattice_clearance, "lattice_clearance");
    positive(o.shell_connection_radius, "shell_connection_radius");
    if (!(o.shell_fraction > 0.0 && o.shell_fraction <= 1.0))
        refuse("shell_fraction", "must be in (0, 1]", o.shell_fraction);
    if (o.max_shell_vertices < 0)
        refuse("max_shell_vertices", "must be non-negative", o.max_shell_vertices);
    if (o.offset_steps < 1 || o.offset_steps > 1000)
        refuse("offset_steps", "must be in [1, 1000]", o.offset_steps);
    if (o.step_refinements < 0 || o.step_refinements > 10)
        refuse("step_refinements", "must be in [0, 10]", o.step_refinements);
}

VolumetricGraph volumetric_graph(const Mesh& mesh, const VolumetricGraphOptions& options,
                                 ProgressSink* progress)
{
    const auto start = Clock::now();
    validate(options);
    detail::ProgressScope phase(progress, Phase::Graph, static_cast<std::int64_t>(mesh.n_vertices()));
    const Positions p = positions(mesh);
    const std::vector<Triangle> triangles = triangles_of(mesh);
    const std::vector<Part> parts = closed_parts(mesh, p, triangles);
    const int n = static_cast<int>(p.rows());
    std::vector<int> part_of(n);
    for (int k = 0; k < static_cast<int>(parts.size()); ++k)
        for (int v : parts[k].vertices)
            part_of[v] = k;

    ShellBase base;
    long wanted = std::lround(options.shell_fraction * n);
    if (options.max_shell_vertices > 0)
        wanted = std::min<long>(wanted, options.max_shell_vertices);
    const bool has_outer = options.outer_max_offset > 0.0;
    // The fraction done is the stages done: their costs vary too much with the mesh to weigh.
    const double stages = 3.0 + (wanted < n) + has_outer;
    double stages_done = 0.0;
    const auto stage_done = [&] { phase.advance(++stages_done / stages); };
    if (wanted < n)
    {
        base.simplified = detail::simplified_surface(mesh, static_cast<int>(wanted));
        base.origin = base.simplified->original;
        base.p = positions(base.simplified->mesh);
        base.triangles = triangles_of(base.simplified->mesh);
        base.parts = closed_parts(base.simplified->mesh, base.p, base.triangles);
        // The offsets' caps are fractions of the surface component's diagonal, not its copy's.
        for (Part& part : base.parts)
            part.diagonal = parts[part_of[base.origin[part.vertices.front()]]].diagonal;
        stage_done();
    }
    else
    {
        base.origin.resize(n);
        std::iota(base.origin.begin(), base.origin.end(), 0);
        base.p = p;
        base.triangles = triangles;
        base.parts = parts;
    }
    const Mesh& shell_mesh = base.simplified ? base.simplified->mesh : mesh;
    const int k = static_cast<int>(base.p.rows());

    std::vector<int> orientation(k);
    for (const Part& part : base.parts)
        for (int v : part.vertices)
            orientation[v] = part.orientation;
    const TriangleBvh surface(p, triangles);
    std::optional<TriangleBvh> simplified_bvh;
    if (base.simplified)
        simplified_bvh.emplace(base.p, base.triangles);
    // The shells keep clear of the mesh they offset; their targets are measured on the surface,
    // so that a shell vertex stays on its side of the surface.
    const TriangleBvh& offset = simplified_bvh ? *simplified_bvh : surface;
    const detail::VertexFaces around(k, base.triangles);
    const std::vector<std::array<int, 2>> defects = detail::surface_defects(offset);
    Positions normals;
    detail::vertex_normals(base.p, base.triangles, orientation, normals);

    // The two shells read the same inputs and write nothing shared: the outer one is built on a
    // second thread (or, where none can start, on this one when it is asked for), and the
    // progress is told on this one.
    const auto shell = [&](int direction, double thickness_fraction, double max_offset) {
        return detail::offset_shell(
            base.p, base.triangles, offset, orientation, around,
            detail::target_offsets(shell_mesh, base.p, surface, base.origin, normals, base.parts, direction,
                                   thickness_fraction, max_offset, options.offset_slope, base.simplified.has_value()),
            direction, defects, options);
    };
    std::future<Shell> outward;
    if (has_outer)
        outward = std::async(std::launch::async | std::launch::deferred, shell, +1,
                             options.outer_thickness_fraction, options.outer_max_offset);
    const Shell inner = shell(-1, options.inner_thickness_fraction, options.inner_max_offset);
    stage_done();
    Shell outer;
    if (has_outer)
    {
        outer = outward.get();
        stage_done();
    }

    // Lattice spacing: the inner shell's mean edge length, grown to keep within the node budget
    // (a BCC lattice of spacing h has 2/h³ nodes per unit volume).
    double h = options.lattice_spacing * mean_edge_length(shell_mesh, inner.points);
    if (options.lattice_budget > 0.0)
    {
        double volume = 0.0;
        for (const Part& part : base.parts)
            volume += std::abs(signed_volume_of(inner.points, base.triangles, part.faces));
        h = std::max(h, std::cbrt(2.0 * volume / (options.lattice_budget * k)));
    }
    std::vector<Lattice> lattices;
    lattices.reserve(base.parts.size());
    for (const Part& part : base.parts)
        lattices.push_back(build_lattice(part, inner.points, base.triangles,
                                         parts[part_of[base.origin[part.vertices.front()]]].vertices, p, h, options));
    stage_done();

    // Assemble: surface, inner shell, outer shell, lattice nodes part by part.
    VolumetricGraph graph;
    const int shells = has_outer ? 2 : 1;
    int lattice_total = 0;
    for (const Lattice& l : lattices)
        lattice_total += static_cast<int>(l.nodes.size());
    const int total = n + shells * k + lattice_total;
    graph.points.resize(total, 3);
    graph.kinds.resize(total);
    graph.anchor.resize(total);
    graph.shell_faces = base.triangles;
    graph.points.topRows(n) = p;
    graph.points.middleRows(n, k) = inner.points;
    if (has_outer)
        graph.points.middleRows(n + k, k) = outer.points;
    for (int v = 0; v < n; ++v)
    {
        graph.kinds[v] = GraphPointKind::Surface;
        graph.anchor[v] = v;
    }
    for (int s = 0; s < shells; ++s)
        for (int v = 0; v < k; ++v)
        {
            graph.kinds[n + s * k + v] = s == 0 ? GraphPointKind::InnerShell : GraphPointKind::OuterShell;
            graph.anchor[n + s * k + v] = base.origin[v];
        }
    auto& edges = graph.edges;
    auto add_mesh_edges = [&](const Mesh& m, int offset_of_rows) {
        for (const auto e : m.edges())
        {
            const auto he = m.halfedge_handle(e, 0);
            const int a = m.from_vertex_handle(he).idx(), b = m.to_vertex_handle(he).idx();
            edges.push_back({offset_of_rows + std::min(a, b), offset_of_rows + std::max(a, b)});
        }
    };
    add_mesh_edges(mesh, 0);
    for (int s = 0; s < shells; ++s)
        add_mesh_edges(shell_mesh, n + s * k);
    // Each shell vertex to the surface vertex it was offset from; on a simplified shell also
    // each surface vertex to the shell vertices nearest to it, so that every one has a twin.
    for (int s = 0; s < shells; ++s)
        for (int v = 0; v < k; ++v)
            edges.push_back({base.origin[v], n + s * k + v});
    if (base.simplified)
    {
        const std::vector<int> nearest = nearest_shell_vertex(p, parts, base);
        for (int u = 0; u < n; ++u)
            for (int s = 0; s < shells; ++s)
                edges.push_back({u, n + s * k + nearest[u]});
    }
    int row = n + shells * k;
    for (const Lattice& l : lattices)
    {
        for (std::size_t a = 0; a < l.nodes.size(); ++a)
        {
            graph.points.row(row + a) = l.nodes[a].transpose();
            graph.kinds[row + a] = GraphPointKind::Lattice;
            graph.anchor[row + a] = l.anchor[a];
        }
        for (const auto& e : l.edges)
            edges.push_back({row + e[0], row + e[1]});
        for (const auto& e : l.to_shell)
            edges.push_back({n + e[1], row + e[0]});
        row += static_cast<int>(l.nodes.size());
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

    detail::DisjointSets sets(total);
    for (const auto& e : edges)
        sets.unite(e[0], e[1]);
    int components = 0;
    for (int i = 0; i < total; ++i)
        components += sets.find(i) == i;
    assert(components == static_cast<int>(parts.size()) && "every lattice part is joined to its shell");

    GraphStatistics& s = graph.statistics;
    s.surface_points = n;
    s.inner_points = k;
    s.outer_points = has_outer ? k : 0;
    s.lattice_points = lattice_total;
    s.edges = static_cast<int>(edges.size());
    s.inner = detail::reached_of(inner);
    if (has_outer)
        s.outer = detail::reached_of(outer);
    s.lattice_spacing = h;
    s.undone_steps = inner.undone + outer.undone;
    s.surface_intersections = static_cast<int>(defects.size());
    s.components = components;
    s.build_ms = milliseconds_since(start);
    phase.finish({{"surface points", static_cast<double>(s.surface_points)},
                  {"inner-shell points", static_cast<double>(s.inner_points)},
                  {"lattice points", static_cast<double>(s.lattice_points)},
                  {"outer-shell points", static_cast<double>(s.outer_points)},
                  {"edges", static_cast<double>(s.edges)},
                  {"components", static_cast<double>(s.components)}});
    return graph;
}

namespace {

// The weight of each edge of the graph, in the order of `graph.edges`: 1/|e| (an edge shorter
// than 10⁻⁶ of the mean length counted as that long) or 1.
std::vector<double> edge_weights(const VolumetricGraph& graph, GraphWeighting weighting)
{
    std::vector<double> weight(graph.edges.size(), 1.0);
    if (weighting == GraphWeighting::Uniform)
        return weight;
    double mean = 0.0;
    for (std::size_t k = 0; k < graph.edges.size(); ++k)
    {
        const auto& e = graph.edges[k];
        weight[k] = (graph.points.row(e[0]) - graph.points.row(e[1])).norm();
        mean += weight[k];
    }
    if (!graph.edges.empty())
        mean /= static_cast<double>(graph.edges.size());
    const double shortest = 1e-6 * mean;
    for (double& w : weight)
        w = 1.0 / std::max(w, shortest);
    return weight;
}

// Checks that the edges are pairs i < j of the graph's points, sorted and unique.
void check_edges(const VolumetricGraph& graph)
{
    const auto size = graph.points.rows();
    for (std::size_t k = 0; k < graph.edges.size(); ++k)
    {
        const auto& [i, j] = graph.edges[k];
        if (i < 0 || j >= size || i >= j || (k > 0 && graph.edges[k - 1] >= graph.edges[k]))
            throw InvalidInput("graph edge " + std::to_string(k) + " {" + std::to_string(i) + ", " +
                               std::to_string(j) + "} is not a pair i < j of the " + std::to_string(size) +
                               " points after the edge before it (the edges must be sorted and unique)");
    }
}

}  // namespace

Eigen::SparseMatrix<double> graph_laplacian(const VolumetricGraph& graph, GraphWeighting weighting)
{
    check_edges(graph);
    const auto size = static_cast<std::size_t>(graph.points.rows());
    if (size + 2 * graph.edges.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw TooLargeError("the graph Laplacian's " + std::to_string(size + 2 * graph.edges.size()) +
                                " entries outgrow 32-bit indices",
                            {});
    const std::vector<double> weight = edge_weights(graph, weighting);
    std::vector<double> total(size, 0.0);
    std::vector<int> start(size + 1, 0);  // column starts: a point's edges, and its diagonal
    for (std::size_t k = 0; k < graph.edges.size(); ++k)
        for (int end : graph.edges[k])
        {
            total[end] += weight[k];
            ++start[end + 1];
        }
    for (std::size_t i = 0; i < size; ++i)
        start[i + 1] += start[i] + (total[i] > 0.0);

    // Column c's rows ascend: the points i < c whose edges (i, c) come first in the sorted edge
    // list, then c, then the points j > c of its own edges (c, j).
    Eigen::SparseMatrix<double> L;
    detail::resize_advised(L, graph.points.rows(), graph.points.rows(), start[size]);
    std::copy(start.begin(), start.end(), L.outerIndexPtr());
    std::vector<int> next(start.begin(), start.end() - 1);
    int* row = L.innerIndexPtr();
    double* value = L.valuePtr();
    std::size_t k = 0;
    for (std::size_t c = 0; c < size; ++c)
    {
        if (total[c] > 0.0)
        {
            row[next[c]] = static_cast<int>(c);
            value[next[c]++] = 1.0;
        }
        for (; k < graph.edges.size() && graph.edges[k][0] == static_cast<int>(c); ++k)
        {
            const int i = graph.edges[k][0], j = graph.edges[k][1];
            row[next[j]] = i;
            value[next[j]++] = -weight[k] / total[i];
            row[next[i]] = j;
            value[next[i]++] = -weight[k] / total[j];
        }
    }
    return L;
}

Eigen::SparseMatrix<double> graph_edge_differences(const VolumetricGraph& graph, GraphWeighting weighting)
{
    check_edges(graph);
    std::vector<double> weight = edge_weights(graph, weighting);
    double mean = 0.0;
    for (double w : weight)
        mean += w;
    if (!weight.empty())
        mean /= static_cast<double>(weight.size());
    // Rows in ascending order: each insertion appends to its column.
    const Eigen::Index size = graph.points.rows();
    const auto count = static_cast<Eigen::Index>(graph.edges.size());
    Eigen::SparseMatrix<double> D(count, size);
    Eigen::VectorXi per_column = Eigen::VectorXi::Zero(size);
    for (const auto& e : graph.edges)
    {
        ++per_column(e[0]);
        ++per_column(e[1]);
    }
    D.reserve(per_column);
    for (Eigen::Index k = 0; k < count; ++k)
    {
        const double root = std::sqrt(weight[static_cast<std::size_t>(k)] / mean);
        D.insert(k, graph.edges[static_cast<std::size_t>(k)][0]) = root;
        D.insert(k, graph.edges[static_cast<std::size_t>(k)][1]) = -root;
    }
    D.makeCompressed();
    return D;
}

}  // namespace lapdeform
