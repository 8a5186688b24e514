// The simplification the volumetric graph's shells are built on (lib/src/detail/quadric_collapse.h):
// the topology it keeps, the boundary and orientation it keeps, the order of its collapses and
// the collapses it refuses.
#include "detail/quadric_collapse.h"

#include "test_meshes.h"

#include <lapdeform/bvh.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

namespace lapdeform::detail {
namespace {

constexpr double kAreaTolerance = 1e-12;  // relative, sums of a few hundred areas near 1
constexpr double kNoLimit = std::numeric_limits<double>::infinity();

CollapseLimits unlimited_length()
{
    CollapseLimits limits;
    limits.max_edge_length = kNoLimit;
    return limits;
}

// The points of `kept`, in their order.
Positions kept_points(const Positions& p, const Collapsed& c)
{
    Positions out(static_cast<Eigen::Index>(c.kept.size()), 3);
    for (std::size_t k = 0; k < c.kept.size(); ++k)
        out.row(static_cast<Eigen::Index>(k)) = p.row(c.kept[k]);
    return out;
}

// How often each directed edge occurs; a closed oriented manifold has each once, with its twin.
std::map<std::pair<int, int>, int> directed_edges(const std::vector<Triangle>& triangles)
{
    std::map<std::pair<int, int>, int> count;
    for (const Triangle& t : triangles)
        for (int k = 0; k < 3; ++k)
            ++count[{t[k], t[(k + 1) % 3]}];
    return count;
}

TEST(QuadricCollapse, AClosedSurfaceStaysAClosedOrientedSurfaceOfItsGenus)
{
    const Mesh sphere = make_icosphere(3);  // 642 vertices
    const Positions p = positions(sphere);
    const Collapsed c = quadric_collapse(p, triangles_of(sphere), 100, unlimited_length());

    ASSERT_EQ(c.kept.size(), 100u);
    EXPECT_TRUE(std::is_sorted(c.kept.begin(), c.kept.end()));
    EXPECT_EQ(c.triangles.size(), 2 * c.kept.size() - 4);  // V − E + F = 2 with E = 3F/2
    const auto edges = directed_edges(c.triangles);
    for (const auto& [edge, count] : edges)
    {
        EXPECT_EQ(count, 1) << edge.first << "-" << edge.second;
        EXPECT_EQ(edges.count({edge.second, edge.first}), 1u) << "every edge has its twin";
    }
    for (const Triangle& t : c.triangles)
        EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
    // The copy's points are the sphere's own, and it still encloses the centre, outward.
    const Positions q = kept_points(p, c);
    EXPECT_NEAR(winding_number(q, c.triangles, Vec3::Zero()), 1.0, 1e-9);
}

TEST(QuadricCollapse, AFlatPatchKeepsItsBoundaryAndItsArea)
{
    const Mesh grid = make_grid(12, 12, 1.0 / 12.0);  // the unit square
    const Positions p = positions(grid);
    const auto triangles = triangles_of(grid);
    const Collapsed c = quadric_collapse(p, triangles, 0, unlimited_length());

    std::set<int> boundary;  // the corners of the edges without a twin
    const auto edges = directed_edges(triangles);
    for (const auto& [edge, count] : edges)
        if (edges.count({edge.second, edge.first}) == 0)
            boundary.insert({edge.first, edge.second});
    for (int v : boundary)
        EXPECT_TRUE(std::binary_search(c.kept.begin(), c.kept.end(), v)) << "boundary vertex " << v;
    EXPECT_LT(c.kept.size(), static_cast<std::size_t>(p.rows())) << "flat interior vertices cost nothing";

    // No triangle turned over (each keeps the grid's +z orientation), so their areas add up to
    // the square's.
    const Positions q = kept_points(p, c);
    double area = 0.0;
    for (const Triangle& t : c.triangles)
    {
        const Vec3 a = q.row(t[0]), b = q.row(t[1]), d = q.row(t[2]);
        const double z = (b - a).cross(d - a).z();
        EXPECT_GT(z, 0.0);
        area += 0.5 * z;
    }
    EXPECT_NEAR(area, 1.0, kAreaTolerance);
}

TEST(QuadricCollapse, FlatVerticesGoBeforeACorner)
{
    // A flat grid with its centre raised: every collapse near the bump costs more than the
    // flat ones, so the bump's apex survives while most flat vertices go.
    Mesh grid = make_grid(10, 10, 0.1);
    const int apex = 5 * 11 + 5;
    Positions p = positions(grid);
    p(apex, 2) = 0.3;
    const Collapsed c = quadric_collapse(p, triangles_of(grid), 60, unlimited_length());
    EXPECT_EQ(c.kept.size(), 60u);
    EXPECT_TRUE(std::binary_search(c.kept.begin(), c.kept.end(), apex));
}

// Moves the points by seeded offsets of up to `amount` in each coordinate (`planar`: x and y
// only, and the boundary's not at all), drawn from mt19937's own integers, which every standard
// library gives alike.
void jitter(Mesh& mesh, double amount, bool planar, unsigned seed)
{
    std::mt19937 rng(seed);
    const auto offset = [&] { return amount * (2.0 * static_cast<double>(rng()) / 4294967296.0 - 1.0); };
    for (auto v : mesh.vertices())
    {
        if (planar && mesh.is_boundary(v))
            continue;
        const double dx = offset(), dy = offset(), dz = planar ? 0.0 : offset();
        mesh.set_point(v, mesh.point(v) + Mesh::Point(dx, dy, dz));
    }
}

// The kept vertices' count, sum and sum of squares, and the triangles' count.
std::array<long, 4> fingerprint(const Collapsed& c)
{
    std::array<long, 4> f{static_cast<long>(c.kept.size()), 0, 0, static_cast<long>(c.triangles.size())};
    for (int k : c.kept)
    {
        f[1] += k;
        f[2] += static_cast<long>(k) * k;
    }
    return f;
}

TEST(QuadricCollapse, KeepsWhatTheCheapestFirstOrderKeptWithItsTiesToTheLowerVertex)
{
    // Known answers: the vertices that the first implementation (a lazy priority queue of
    // candidates) kept. A jittered sphere orders by cost; a jittered flat patch, where every
    // cost is exactly 0, by the lower vertex alone.
    Mesh sphere = make_icosphere(4);
    jitter(sphere, 0.01, false, 7);
    const Collapsed s = quadric_collapse(positions(sphere), triangles_of(sphere),
                                         static_cast<int>(sphere.n_vertices()) / 5, unlimited_length());
    EXPECT_EQ(fingerprint(s), (std::array<long, 4>{512, 664465, 1136296133, 1020}));
    Mesh patch = make_grid(20, 20);
    jitter(patch, 0.03, true, 7);
    const Collapsed p = quadric_collapse(positions(patch), triangles_of(patch), 150, unlimited_length());
    EXPECT_EQ(fingerprint(p), (std::array<long, 4>{150, 41292, 15012504, 218}));
}

TEST(QuadricCollapse, RefusedCollapsesLeaveTheMeshAsItIs)
{
    const Mesh sphere = make_icosphere(1);
    const Positions p = positions(sphere);
    const auto triangles = triangles_of(sphere);
    CollapseLimits short_edges;
    short_edges.max_edge_length = 0.01;  // the sphere's edges are about 0.6 long
    Collapsed c = quadric_collapse(p, triangles, 10, short_edges);
    EXPECT_EQ(c.kept.size(), static_cast<std::size_t>(p.rows()));
    EXPECT_EQ(c.triangles, triangles);

    // A tetrahedron has no collapse that keeps a closed surface: each would leave two faces.
    const Mesh tetrahedron = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                             {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
    c = quadric_collapse(positions(tetrahedron), triangles_of(tetrahedron), 1, unlimited_length());
    EXPECT_EQ(c.kept.size(), 4u);
    EXPECT_EQ(c.triangles.size(), 4u);
}

}  // namespace
}  // namespace lapdeform::detail
