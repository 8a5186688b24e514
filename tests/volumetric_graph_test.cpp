// The volumetric graph: where its points lie (winding numbers), that its shells do not
// intersect, its edges and connectivity, its Laplacian, and the awkward inputs.

#include "test_meshes.h"
#include "test_paths.h"

#include <lapdeform/bvh.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/shapes.h>
#include <lapdeform/volumetric_graph.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <set>
#include <sstream>

namespace lapdeform {
namespace {

constexpr double winding_tol = 1e-6;  // a point inside has winding number 1 up to rounding
constexpr double tight = 1e-12;

// The graphs every invariant is checked on: the unsimplified shells (the default), shells on a
// copy simplified to a quarter of the vertices and a coarse one.
const double kShellFractions[] = {1.0, 0.25, 0.1};

VolumetricGraphOptions with_fraction(double fraction)
{
    VolumetricGraphOptions options;
    options.shell_fraction = fraction;
    return options;
}

// The connected part of each point, as its smallest point (by union–find with path halving).
std::vector<int> parts_of(Eigen::Index size, const std::vector<std::array<int, 2>>& edges)
{
    std::vector<int> parent(size);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int i) {
        while (parent[i] != i)
            i = parent[i] = parent[parent[i]];
        return i;
    };
    for (const auto& [i, j] : edges)
    {
        const int a = find(i), b = find(j);
        parent[std::max(a, b)] = std::min(a, b);
    }
    for (int i = 0; i < static_cast<int>(size); ++i)
        parent[i] = find(i);
    return parent;
}

// The graph's points of one kind, as rows of positions (shells: in vertex order).
Positions points_of(const VolumetricGraph& graph, GraphPointKind kind)
{
    std::vector<int> rows;
    for (int i = 0; i < static_cast<int>(graph.kinds.size()); ++i)
        if (graph.kinds[i] == kind)
            rows.push_back(i);
    Positions x(rows.size(), 3);
    for (std::size_t k = 0; k < rows.size(); ++k)
        x.row(k) = graph.points.row(rows[k]);
    return x;
}

Mesh flipped(const Mesh& mesh)
{
    Mesh out;
    for (const auto v : mesh.vertices())
        out.add_vertex(mesh.point(v));
    for (const Triangle& t : triangles_of(mesh))
        out.add_face(Mesh::VertexHandle(t[0]), Mesh::VertexHandle(t[2]), Mesh::VertexHandle(t[1]));
    return out;
}

// Two unit spheres, 3 apart along x, as one mesh.
Mesh two_spheres()
{
    const Mesh sphere = make_icosphere(2);
    std::vector<Vec3> points;
    std::vector<std::array<int, 3>> faces;
    for (int copy = 0; copy < 2; ++copy)
    {
        const int base = static_cast<int>(points.size());
        for (const auto v : sphere.vertices())
            points.push_back(point(sphere, v) + Vec3(3.0 * copy, 0, 0));
        for (const Triangle& t : triangles_of(sphere))
            faces.push_back({base + t[0], base + t[1], base + t[2]});
    }
    return test::make_mesh(points, faces);
}

// The shell base S the shells offset: its vertex v is where shell vertex v was offset from, the
// surface vertex anchor[n + v].
Positions shell_base(const Mesh& mesh, const VolumetricGraph& graph)
{
    const Positions surface = positions(mesh);
    const int n = static_cast<int>(surface.rows()), k = graph.statistics.inner_points;
    Positions base(k, 3);
    for (int v = 0; v < k; ++v)
        base.row(v) = surface.row(graph.anchor[n + v]);
    return base;
}

std::vector<Triangle> shell_triangles(const VolumetricGraph& graph)
{
    return {graph.shell_faces.begin(), graph.shell_faces.end()};
}

// What every graph must satisfy, whatever the mesh.
void expect_well_formed(const Mesh& mesh, const VolumetricGraph& graph, int components)
{
    const Eigen::Index n = mesh.n_vertices(), total = graph.points.rows();
    ASSERT_EQ(graph.surface_count(), n);
    ASSERT_EQ(static_cast<Eigen::Index>(graph.kinds.size()), total);
    ASSERT_EQ(static_cast<Eigen::Index>(graph.anchor.size()), total);
    EXPECT_TRUE(graph.points.allFinite());
    EXPECT_EQ(graph.points.topRows(n), positions(mesh));
    const GraphStatistics& s = graph.statistics;
    const int k = s.inner_points;
    EXPECT_EQ(s.surface_points + s.inner_points + s.lattice_points + s.outer_points, total);
    EXPECT_TRUE(s.outer_points == 0 || s.outer_points == k) << "the outer shell has the inner one's vertices";
    EXPECT_EQ(s.edges, static_cast<int>(graph.edges.size()));
    EXPECT_EQ(s.components, components);
    for (Eigen::Index i = 0; i < total; ++i)
    {
        const GraphPointKind expected = i < n                            ? GraphPointKind::Surface
                                        : i < n + k                      ? GraphPointKind::InnerShell
                                        : i < n + k + s.outer_points ? GraphPointKind::OuterShell
                                                                         : GraphPointKind::Lattice;
        EXPECT_EQ(graph.kinds[i], expected) << i;
        if (i < n)
        {
            EXPECT_EQ(graph.anchor[i], i) << "a surface point: its own vertex";
        }
        else if (i < n + k + s.outer_points && k == n)
        {
            EXPECT_EQ(graph.anchor[i], (i - n) % n) << "an unsimplified shell's twin: its own vertex";
        }
    }
    // The outer shell's vertices were offset from the inner one's.
    for (int v = 0; v < s.outer_points; ++v)
        EXPECT_EQ(graph.anchor[n + k + v], graph.anchor[n + v]) << v;
    // Edges: i < j, unique, sorted.
    EXPECT_TRUE(std::is_sorted(graph.edges.begin(), graph.edges.end()));
    EXPECT_EQ(std::adjacent_find(graph.edges.begin(), graph.edges.end()), graph.edges.end());
    for (const auto& [i, j] : graph.edges)
    {
        EXPECT_LT(i, j);
        EXPECT_GE(i, 0);
        EXPECT_LT(j, total);
    }
    // Connected: one part per mesh component.
    const std::vector<int> part = parts_of(total, graph.edges);
    const std::set<int> roots(part.begin(), part.end());
    EXPECT_EQ(static_cast<int>(roots.size()), components);
    // Every mesh edge, every shell face's edges on both shells, every shell vertex to the
    // surface vertex it was offset from.
    std::set<std::array<int, 2>> edges(graph.edges.begin(), graph.edges.end());
    for (const auto e : mesh.edges())
    {
        const auto h = mesh.halfedge_handle(e, 0);
        const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
        EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)}));
    }
    ASSERT_FALSE(graph.shell_faces.empty());
    for (const auto& t : graph.shell_faces)
        for (int c = 0; c < 3; ++c)
            for (const int shell : {static_cast<int>(n), static_cast<int>(n) + k})
            {
                if (shell > n && s.outer_points == 0)
                    continue;
                const int a = shell + t[c], b = shell + t[(c + 1) % 3];
                EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)})) << a << ' ' << b;
            }
    for (int i = static_cast<int>(n); i < n + k + s.outer_points; ++i)
        EXPECT_TRUE(edges.count({graph.anchor[i], i})) << i;
    // Every surface vertex has a neighbour on each shell.
    std::vector<char> on_inner(n, 0), on_outer(n, 0);
    for (const auto& [i, j] : graph.edges)
        if (i < n && j >= n)
        {
            on_inner[i] = on_inner[i] || graph.kinds[j] == GraphPointKind::InnerShell;
            on_outer[i] = on_outer[i] || graph.kinds[j] == GraphPointKind::OuterShell;
        }
    for (Eigen::Index v = 0; v < n; ++v)
    {
        EXPECT_TRUE(on_inner[v]) << v;
        EXPECT_TRUE(on_outer[v] || s.outer_points == 0) << v;
    }
    // Anchors: surface vertices of the point's own part.
    for (Eigen::Index i = 0; i < total; ++i)
    {
        const int a = graph.anchor[i];
        ASSERT_GE(a, 0);
        ASSERT_LT(a, n);
        EXPECT_EQ(part[a], part[i]) << "anchored in its own component";
    }
}

