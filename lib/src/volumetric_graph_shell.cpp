// The shells of the volumetric graph: the simplified copy of the surface they are built on, their
// target offsets and the offsetting that keeps them free of intersections
// (lapdeform/volumetric_graph.h describes the construction).

#include "detail/graph_shell.h"
#include "detail/quadric_collapse.h"

#include <lapdeform/errors.h>


#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace lapdeform::detail {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

}  // namespace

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

VertexFaces::VertexFaces(int n, const std::vector<Triangle>& triangles) : start(n + 1, 0)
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

SimplifiedSurface simplified_surface(const Mesh& mesh, int vertices)
{
    CollapseLimits limits;
    const double ratio = static_cast<double>(mesh.n_vertices()) / std::max(vertices, 1);
    limits.max_edge_length = 2.0 * mean_edge_length(mesh) * std::sqrt(ratio);
    const Collapsed collapsed = quadric_collapse(positions(mesh), triangles_of(mesh), std::max(vertices, 0), limits);

    SimplifiedSurface simplified;
    simplified.original = collapsed.kept;
    for (int v : collapsed.kept)
        simplified.mesh.add_vertex(mesh.point(Mesh::VertexHandle(v)));
    for (const Triangle& t : collapsed.triangles)
        simplified.mesh.add_face(Mesh::VertexHandle(t[0]), Mesh::VertexHandle(t[1]), Mesh::VertexHandle(t[2]));
    return simplified;
}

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

// Offsets the surface along `direction` (−1 inward, +1 outward) times the outward normal, as
// the file comment of the header describes.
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
                                   const std::vector<int>& surface_vertex, const Positions& normals,
                                   const std::vector<Part>& parts, int direction, double fraction, double cap,
                                   double slope, bool check_side)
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
            if (check_side)
            {
                // The first crossing of the surface along the whole ray tells on which side the
                // ray starts: inside when it leaves through the outward side of the triangle.
                const auto first = surface.cast_ray(pv, d, infinity, surface_vertex[v]);
                bool inside = false;
                if (first)
                {
                    const auto c = surface.corners(first->triangle);
                    inside = part.orientation * (c[1] - c[0]).cross(c[2] - c[0]).dot(d) > 0.0;
                    thickness = std::min(thickness, first->t);
                }
                if (inside != (direction < 0))
                    continue;
            }
            else
            {
                const auto hit = surface.cast_ray(pv, d, std::min(limit / fraction, thickness), surface_vertex[v]);
                if (hit)
                    thickness = std::min(thickness, hit->t);
            }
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

}  // namespace lapdeform::detail
