#include <lapdeform/volumetric_graph.h>

#include "detail/disjoint_sets.h"
#include "detail/signed_volume.h"

#include <lapdeform/bvh.h>
#include <lapdeform/errors.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>

namespace lapdeform {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// A connected part of the mesh: its faces and vertices, its orientation (+1 outward, −1 when
// its signed volume is negative) and the diagonal of its bounding box.
struct Part
{
    std::vector<int> vertices;
    std::vector<int> faces;
    int orientation = 1;
    double diagonal = 0.0;
};

void check_options(const VolumetricGraphOptions& o)
{
    auto positive = [](double value, const char* name) {
        if (!(value > 0.0) || !std::isfinite(value))
            throw InvalidInput(std::string("volumetric_graph: option ") + name + " must be positive and finite, not " +
                               std::to_string(value));
    };
    auto non_negative = [](double value, const char* name) {
        if (!(value >= 0.0) || !std::isfinite(value))
            throw InvalidInput(std::string("volumetric_graph: option ") + name +
                               " must be non-negative and finite, not " + std::to_string(value));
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
    if (o.offset_steps < 1 || o.offset_steps > 1000)
        throw InvalidInput("volumetric_graph: option offset_steps must be in [1, 1000], not " +
                           std::to_string(o.offset_steps));
    if (o.step_refinements < 0 || o.step_refinements > 10)
        throw InvalidInput("volumetric_graph: option step_refinements must be in [0, 10], not " +
                           std::to_string(o.step_refinements));
}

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
        throw InvalidInput("volumetric_graph: the mesh is empty");
    if (!p.allFinite())
        throw InvalidInput("volumetric_graph: the mesh has a non-finite coordinate");
    int boundary = 0, boundary_vertex = -1;
    for (const auto h : mesh.halfedges())
        if (mesh.is_boundary(h) && boundary++ == 0)
            boundary_vertex = mesh.to_vertex_handle(h).idx();
    if (boundary > 0)
        throw InvalidInput("volumetric_graph: the mesh is open (" + std::to_string(boundary) +
                           " boundary edges, one at vertex " + std::to_string(boundary_vertex) +
                           "): the graph needs a closed surface");
    for (const auto v : mesh.vertices())
        if (mesh.is_isolated(v))
            throw InvalidInput("volumetric_graph: vertex " + std::to_string(v.idx()) + " is on no face");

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
            throw InvalidInput("volumetric_graph: the component of vertex " + std::to_string(part.vertices.front()) +
                               " encloses no volume");
        part.orientation = volume > 0.0 ? 1 : -1;
    }
    return parts;
}

// Angle-weighted vertex normals (Thürmer & Wüthrich 1998), turned outward by each vertex's part
// orientation. Unlike area weights they do not depend on how the surface is triangulated, and
// at a crease they point between its sides, so stepping along −n moves a crease vertex inward
// with respect to all of its triangles more often.
void vertex_normals(const Positions& x, const std::vector<Triangle>& triangles, const std::vector<int>& orientation,
                    Positions& normals)
{
    normals.setZero(x.rows(), 3);
    for (const Triangle& t : triangles)
    {
        const std::array<Vec3, 3> c{x.row(t[0]).transpose(), x.row(t[1]).transpose(), x.row(t[2]).transpose()};
        const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
        const double area2 = n.norm();
        if (area2 == 0.0)
            continue;
        for (int k = 0; k < 3; ++k)
        {
            const Vec3 u = c[(k + 1) % 3] - c[k], w = c[(k + 2) % 3] - c[k];
            const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
            normals.row(t[k]) += (angle / area2) * n.transpose();
        }
    }
    for (Eigen::Index v = 0; v < normals.rows(); ++v)
    {
        const double length = normals.row(v).norm();
        if (length > 0.0)
            normals.row(v) *= orientation[v] / length;
    }
}

// The faces around each vertex, as compressed rows.
struct VertexFaces
{
    std::vector<int> start;  // n + 1
    std::vector<int> faces;
    VertexFaces(int n, const std::vector<Triangle>& triangles) : start(n + 1, 0)
    {
        for (const Triangle& t : triangles)
            for (int v : t)
                ++start[v + 1];
        for (int v = 0; v < n; ++v)
            start[v + 1] += start[v];
        faces.resize(start[n]);
        std::vector<int> fill(start.begin(), start.end() - 1);
        for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
            for (int v : triangles[f])
                faces[fill[v]++] = f;
    }
};