// The inner shell's vertices lie inside the surface; the shell does not intersect itself or the
// shell base it offsets (the surface, unless simplified); the lattice lies inside the inner shell
// and the surface; the outer shell's vertices outside the surface.
void expect_points_placed(const Mesh& mesh, const VolumetricGraph& graph)
{
    const Positions surface = positions(mesh);
    const std::vector<Triangle> triangles = triangles_of(mesh);
    const Positions base = shell_base(mesh, graph);
    const std::vector<Triangle> faces = shell_triangles(graph);
    const Positions inner = points_of(graph, GraphPointKind::InnerShell);
    const double orientation = winding_number(mesh, inner.row(0).transpose()) > 0 ? 1.0 : -1.0;
    for (Eigen::Index v = 0; v < inner.rows(); ++v)
        if (inner.row(v) != base.row(v))  // a vertex that could not move stays on the surface
        {
            EXPECT_NEAR(orientation * winding_number(surface, triangles, inner.row(v).transpose()), 1.0, winding_tol)
                << "inner " << v;
        }
    const Positions lattice = points_of(graph, GraphPointKind::Lattice);
    for (Eigen::Index k = 0; k < lattice.rows(); ++k)
    {
        EXPECT_NEAR(orientation * winding_number(inner, faces, lattice.row(k).transpose()), 1.0, winding_tol);
        EXPECT_NEAR(orientation * winding_number(surface, triangles, lattice.row(k).transpose()), 1.0, winding_tol);
    }
    const Positions outer = points_of(graph, GraphPointKind::OuterShell);
    for (Eigen::Index v = 0; v < outer.rows(); ++v)
        if (outer.row(v) != base.row(v))
        {
            EXPECT_NEAR(winding_number(surface, triangles, outer.row(v).transpose()), 0.0, winding_tol) << "outer " << v;
        }

    // No intersections, by all pairs: the shell with itself (shared indices), with the shell base
    // (a shell vertex still on the base is that base vertex).
    const int k = static_cast<int>(base.rows());
    for (const Positions* shell : {&inner, &outer})
    {
        if (shell->rows() == 0)
            continue;
        const TriangleBvh s(*shell, faces), m(base, faces);
        auto id = [&](int v) { return shell->row(v) == base.row(v) ? v : k + v; };
        for (std::size_t f = 0; f < faces.size(); ++f)
        {
            const Triangle& t = faces[f];
            const Triangle ids{id(t[0]), id(t[1]), id(t[2])};
            for (std::size_t g = 0; g < faces.size(); ++g)
            {
                if (g > f)
                {
                    ASSERT_FALSE(triangles_intersect_apart_from_shared(t, s.corners(f), faces[g], s.corners(g)))
                        << "shell triangles " << f << ", " << g;
                }
                if (ids != t)
                {
                    ASSERT_FALSE(triangles_intersect_apart_from_shared(ids, s.corners(f), faces[g], m.corners(g)))
                        << "shell triangle " << f << " and base triangle " << g;
                }
            }
        }
    }
}

