#pragma once
// The shells of the volumetric graph (volumetric_graph_shell.cpp): the simplified copy of the
// surface they are built on, their target offsets and the offsetting itself. Internal to
// volumetric_graph.cpp; the construction is described in lapdeform/volumetric_graph.h.

#include <lapdeform/bvh.h>
#include <lapdeform/types.h>
#include <lapdeform/volumetric_graph.h>

#include <array>
#include <vector>

namespace lapdeform::detail {

// A connected part of a mesh: its faces and vertices, its orientation (+1 outward, −1 when
// its signed volume is negative) and the diagonal of its bounding box.
struct Part
{
    std::vector<int> vertices;
    std::vector<int> faces;
    int orientation = 1;
    double diagonal = 0.0;
};

// The faces around each vertex, as compressed rows.
struct VertexFaces
{
    std::vector<int> start;  // n + 1
    std::vector<int> faces;
    VertexFaces(int n, const std::vector<Triangle>& triangles);
};

// One offset shell: where its vertices are and how far each got.
struct Shell
{
    Positions points;
    std::vector<double> target;
    std::vector<double> reached;
    int undone = 0;
};

// A simplified copy of a closed mesh: `mesh` has a subset of the original's vertices, at their
// positions, in their original order; `original[k]` is the original index of its vertex k.
struct SimplifiedSurface
{
    Mesh mesh;
    std::vector<int> original;
};

// `mesh` simplified by halfedge collapses in the order of their quadric error (Garland & Heckbert
// 1997; quadric_collapse.h) until it has at most `vertices` vertices or no collapse is allowed.
// Refused: collapses that would flip a face, leave the worst aspect ratio of the faces around
// worse than before and above 5, or collapse an edge longer than 2·√(n / vertices) mean edge
// lengths (without the last two, the quadric empties flat parts first, into a few long
// triangles). A halfedge collapse keeps the position of the vertex it keeps, so the copy's
// vertices lie on the surface; collapses keep the topology, so every connected part stays one
// closed part.
SimplifiedSurface simplified_surface(const Mesh& mesh, int vertices);

// Angle-weighted vertex normals (Thürmer & Wüthrich 1998), turned outward by each vertex's
// part orientation (`orientation`: one per vertex). `normals` becomes #V × 3, unit rows (zero
// where a vertex has only degenerate faces).
void vertex_normals(const Positions& x, const std::vector<Triangle>& triangles, const std::vector<int>& orientation,
                    Positions& normals);

// The pairs of mesh triangles that already intersect (sorted, each as {f, g} with f < g).
std::vector<std::array<int, 2>> surface_defects(const TriangleBvh& surface);

// Offsets the mesh (positions `p`, `triangles`, their hierarchy `surface`) along `direction`
// (−1 inward, +1 outward) times the outward normal towards `target` (one offset per vertex),
// undoing the steps that make the shell intersect itself or the mesh. `defects`: the mesh's own
// intersecting triangle pairs, which the shell keeps rather than counts (at the start the shell
// is the mesh, so they are not the steps' doing).
Shell offset_shell(const Positions& p, const std::vector<Triangle>& triangles, const TriangleBvh& surface,
                   const std::vector<int>& orientation, const VertexFaces& around, std::vector<double> target,
                   int direction, const std::vector<std::array<int, 2>>& defects,
                   const VolumetricGraphOptions& options);

// The target offsets of the vertices of `mesh` (positions `p`, unit outward `normals`, its
// `parts`) along `direction`: `fraction` of the local thickness, capped by `cap` × the part's
// diagonal, growing by at most `slope` per unit of distance along the edges. The thickness is
// measured by rays against `surface`, in which vertex v of `mesh` is vertex `surface_vertex[v]`
// (a ray skips that vertex's triangles). With `check_side` (for a simplified copy, whose normals
// can leave the surface where it folds), a vertex whose ray starts on the wrong side of
// `surface` (outside it for an inward offset, inside for an outward one) gets no offset.
std::vector<double> target_offsets(const Mesh& mesh, const Positions& p, const TriangleBvh& surface,
                                   const std::vector<int>& surface_vertex, const Positions& normals,
                                   const std::vector<Part>& parts, int direction, double fraction, double cap,
                                   double slope, bool check_side);

// The offsets a shell reached, relative to its targets.
OffsetReached reached_of(const Shell& shell);

}  // namespace lapdeform::detail