// One offset shell: where its vertices are and how far each got.
struct Shell
{
    Positions points;
    std::vector<double> target;
    std::vector<double> reached;
    int undone = 0;
};

// Offsets the surface along `direction` (−1 inward, +1 outward) times the outward normal, as
// the file comment of the header describes.
// The pairs of mesh triangles that already intersect (sorted, each as {f, g} with f < g).
std::vector<std::array<int, 2>> surface_defects(const TriangleBvh& surface)
{
    std::vector<std::array<int, 2>> pairs, defects;
    surface.overlapping_pairs(surface, {}, pairs);
    const auto& triangles = surface.triangles();
    for (const auto& [f, g] : pairs)
        if (triangles_intersect_apart_from_shared(triangles[f], surface.corners(f), triangles[g], surface.corners(g)))
            defects.push_back({f, g});
    std::sort(defects.begin(), defects.end());
    return defects;
}

// `defects`: the mesh's own intersecting triangle pairs, which the shell keeps rather than
// counts (at the start the shell is the mesh, so they are not the steps' doing).
Shell offset_shell(const Positions& p, const std::vector<Triangle>& triangles, const TriangleBvh& surface,
                   const std::vector<int>& orientation, const VertexFaces& around, std::vector<double> target,
                   int direction, const std::vector<std::array<int, 2>>& defects,
                   const VolumetricGraphOptions& options)
{
    const int n = static_cast<int>(p.rows());
    const int faces = static_cast<int>(triangles.size());
    Shell shell;
    shell.points = p;
    shell.target = std::move(target);
    shell.reached.assign(n, 0.0);

    std::vector<Vec3> surface_normal(faces);
    for (int f = 0; f < faces; ++f)
    {
        const auto c = surface.corners(f);
        surface_normal[f] = (c[1] - c[0]).cross(c[2] - c[0]);
    }
    std::vector<double> step(n);
    std::vector<int> halvings(n, 0);
    std::vector<char> active(n), moving(n, 0);
    for (int v = 0; v < n; ++v)
    {
        step[v] = shell.target[v] / options.offset_steps;
        active[v] = shell.target[v] > 0.0;
    }

    TriangleBvh bvh(shell.points, triangles);
    Positions normals;
    std::vector<int> moved, restored;
    std::vector<Vec3> before(n);
    std::vector<double> delta(n, 0.0);
    std::vector<char> wanted(faces), bad(faces);
    std::vector<std::array<int, 2>> pairs;
    // Each round moves every active vertex by its step; a vertex needs at most
    // offset_steps · 2^halvings rounds.
    const int max_rounds = (options.offset_steps << options.step_refinements) + options.step_refinements + 1;

    auto is_defect = [&](int f, int g) {
        return !defects.empty() && std::binary_search(defects.begin(), defects.end(),
                                                      std::array<int, 2>{std::min(f, g), std::max(f, g)});
    };
    auto is_moving = [&](int f) {
        const Triangle& t = triangles[f];
        return moving[t[0]] || moving[t[1]] || moving[t[2]];
    };
    // A shell vertex still on the surface is the surface vertex itself for the shared-vertex rules.
    auto surface_id = [&](int v) { return shell.reached[v] > 0.0 || moving[v] ? n + v : v; };
    // Flags in `bad` the wanted triangles that turned over against their surface twin, and the
    // moving triangles of every intersecting pair; returns whether there is any.
    auto find_bad = [&]() {
        std::fill(bad.begin(), bad.end(), 0);
        bool any = false;
        for (int f = 0; f < faces; ++f)
            if (wanted[f] && surface_normal[f] != Vec3::Zero())
            {
                const auto c = bvh.corners(f);
                if ((c[1] - c[0]).cross(c[2] - c[0]).dot(surface_normal[f]) <= 0.0)
                    bad[f] = any = true;
            }
        bvh.overlapping_pairs(bvh, wanted, pairs);
        for (const auto& [f, g] : pairs)
            if ((!bad[f] || !bad[g]) &&
                triangles_intersect_apart_from_shared(triangles[f], bvh.corners(f), triangles[g], bvh.corners(g)) &&
                !is_defect(f, g))
            {
                bad[f] = is_moving(f);
                bad[g] = is_moving(g);
                any = true;
            }
        bvh.overlapping_pairs(surface, wanted, pairs);
        for (const auto& [f, g] : pairs)
        {
            if (bad[f])
                continue;
            const Triangle& t = triangles[f];
            const Triangle ids{surface_id(t[0]), surface_id(t[1]), surface_id(t[2])};
            if (triangles_intersect_apart_from_shared(ids, bvh.corners(f), triangles[g], surface.corners(g)) &&
                !is_defect(f, g))
                bad[f] = any = true;
        }
        return any;
    };

    for (int round = 0; round < max_rounds; ++round)
    {
        vertex_normals(shell.points, triangles, orientation, normals);
        moved.clear();
        for (int v = 0; v < n; ++v)
        {
            if (!active[v] || normals.row(v).squaredNorm() == 0.0)
                continue;
            delta[v] = std::min(step[v], shell.target[v] - shell.reached[v]);
            before[v] = shell.points.row(v).transpose();
            shell.points.row(v) += direction * delta[v] * normals.row(v);
            moving[v] = 1;
            moved.push_back(v);
        }
        if (moved.empty())
            break;
        std::fill(wanted.begin(), wanted.end(), 0);
        for (int v : moved)
            for (int k = around.start[v]; k < around.start[v + 1]; ++k)
                wanted[around.faces[k]] = 1;
        // Undo the moves of offending triangles until none offends; the state before the
        // round had none, so this ends. After an undo only the restored triangles and those
        // their boxes overlap can have changed their verdict.
        for (;;)
        {
            bvh.refit(shell.points);
            if (!find_bad())
                break;
            restored.clear();
            for (int f = 0; f < faces; ++f)
                if (bad[f])
                    for (int v : triangles[f])
                        if (moving[v])
                        {
                            moving[v] = 0;
                            shell.points.row(v) = before[v].transpose();
                            ++shell.undone;
                            step[v] *= 0.5;
                            if (++halvings[v] > options.step_refinements)
                                active[v] = 0;
                            restored.push_back(v);
                        }
            bvh.refit(shell.points);
            std::fill(wanted.begin(), wanted.end(), 0);
            std::vector<char> changed(faces, 0);
            for (int v : restored)
                for (int k = around.start[v]; k < around.start[v + 1]; ++k)
                    changed[around.faces[k]] = 1;
            // The triangles a restored one overlaps, and the restored ones, if they still move.
            bvh.overlapping_pairs(bvh, changed, pairs);
            for (const auto& [f, g] : pairs)
            {
                wanted[f] = wanted[f] || is_moving(f);
                wanted[g] = wanted[g] || is_moving(g);
            }
            bool any = false;
            for (int f = 0; f < faces; ++f)
            {
                wanted[f] = wanted[f] || (changed[f] && is_moving(f));
                any = any || wanted[f];
            }
            if (!any)
                break;
        }
        for (int v : moved)
            if (moving[v])
            {
                moving[v] = 0;
                shell.reached[v] += delta[v];
                if (shell.reached[v] >= shell.target[v])
                    active[v] = 0;
            }
    }
    return shell;
}