TEST(VolumetricGraph, SphereShellsLatticeAndEdges)
{
    const Mesh sphere = make_icosphere(3);
    for (const double fraction : kShellFractions)
    {
        SCOPED_TRACE(fraction);
        const VolumetricGraph graph = volumetric_graph(sphere, with_fraction(fraction));
        expect_well_formed(sphere, graph, 1);
        expect_points_placed(sphere, graph);
        const GraphStatistics& s = graph.statistics;
        EXPECT_GT(s.lattice_points, 0);
        EXPECT_EQ(s.outer_points, s.inner_points);
        // A sphere is convex and thick: every vertex reaches its target, which is the cap (3 % of
        // the diagonal 2√3) — the thickness (the diameter 2) and the curvature bound are larger.
        const double cap = 0.03 * 2.0 * std::sqrt(3.0);
        EXPECT_NEAR(s.inner.min, 1.0, tight);
        EXPECT_NEAR(s.inner.target_mean, cap, 1e-2 * cap);
        const Positions inner = points_of(graph, GraphPointKind::InnerShell);
        for (Eigen::Index v = 0; v < inner.rows(); ++v)
            EXPECT_NEAR(inner.row(v).norm(), 1.0 - cap, 2e-2 * cap);
    }
    const VolumetricGraph graph = volumetric_graph(sphere, with_fraction(1.0));
    // The graph Laplacian of the volume has rows that sum to zero, a unit diagonal, constants
    // in its null space and one off-diagonal entry per edge direction.
    for (GraphWeighting w : {GraphWeighting::InverseLength, GraphWeighting::Uniform})
    {
        const Eigen::SparseMatrix<double> L = graph_laplacian(graph, w);
        ASSERT_EQ(L.rows(), graph.points.rows());
        EXPECT_EQ(L.nonZeros(), L.rows() + 2 * static_cast<Eigen::Index>(graph.edges.size()));
        EXPECT_LT((L * Eigen::VectorXd::Ones(L.cols())).cwiseAbs().maxCoeff(), tight);
        for (Eigen::Index i = 0; i < L.rows(); ++i)
            EXPECT_EQ(L.coeff(i, i), 1.0);
        const auto& [i, j] = graph.edges[graph.edges.size() / 2];
        EXPECT_LT(L.coeff(i, j), 0.0);
        EXPECT_LT(L.coeff(j, i), 0.0);
    }
    // Uniform: −1/degree; inverse length: −(1/|e|)/Σ.
    const Eigen::SparseMatrix<double> U = graph_laplacian(graph, GraphWeighting::Uniform);
    const Eigen::SparseMatrix<double> W = graph_laplacian(graph, GraphWeighting::InverseLength);
    std::vector<int> degree(graph.points.rows(), 0);
    std::vector<double> inverse_sum(graph.points.rows(), 0.0);
    for (const auto& [i, j] : graph.edges)
    {
        ++degree[i], ++degree[j];
        const double w = 1.0 / (graph.points.row(i) - graph.points.row(j)).norm();
        inverse_sum[i] += w, inverse_sum[j] += w;
    }
    for (const auto& [i, j] : graph.edges)
    {
        EXPECT_NEAR(U.coeff(i, j), -1.0 / degree[i], tight);
        EXPECT_NEAR(W.coeff(j, i), -1.0 / (graph.points.row(i) - graph.points.row(j)).norm() / inverse_sum[j], tight);
    }
}

