#pragma once
// Simplification of a triangle mesh by halfedge collapses in the order of their quadric error
// (Garland & Heckbert 1997), on flat arrays. The library keeps its own rather than OpenMesh's
// Decimater because the Decimater re-evaluates every outgoing halfedge of every vertex around a
// collapse with every module, which on a large surface costs more than the rest of the graph;
// here the error alone orders the candidates, and a collapse is checked when it comes first
// (docs/vgl.md has the measurement). Internal to the volumetric graph.

#include <lapdeform/predicates.h>
#include <lapdeform/types.h>

#include <vector>

namespace lapdeform::detail {

// What a collapse may not do.
struct CollapseLimits
{
    // Edges longer than this are never collapsed (model units; infinity: no limit).
    double max_edge_length = 0.0;
    // A collapse may not leave the worst aspect ratio (longest edge over its height) of the
    // faces around above this, unless it improves on the worst one before.
    double max_aspect_ratio = 5.0;
};

// The simplified mesh: `kept[k]` is the input index of its vertex k (increasing), and
// `triangles` index the kept vertices by k, each with the winding of the input triangle it
// came from.
struct Collapsed
{
    std::vector<int> kept;
    std::vector<Triangle> triangles;
};

// `triangles` over the points `p` (#V × 3) simplified by halfedge collapses u → w, u removed
// and w kept at its position, cheapest first by the quadric error of w's position under the
// summed area-weighted plane quadrics of u and w, until at most `vertices` remain or no collapse
// is allowed. Allowed collapses keep the topology (the link condition; no vertex left with
// fewer than three neighbours), remove no boundary vertex, turn no remaining face by 90° or
// more nor make it degenerate, and respect `limits`. Ties go to the lower vertex index.
// \pre `triangles` form an oriented 2-manifold (with or without boundary) over the rows of `p`.
Collapsed quadric_collapse(const Positions& p, const std::vector<Triangle>& triangles, int vertices,
                           const CollapseLimits& limits);

}  // namespace lapdeform::detail