// Target offsets: `fraction` of the local thickness — the distance to the surface along the
// offset direction, or the diameter of the ball tangent at the vertex that holds its 1-ring (the
// curvature bound: offsetting a convex bump inward by more than its radius turns it inside
// out), whichever is smaller — capped by `cap` × the part's diagonal, then bounded to
// grow by at most `slope` per unit of distance along the edges (by Dijkstra from every vertex):
// a ray along a thin tip's axis sees its length, not its width, and would offset the tip
// through itself; its neighbours' rays see the width.
std::vector<double> target_offsets(const Mesh& mesh, const Positions& p, const TriangleBvh& surface,
                                   const Positions& normals, const std::vector<Part>& parts, int direction,
                                   double fraction, double cap, double slope)
{
    std::vector<double> target(p.rows(), 0.0);
    for (const Part& part : parts)
        for (int v : part.vertices)
        {
            const Vec3 d = direction * normals.row(v).transpose();
            if (d.squaredNorm() == 0.0)
                continue;
            const double limit = cap * part.diagonal;
            // The ball tangent at v that holds the 1-ring on its side has radius
            // min |e|² / (2 e·d) over the edges e = p_v − p_w that lean away from d.
            const Vec3 pv = p.row(v).transpose();
            double thickness = infinity;
            for (const auto w : mesh.vv_range(Mesh::VertexHandle(v)))
            {
                const Vec3 e = pv - p.row(w.idx()).transpose();
                const double lean = e.dot(d);
                if (lean > 0.0)
                    thickness = std::min(thickness, e.squaredNorm() / lean);
            }
            const auto hit = surface.cast_ray(pv, d, std::min(limit / fraction, thickness), v);
            if (hit)
                thickness = std::min(thickness, hit->t);
            target[v] = std::min(fraction * thickness, limit);
        }
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (int v = 0; v < static_cast<int>(target.size()); ++v)
        queue.emplace(target[v], v);
    while (!queue.empty())
    {
        const auto [t, v] = queue.top();
        queue.pop();
        if (t > target[v])
            continue;
        for (const auto w : mesh.vv_range(Mesh::VertexHandle(v)))
        {
            const double bound = t + slope * (p.row(v) - p.row(w.idx())).norm();
            if (bound < target[w.idx()])
            {
                target[w.idx()] = bound;
                queue.emplace(bound, w.idx());
            }
        }
    }
    return target;
}