TEST(VolumetricGraph, LaplacianRefusesEdgesThatAreNotSortedUniquePairs)
{
    VolumetricGraph graph;
    graph.points = Positions::Zero(4, 3);  // uniform weights: the places do not matter
    graph.edges = {{0, 1}, {0, 3}, {1, 2}};
    const Eigen::SparseMatrix<double> L = graph_laplacian(graph, GraphWeighting::Uniform);
    EXPECT_EQ(L.coeff(0, 3), -0.5);
    EXPECT_EQ(L.coeff(3, 0), -1.0);
    EXPECT_EQ(L.coeff(2, 2), 1.0);
    const std::vector<std::vector<std::array<int, 2>>> refused{
        {{0, 1}, {1, 0}},   // i > j
        {{0, 3}, {0, 1}},   // descending
        {{0, 1}, {0, 1}},   // repeated
        {{1, 1}},           // a loop
        {{0, 4}},           // no such point
        {{-1, 2}}};
    for (const auto& edges : refused)
    {
        graph.edges = edges;
        try
        {
            graph_laplacian(graph, GraphWeighting::Uniform);
            ADD_FAILURE() << "accepted edge {" << edges.back()[0] << ", " << edges.back()[1] << "}";
        }
        catch (const InvalidInput& e)
        {
            const std::string edge = "graph edge " + std::to_string(edges.size() - 1) + " {" +
                                     std::to_string(edges.back()[0]) + ", " + std::to_string(edges.back()[1]) + "}";
            EXPECT_NE(std::string(e.what()).find(edge), std::string::npos) << e.what();
        }
        EXPECT_THROW(graph_edge_differences(graph, GraphWeighting::Uniform), InvalidInput);
    }
}

