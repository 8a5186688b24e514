#pragma once
/// \file volumetric_graph.h
/// The volumetric graph of Zhou et al., "Large Mesh Deformation Using the Volumetric Graph
/// Laplacian" (SIGGRAPH 2005): points inside (and just outside) a closed surface, joined by
/// edges, whose graph Laplacian term resists the volume loss and local folds of surface-only
/// Laplacian editing.
///
/// Construction (the paper's outline; the constants are lapdeform's, see `VolumetricGraphOptions`
/// and docs/method.md#graph-construction):
/// 0. **Shell base** S: the surface M itself, or, where k = min(f·n, `max_shell_vertices`) is
///    below n (f = `shell_fraction`), a copy of M simplified to about k vertices by halfedge
///    collapses in the order of their quadric error (Garland & Heckbert 1997; collapses that would flip a face, make a sliver or collapse an
///    edge longer than 2·√(n/k) mean edge lengths are refused, so that flat parts do not turn into
///    a few long triangles). A halfedge collapse keeps the vertex it keeps where it is, so S's
///    vertices are some of M's vertices, at their positions; the graph's size (about
///    n + 4k points) follows k.
/// 1. **Inner shell** M_in: S's connectivity, each vertex moved inward along the (recomputed,
///    angle-weighted) vertex normal in `offset_steps` steps towards its target offset — a
///    fraction of the local thickness (the distance to M along an inward ray, or the diameter of
///    the ball tangent at the vertex that holds its one-ring, whichever is smaller), capped by a
///    fraction of the component's bounding-box diagonal and limited to grow by `offset_slope`
///    per unit of distance along the edges. After every step the moved triangles are tested,
///    with exact shared-vertex rules, against M_in itself and against S (a BVH of each); the
///    vertices of an offending triangle go back, halve their step and, after `step_refinements`
///    halvings, stop. So M_in never intersects itself or S, and its vertices stay inside M (a
///    vertex moves at most that fraction of its way to M along its ray) — but where S
///    intersects itself already (`GraphStatistics::surface_intersections` counts the pairs),
///    M_in keeps the same pairs intersecting rather than freezing there: at the start M_in is S.
/// 2. **Lattice**: a body-centred cubic lattice (grid points and cell centres) of spacing about
///    the shell's mean edge length (bounded by a node budget per shell vertex), its nodes kept
///    when strictly inside M_in (exact winding numbers along the grid lines) and at least a
///    clearance away from it; BCC neighbours (6 axis, 8 diagonal) are joined unless the edge
///    crosses M_in.
/// 3. **Edges**: M's edges, M_in's edges, each shell vertex to the surface vertex it was offset
///    from (its twin) and, on a simplified shell, each surface vertex to the shell vertex nearest
///    to it at rest (of its component), each lattice node near M_in to the M_in vertices within a
///    radius (by segments that do not cross M_in); a lattice part left apart is joined by its node
///    nearest to M_in, so the graph of each mesh component is connected.
/// 4. **Outer shell** M_out: the same offset outward (thinner), tied to M by the same edges.
/// 5. **Anchor**: a shell point takes the transform of the surface vertex it was offset from
///    (the surface vertex at its rest position before the offset, so its nearest one); a lattice
///    node the transform of its nearest surface vertex (of its component).
///
/// Point order: rows [0, n) are the mesh's vertices in order, then the k inner-shell vertices
/// in S's vertex order (k = n without simplification, and row n + i is then the twin of vertex
/// i), then, with an outer shell, the k outer-shell vertices in the same order, then the lattice
/// nodes, component by component. `anchor` of a shell row is the surface vertex it was offset
/// from.

#include <lapdeform/progress.h>
#include <lapdeform/types.h>

#include <Eigen/SparseCore>

#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace lapdeform {

/// What a graph point is.
enum class GraphPointKind : std::uint8_t
{
    Surface,     ///< a vertex of the mesh
    InnerShell,  ///< a vertex of the inward offset M_in
    Lattice,     ///< a BCC lattice node inside M_in
    OuterShell,  ///< a vertex of the outward offset M_out
};

/// The edge weights of the graph Laplacian (names "inverse-length", "uniform").
enum class GraphWeighting
{
    InverseLength,  ///< w_ij = 1/|p_i − p_j|, so near points count more (default)
    Uniform,        ///< w_ij = 1
};