OffsetReached reached_of(const Shell& shell)
{
    OffsetReached r;
    r.min = infinity;
    int count = 0;
    for (std::size_t v = 0; v < shell.target.size(); ++v)
    {
        r.target_mean += shell.target[v];
        if (shell.target[v] <= 0.0)
            continue;
        const double ratio = shell.reached[v] / shell.target[v];
        r.min = std::min(r.min, ratio);
        r.max = std::max(r.max, ratio);
        r.mean += ratio;
        ++count;
    }
    r.target_mean /= static_cast<double>(shell.target.size());
    if (count == 0)
        r.min = 0.0;
    else
        r.mean /= count;
    return r;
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

Lattice build_lattice(const Part& part, const Positions& inner, const std::vector<Triangle>& triangles,
                      const Positions& surface_points, double h, const VolumetricGraphOptions& options)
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
    Positions part_inner(part.vertices.size(), 3), part_surface(part.vertices.size(), 3);
    for (std::size_t k = 0; k < part.vertices.size(); ++k)
    {
        part_inner.row(k) = inner.row(part.vertices[k]);
        part_surface.row(k) = surface_points.row(part.vertices[k]);
    }
    const PointTree inner_tree(std::move(part_inner));
    const PointTree surface_tree(std::move(part_surface));
    std::vector<int> near;
    int previous = -1;
    for (int a = 0; a < static_cast<int>(lattice.nodes.size()); ++a)
    {
        // Nodes come line by line, so the previous node's anchor is a close first guess.
        previous = surface_tree.nearest(lattice.nodes[a], previous);
        lattice.anchor.push_back(part.vertices[previous]);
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

double mean_edge_length(const Mesh& mesh, const Positions& x)
{
    double sum = 0.0;
    for (const auto e : mesh.edges())
    {
        const auto h = mesh.halfedge_handle(e, 0);
        sum += (x.row(mesh.to_vertex_handle(h).idx()) - x.row(mesh.from_vertex_handle(h).idx())).norm();
    }
    return sum / static_cast<double>(mesh.n_edges());
}

}  // namespace

VolumetricGraph volumetric_graph(const Mesh& mesh, const VolumetricGraphOptions& options)
{
    const auto start = std::chrono::steady_clock::now();
    check_options(options);
    const Positions p = positions(mesh);
    const std::vector<Triangle> triangles = triangles_of(mesh);
    const std::vector<Part> parts = closed_parts(mesh, p, triangles);
    const int n = static_cast<int>(p.rows());

    std::vector<int> orientation(n);
    for (const Part& part : parts)
        for (int v : part.vertices)
            orientation[v] = part.orientation;
    const TriangleBvh surface(p, triangles);
    const VertexFaces around(n, triangles);
    const std::vector<std::array<int, 2>> defects = surface_defects(surface);
    Positions normals;
    vertex_normals(p, triangles, orientation, normals);

    const Shell inner =
        offset_shell(p, triangles, surface, orientation, around,
                     target_offsets(mesh, p, surface, normals, parts, -1, options.inner_thickness_fraction,
                                    options.inner_max_offset, options.offset_slope),
                     -1, defects, options);
    const bool has_outer = options.outer_max_offset > 0.0;
    Shell outer;
    if (has_outer)
        outer = offset_shell(p, triangles, surface, orientation, around,
                             target_offsets(mesh, p, surface, normals, parts, +1,
                                            options.outer_thickness_fraction, options.outer_max_offset,
                                            options.offset_slope),
                             +1, defects, options);

    // Lattice spacing: the inner shell's mean edge length, grown to keep within the node budget
    // (a BCC lattice of spacing h has 2/h³ nodes per unit volume).
    double h = options.lattice_spacing * mean_edge_length(mesh, inner.points);
    if (options.lattice_budget > 0.0)
    {
        double volume = 0.0;
        for (const Part& part : parts)
            volume += std::abs(signed_volume_of(inner.points, triangles, part.faces));
        h = std::max(h, std::cbrt(2.0 * volume / (options.lattice_budget * n)));
    }
    std::vector<Lattice> lattices;
    lattices.reserve(parts.size());
    for (const Part& part : parts)
        lattices.push_back(build_lattice(part, inner.points, triangles, p, h, options));

    // Assemble: surface, inner twins, outer twins, lattice nodes part by part.
    VolumetricGraph graph;
    const int shells = has_outer ? 3 : 2;
    int lattice_total = 0;
    for (const Lattice& l : lattices)
        lattice_total += static_cast<int>(l.nodes.size());
    const int total = shells * n + lattice_total;
    graph.points.resize(total, 3);
    graph.kinds.resize(total);
    graph.anchor.resize(total);
    graph.points.topRows(n) = p;
    graph.points.middleRows(n, n) = inner.points;
    if (has_outer)
        graph.points.middleRows(2 * n, n) = outer.points;
    for (int v = 0; v < n; ++v)
        for (int s = 0; s < shells; ++s)
        {
            graph.kinds[s * n + v] = s == 0 ? GraphPointKind::Surface
                                     : s == 1 ? GraphPointKind::InnerShell
                                              : GraphPointKind::OuterShell;
            graph.anchor[s * n + v] = v;
        }
    auto& edges = graph.edges;
    for (const auto e : mesh.edges())
    {
        const auto he = mesh.halfedge_handle(e, 0);
        const int a = mesh.from_vertex_handle(he).idx(), b = mesh.to_vertex_handle(he).idx();
        for (int s = 0; s < shells; ++s)
            edges.push_back({s * n + std::min(a, b), s * n + std::max(a, b)});
    }
    for (int v = 0; v < n; ++v)
        for (int s = 1; s < shells; ++s)
            edges.push_back({v, s * n + v});
    int base = shells * n;
    for (const Lattice& l : lattices)
    {
        for (std::size_t a = 0; a < l.nodes.size(); ++a)
        {
            graph.points.row(base + a) = l.nodes[a].transpose();
            graph.kinds[base + a] = GraphPointKind::Lattice;
            graph.anchor[base + a] = l.anchor[a];
        }
        for (const auto& e : l.edges)
            edges.push_back({base + e[0], base + e[1]});
        for (const auto& e : l.to_shell)
            edges.push_back({n + e[1], base + e[0]});
        base += static_cast<int>(l.nodes.size());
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
    s.inner_points = n;
    s.outer_points = has_outer ? n : 0;
    s.lattice_points = lattice_total;
    s.edges = static_cast<int>(edges.size());
    s.inner = reached_of(inner);
    if (has_outer)
        s.outer = reached_of(outer);
    s.lattice_spacing = h;
    s.undone_steps = inner.undone + outer.undone;
    s.surface_intersections = static_cast<int>(defects.size());
    s.components = components;
    s.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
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

}  // namespace

Eigen::SparseMatrix<double> graph_laplacian(const VolumetricGraph& graph, GraphWeighting weighting)
{
    const Eigen::Index size = graph.points.rows();
    const std::vector<double> weight = edge_weights(graph, weighting);
    std::vector<double> total(size, 0.0);
    for (std::size_t k = 0; k < graph.edges.size(); ++k)
    {
        total[graph.edges[k][0]] += weight[k];
        total[graph.edges[k][1]] += weight[k];
    }
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(size + 2 * graph.edges.size());
    for (Eigen::Index i = 0; i < size; ++i)
        if (total[i] > 0.0)
            entries.emplace_back(i, i, 1.0);
    for (std::size_t k = 0; k < graph.edges.size(); ++k)
    {
        const int i = graph.edges[k][0], j = graph.edges[k][1];
        entries.emplace_back(i, j, -weight[k] / total[i]);
        entries.emplace_back(j, i, -weight[k] / total[j]);
    }
    Eigen::SparseMatrix<double> L(size, size);
    L.setFromTriplets(entries.begin(), entries.end());
    return L;
}

Eigen::SparseMatrix<double> graph_edge_differences(const VolumetricGraph& graph, GraphWeighting weighting)
{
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