TEST(VolumetricGraph, ObjWriterGivesEachKindsRangePointsAndOneBasedLines)
{
    // Two surface points, no inner shell, one outer-shell point, one lattice point.
    VolumetricGraph graph;
    graph.points.resize(4, 3);
    graph.points << 0, 0, 0, 1, 0, 0, 0.5, 0.25, -2, 0.1, 1e-7, 3;
    graph.edges = {{0, 1}, {0, 3}, {2, 3}};
    graph.statistics.surface_points = 2;
    graph.statistics.outer_points = 1;
    graph.statistics.lattice_points = 1;
    std::ostringstream out;
    write_graph_obj(out, graph, "graph.obj");
    EXPECT_EQ(out.str(), "# lapdeform volumetric graph: 4 points, 3 edges\n"
                         "# points 1..2: surface\n"
                         "# points 3..3: outer shell\n"
                         "# points 4..4: lattice\n"
                         "v 0 0 0\nv 1 0 0\nv 0.5 0.25 -2\nv 0.1 1e-07 3\n"
                         "l 1 2\nl 1 4\nl 3 4\n");
    std::ostringstream failed;
    failed.setstate(std::ios::badbit);
    EXPECT_THROW(write_graph_obj(failed, graph, "graph.obj"), IoError);
}

TEST(VolumetricGraph, EdgeDifferencesSquareToTheWeightedGraphLaplacian)
{
    const Mesh sphere = make_icosphere(2);
    const VolumetricGraph graph = volumetric_graph(sphere);
    const auto edges = static_cast<Eigen::Index>(graph.edges.size());
    double mean_inverse = 0.0;
    for (const auto& [i, j] : graph.edges)
        mean_inverse += 1.0 / (graph.points.row(i) - graph.points.row(j)).norm();
    mean_inverse /= static_cast<double>(edges);
    for (GraphWeighting w : {GraphWeighting::InverseLength, GraphWeighting::Uniform})
    {
        const Eigen::SparseMatrix<double> D = graph_edge_differences(graph, w);
        ASSERT_EQ(D.rows(), edges);
        ASSERT_EQ(D.cols(), graph.points.rows());
        EXPECT_EQ(D.nonZeros(), 2 * edges);
        // Constants are differences of nothing; row e of D·P is √w_e (p_i − p_j).
        EXPECT_LT((D * Eigen::VectorXd::Ones(D.cols())).cwiseAbs().maxCoeff(), tight);
        const Positions DP = D * graph.points;
        const Eigen::SparseMatrix<double> Delta = Eigen::SparseMatrix<double>(D.transpose()) * D;
        std::vector<double> total(graph.points.rows(), 0.0);
        double mean = 0.0;
        for (Eigen::Index e = 0; e < edges; ++e)
        {
            const auto& [i, j] = graph.edges[static_cast<std::size_t>(e)];
            const double length = (graph.points.row(i) - graph.points.row(j)).norm();
            const double weight = w == GraphWeighting::Uniform ? 1.0 : 1.0 / length / mean_inverse;
            mean += weight;
            EXPECT_NEAR(DP.row(e).norm(), std::sqrt(weight) * length, tight);
            EXPECT_NEAR(Delta.coeff(i, j), -weight, tight);  // DᵀD = Δ, the weighted Laplacian
            total[i] += weight, total[j] += weight;
        }
        EXPECT_NEAR(mean / static_cast<double>(edges), 1.0, tight) << "the weights average 1";
        for (Eigen::Index i = 0; i < Delta.rows(); ++i)
            EXPECT_NEAR(Delta.coeff(i, i), total[i], tight);
        EXPECT_LT((Delta * Eigen::VectorXd::Ones(Delta.cols())).cwiseAbs().maxCoeff(), tight);
    }
}