/// Options of `volumetric_graph`. Lengths are relative, so the defaults fit any mesh scale.
struct VolumetricGraphOptions
{
    double inner_thickness_fraction = 0.25;  ///< inner target offset at a vertex: this fraction of
                                             ///< the local thickness (distance to the surface along
                                             ///< the inward normal); default 0.25, so opposite
                                             ///< shells stay half the thickness apart
    double inner_max_offset = 0.03;          ///< …capped at this fraction of the component's
                                             ///< bounding-box diagonal; default 0.03
    double outer_thickness_fraction = 0.25;  ///< outer target offset: this fraction of the free
                                             ///< space along the outward normal; default 0.25
    double outer_max_offset = 0.01;          ///< …capped at this fraction of the bounding-box
                                             ///< diagonal; default 0.01 (a thin shell); 0: no
                                             ///< outer shell
    double offset_slope = 0.5;               ///< target offsets grow by at most this much per unit
                                             ///< of distance along the edges (a Lipschitz bound: a
                                             ///< ray along a thin tip sees its length, its
                                             ///< neighbours see its width); default 0.5
    int offset_steps = 4;                    ///< steps from 0 to the target offset; default 4 (with
                                             ///< the halvings, down to 1/16 of it where needed)
    int step_refinements = 2;                ///< times a vertex's step is halved after an undone
                                             ///< step before the vertex stops; default 2
    double lattice_spacing = 1.0;            ///< BCC spacing (cube side) relative to the inner
                                             ///< shell's mean edge length; default 1
    double lattice_budget = 1.0;             ///< the spacing grows so that about at most this many
                                             ///< lattice nodes per shell vertex fill the inner
                                             ///< volume; default 1 (so the graph has about
                                             ///< n + 4k points, k shell vertices); 0: no limit
    double lattice_clearance = 0.25;         ///< nodes closer than this × spacing to M_in are
                                             ///< dropped; default 0.25
    double shell_connection_radius = 1.0;    ///< a node within this × spacing of M_in is joined to
                                             ///< the M_in vertices within that radius; default 1
    double shell_fraction = 1.0;             ///< the shells' vertices over the surface's: the
                                             ///< shells offset a copy of the surface simplified
                                             ///< to this fraction of its vertices; in (0, 1].
                                             ///< Default 1, the surface itself (up to
                                             ///< `max_shell_vertices`)
    int max_shell_vertices = 15000;          ///< at most this many shell vertices: a surface with
                                             ///< more is simplified to this many (the shells have
                                             ///< min(f·n, this) vertices); 0: no limit. Default
                                             ///< 15000: every mesh up to 15000 vertices keeps the
                                             ///< unsimplified graph (docs/vgl.md: a simplified
                                             ///< shell changes the volume small meshes keep by
                                             ///< more than a percentage point), and a larger one
                                             ///< gets a graph whose factor stays within memory
                                             ///< and seconds (docs/vgl.md, *The graph's size*)
    GraphWeighting weighting = GraphWeighting::InverseLength;  ///< for the Deformer's L_G
};

/// Offsets reached, relative to their targets (1 = the target was reached everywhere).
struct OffsetReached
{
    double min = 0.0;
    double mean = 0.0;
    double max = 0.0;
    double target_mean = 0.0;  ///< mean target offset, in mesh units
};

/// What `volumetric_graph` built.
struct GraphStatistics
{
    int surface_points = 0;
    int inner_points = 0;
    int lattice_points = 0;
    int outer_points = 0;
    int edges = 0;
    OffsetReached inner;
    OffsetReached outer;           ///< zero without an outer shell
    double lattice_spacing = 0.0;  ///< in mesh units
    int undone_steps = 0;          ///< vertex steps undone because they made a shell intersect
    int surface_intersections = 0; ///< pairs of triangles of the shell base S (the mesh or its
                                   ///< simplified copy) that already intersect each other
                                   ///< (tolerated: the shells do not count them)
    int components = 0;            ///< connected parts of the graph (= the mesh's components)
    double build_ms = 0.0;         ///< wall-clock time of `volumetric_graph`
};