TEST(VolumetricGraph, BarWithSharpEdgesAndLatticeInside)
{
    const Shape bar = make_bar(6.0, 1.0, 25, 5);
    for (const double fraction : kShellFractions)
    {
        SCOPED_TRACE(fraction);
        const VolumetricGraph graph = volumetric_graph(bar.mesh, with_fraction(fraction));
        expect_well_formed(bar.mesh, graph, 1);
        expect_points_placed(bar.mesh, graph);
        EXPECT_GT(graph.statistics.lattice_points, 0);
        EXPECT_GT(graph.statistics.inner.mean, 0.5) << "most of the shell reaches its target";
        // The lattice is connected to the shell and through it to the surface, in one part.
        int lattice_to_shell = 0;
        for (const auto& [i, j] : graph.edges)
            lattice_to_shell +=
                graph.kinds[i] == GraphPointKind::InnerShell && graph.kinds[j] == GraphPointKind::Lattice;
        EXPECT_GT(lattice_to_shell, 0);
    }
}

TEST(VolumetricGraph, FlippedMeshGivesTheSameGraph)
{
    const Mesh sphere = make_icosphere(2);
    const Mesh inward = flipped(sphere);
    for (const double fraction : kShellFractions)
    {
        SCOPED_TRACE(fraction);
        const VolumetricGraph a = volumetric_graph(sphere, with_fraction(fraction));
        const VolumetricGraph b = volumetric_graph(inward, with_fraction(fraction));
        expect_well_formed(inward, b, 1);
        expect_points_placed(inward, b);
        EXPECT_EQ(a.statistics.inner_points, b.statistics.inner_points);
        // The simplification breaks the icosphere's many ties between equal collapse errors in
        // halfedge order, which flipping changes: only the unsimplified graph is the same.
        if (fraction < 1.0)
            continue;
        ASSERT_EQ(a.points.rows(), b.points.rows());
        EXPECT_LT((a.points - b.points).cwiseAbs().maxCoeff(), tight);
        EXPECT_EQ(a.kinds, b.kinds);
        EXPECT_EQ(a.edges, b.edges);
        EXPECT_EQ(a.anchor, b.anchor);
    }
}

TEST(VolumetricGraph, SeveralComponentsGetGraphsOfTheirOwn)
{
    const Mesh mesh = two_spheres();
    for (const double fraction : kShellFractions)
    {
        SCOPED_TRACE(fraction);
        const VolumetricGraph graph = volumetric_graph(mesh, with_fraction(fraction));
        expect_well_formed(mesh, graph, 2);
        expect_points_placed(mesh, graph);
        // No edge joins the two spheres (x < 1.5 and x > 1.5).
        for (const auto& [i, j] : graph.edges)
            EXPECT_EQ(graph.points(i, 0) < 1.5, graph.points(j, 0) < 1.5) << i << ' ' << j;
        for (Eigen::Index i = 0; i < graph.points.rows(); ++i)
            EXPECT_EQ(graph.points(i, 0) < 1.5, graph.points(graph.anchor[i], 0) < 1.5) << i;
    }
}

// The shells have the simplified copy's vertices, the fraction asked for (the copy's vertices
// are some of the surface's); the whole graph shrinks with them.
TEST(VolumetricGraph, TheShellFractionSetsTheGraphsSize)
{
    const Mesh sphere = make_icosphere(4);
    const int n = static_cast<int>(sphere.n_vertices());
    const VolumetricGraph full = volumetric_graph(sphere, with_fraction(1.0));
    EXPECT_EQ(full.statistics.inner_points, n);
    EXPECT_EQ(full.shell_faces.size(), sphere.n_faces());
    for (const double fraction : {0.5, 0.25, 0.1})
    {
        SCOPED_TRACE(fraction);
        const VolumetricGraph graph = volumetric_graph(sphere, with_fraction(fraction));
        const GraphStatistics& s = graph.statistics;
        EXPECT_EQ(s.inner_points, std::lround(fraction * n));
        EXPECT_EQ(s.outer_points, s.inner_points);
        // A closed genus-0 triangle mesh of k vertices has 2k − 4 faces.
        EXPECT_EQ(static_cast<int>(graph.shell_faces.size()), 2 * s.inner_points - 4);
        EXPECT_LT(graph.points.rows(), n + fraction * 4 * n) << "about (1 + 3f)·n points";
        std::set<int> origins(graph.anchor.begin() + n, graph.anchor.begin() + n + s.inner_points);
        EXPECT_EQ(static_cast<int>(origins.size()), s.inner_points) << "distinct surface vertices";
        const Positions surface = positions(sphere);
        for (int v = 0; v < s.inner_points; ++v)
            EXPECT_NEAR(surface.row(graph.anchor[n + v]).norm(), 1.0, tight) << "a vertex of the sphere";
    }
}

TEST(VolumetricGraph, TheShellVertexCapSimplifiesOnlyLargerSurfaces)
{
    const Mesh sphere = make_icosphere(4);
    const int n = static_cast<int>(sphere.n_vertices());
    VolumetricGraphOptions unlimited;
    unlimited.max_shell_vertices = 0;
    const VolumetricGraph full = volumetric_graph(sphere, unlimited);
    VolumetricGraphOptions at_n;
    at_n.max_shell_vertices = n;
    const VolumetricGraph same = volumetric_graph(sphere, at_n);
    EXPECT_EQ(same.points, full.points) << "a cap at or above n leaves the graph as it is";
    EXPECT_EQ(same.edges, full.edges);
    ASSERT_GE(VolumetricGraphOptions{}.max_shell_vertices, n) << "the default keeps small meshes' graphs";

    for (const int cap : {n / 4, n / 10})
    {
        SCOPED_TRACE(cap);
        VolumetricGraphOptions options;
        options.max_shell_vertices = cap;
        const VolumetricGraph graph = volumetric_graph(sphere, options);
        EXPECT_EQ(graph.statistics.inner_points, cap);
        const VolumetricGraph by_fraction = volumetric_graph(sphere, with_fraction(static_cast<double>(cap) / n));
        EXPECT_EQ(graph.points, by_fraction.points) << "the same graph as the fraction k/n";
        // The smaller of the two sets the size.
        options.shell_fraction = 0.05;
        EXPECT_EQ(volumetric_graph(sphere, options).statistics.inner_points, std::lround(0.05 * n));
        expect_well_formed(sphere, graph, 1);
        expect_points_placed(sphere, graph);
    }
}

TEST(VolumetricGraph, WithoutOuterShell)
{
    const Mesh sphere = make_icosphere(2);
    for (const double fraction : kShellFractions)
    {
        VolumetricGraphOptions options = with_fraction(fraction);
        options.outer_max_offset = 0.0;
        const VolumetricGraph graph = volumetric_graph(sphere, options);
        EXPECT_EQ(graph.statistics.outer_points, 0);
        expect_well_formed(sphere, graph, 1);
    }
}