/// The volumetric graph of a closed mesh (see the file comment for its point order).
struct VolumetricGraph
{
    Positions points;                       ///< N × 3; rows [0, n) are the mesh's vertices, in order
    std::vector<GraphPointKind> kinds;      ///< N
    std::vector<std::array<int, 2>> edges;  ///< undirected, i < j, unique, sorted
    std::vector<int> anchor;                ///< N: the surface vertex whose transform (and strength)
                                            ///< the point takes; anchor[i] = i for surface points
    std::vector<std::array<int, 3>> shell_faces;  ///< the shell base S's triangles, as indices
                                                  ///< v < k of the shell vertices: M_in's are these
                                                  ///< over rows n + v, M_out's over rows n + k + v
    GraphStatistics statistics;

    /// \return n, the number of surface points (the mesh's vertices).
    Eigen::Index surface_count() const { return static_cast<Eigen::Index>(statistics.surface_points); }
};

/// Builds the volumetric graph of `mesh`. Inward-facing components (negative signed volume) are
/// offset the same way as outward ones, so a flipped mesh gives the same graph; each connected
/// component gets its own graph (its points joined only among themselves).
/// \throw InvalidInput naming the problem when the mesh is empty, open (a boundary edge), has a
///        vertex on no face, a non-finite coordinate or a component of zero volume; InvalidOption
///        as `validate` throws.
/// \param progress  if given, told of the construction as one `Phase::Graph`, its fraction the
///        stages done (simplification, each shell, the lattice, the edges), its figures the
///        points of each kind, the edges and the components
VolumetricGraph volumetric_graph(const Mesh& mesh, const VolumetricGraphOptions& options = {},
                                 ProgressSink* progress = nullptr);

/// Checks the options `volumetric_graph` takes.
/// \throw InvalidOption naming the field ("lattice_spacing") when a value is out of range: the
///        fractions, the spacing and the radius must be positive; `outer_max_offset`,
///        `offset_slope`, `lattice_budget` and `lattice_clearance` non-negative (all finite);
///        `offset_steps` in [1, 1000], `step_refinements` in [0, 10], `shell_fraction` in (0, 1],
///        `max_shell_vertices` non-negative.
void validate(const VolumetricGraphOptions& options);

/// The N × N graph Laplacian, with laplacian.h's default convention: 1 on the diagonal,
/// −w_ij / Σ_k w_ik off it, rows summing to zero, weights 1/|e| (InverseLength) or 1 (Uniform).
/// An edge shorter than 10⁻⁶ of the mean edge length (a shell vertex that could not move) is
/// weighted as if it had that length, so the weights stay finite.
/// A point without an edge gets an all-zero row.
/// \throw InvalidInput naming the first edge that is not as `VolumetricGraph::edges` says (a
///        pair i < j of its points, after the one before it); TooLargeError when its N + 2|E|
///        entries outgrow 32-bit indices
Eigen::SparseMatrix<double> graph_laplacian(const VolumetricGraph& graph, GraphWeighting weighting);

/// The |E| × N edge-difference operator D of the graph: row e, for edge e = (i, j) in the order
/// of `graph.edges`, is √w_e (e_i − e_j)ᵀ, so that ‖D x‖² = Σ_e w_e ‖x_i − x_j‖² and DᵀD is the
/// graph's weighted Laplacian Δ (Δ_ij = −w_ij, rows summing to zero: one ring of neighbours).
/// The weights are 1/|e| divided by their mean (InverseLength; scale-free, edges shorter than
/// 10⁻⁶ of the mean length count as that long, as in `graph_laplacian`) or 1 (Uniform).
/// \throw InvalidInput as `graph_laplacian`, for the edges
Eigen::SparseMatrix<double> graph_edge_differences(const VolumetricGraph& graph, GraphWeighting weighting);

/// Writes `graph` as OBJ points and lines: a comment with the point and edge counts, a comment
/// per kind of point that has any with its 1-based range (surface, inner shell, outer shell,
/// lattice, in graph order), one `v` per point in graph order (coordinates in shortest
/// round-trip form), one `l` per edge (1-based).
/// \param name  the file's name, for the error
/// \throw IoError "NAME: cannot write: …" when the stream fails.
void write_graph_obj(std::ostream& out, const VolumetricGraph& graph, const std::string& name);

}  // namespace lapdeform