TEST(VolumetricGraph, RefusesOpenMeshesAndBadOptions)
{
    try
    {
        volumetric_graph(make_grid(3, 3));
        FAIL() << "an open mesh must be refused";
    }
    catch (const InvalidInput& e)
    {
        EXPECT_NE(std::string(e.what()).find("open"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("needs a closed surface"), std::string::npos) << e.what();
    }
    VolumetricGraphOptions options;
    options.inner_thickness_fraction = -0.1;
    EXPECT_THROW(volumetric_graph(make_icosphere(1), options), InvalidInput);
    options = {};
    options.offset_steps = 0;
    EXPECT_THROW(volumetric_graph(make_icosphere(1), options), InvalidInput);
    for (const double fraction : {0.0, -0.5, 1.5, std::nan("")})
        EXPECT_THROW(volumetric_graph(make_icosphere(1), with_fraction(fraction)), InvalidInput) << fraction;
    options = {};
    options.max_shell_vertices = -1;
    EXPECT_THROW(volumetric_graph(make_icosphere(1), options), InvalidInput);
    Mesh with_isolated = make_icosphere(1);
    with_isolated.add_vertex(Mesh::Point(5, 5, 5));
    EXPECT_THROW(volumetric_graph(with_isolated), InvalidInput);
}

// A closed surface folded flat (an icosphere pressed into z = 0) has no inside: refused, also
// far from the origin, where a volume summed at the origin keeps round-off of the coordinates'
// size (1.4e-9, measured, against the refusal's threshold of 1e-12 of the diagonal cubed,
// 2.3e-11).
TEST(VolumetricGraph, RefusesASurfaceWithNoInsideWhereverItLies)
{
    for (const Vec3& offset : {Vec3(0, 0, 0), Vec3(2e3, -1e3, 3e3)})
    {
        Mesh flat = make_icosphere(2);
        for (auto v : flat.vertices())
        {
            const Mesh::Point p = flat.point(v);
            flat.set_point(v, Mesh::Point(p[0] + offset.x(), p[1] + offset.y(), offset.z()));
        }
        try
        {
            volumetric_graph(flat);
            FAIL() << "a flat closed surface must be refused (offset " << offset.transpose() << ")";
        }
        catch (const InvalidInput& e)
        {
            EXPECT_NE(std::string(e.what()).find("encloses no volume"), std::string::npos)
                << e.what();
        }
    }
}

// In the SharedMeshes suite, which CI leaves out of the sanitizer run (minutes there).
TEST(SharedMeshes, TigerVolumetricGraphIsConnectedAndInside)
{
    const auto path = shared_mesh("tiger.obj");
    if (!path)
        GTEST_SKIP() << shared_meshes_hint;
    const MeshFile file = read_mesh(*path);
    const Positions surface = positions(file.mesh);
    const std::vector<Triangle> triangles = triangles_of(file.mesh);
    for (const double fraction : {1.0, 0.25})
    {
        SCOPED_TRACE(fraction);
        const VolumetricGraph graph = volumetric_graph(file.mesh, with_fraction(fraction));
        expect_well_formed(file.mesh, graph, 1);
        // A sample of the points (the whole check is quadratic): winding numbers.
        for (Eigen::Index i = 0; i < graph.points.rows(); i += 97)
        {
            if (graph.kinds[i] == GraphPointKind::Surface || graph.points.row(i) == surface.row(graph.anchor[i]))
                continue;
            const double w = winding_number(surface, triangles, graph.points.row(i).transpose());
            EXPECT_NEAR(w, graph.kinds[i] == GraphPointKind::OuterShell ? 0.0 : 1.0, winding_tol) << i;
        }
    }
}

}  // namespace
}  // namespace lapdeform
