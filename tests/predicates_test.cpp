// Exact predicates: orientation signs on inputs whose naive evaluation rounds to the wrong sign
// or to zero, exact degeneracies, and the segment and triangle tests on known configurations.

#include <lapdeform/predicates.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace lapdeform {
namespace {

using Vec2 = Eigen::Vector2d;

// One unit in the last place of 0.5.
const double ulp_half = std::ldexp(1.0, -53);

// A point of the 2D grid (0.5 + i·u, 0.5 + j·u) near the line y = x (Kettner et al., "Classroom
// examples of robustness problems in geometric computations", 2008): double evaluation of
// orientations against that line gives a wrong sign for many of them.
Vec2 near_diagonal(int i, int j)
{
    return {0.5 + i * ulp_half, 0.5 + j * ulp_half};
}

constexpr int grid = 64;

TEST(Orient2d, ExactSignsNearALine)
{
    // The exact determinant of (p, q, r) is 12 (p_y − p_x): its sign is that of j − i.
    const Vec2 q(12, 12), r(24, 24);
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j)
        {
            const Vec2 p = near_diagonal(i, j);
            const int expected = (j > i) - (j < i);
            ASSERT_EQ(orient2d(p, q, r), expected) << i << ' ' << j;
            ASSERT_EQ(orient2d(q, r, p), expected) << i << ' ' << j;  // cyclic: the same sign
            ASSERT_EQ(orient2d(q, p, r), -expected) << i << ' ' << j;  // a swap: the other
        }
}

TEST(Orient2d, CoincidentAndCollinearPointsAreZero)
{
    const Vec2 a(0.1, 0.7), b(0.3, 2.1);
    EXPECT_EQ(orient2d(a, a, b), 0);
    EXPECT_EQ(orient2d(a, b, b), 0);
    // 0.25 steps along a line of slope 3 through (1e8, 1e8): exact in double.
    EXPECT_EQ(orient2d(Vec2(1e8, 1e8), Vec2(1e8 + 0.25, 1e8 + 0.75), Vec2(1e8 + 1, 1e8 + 3)), 0);
    EXPECT_EQ(orient2d(Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)), 1);
}

TEST(Orient3d, ExactSignsNearAPlane)
{
    // The corners (q, r, p) lie in z = 0 and turn as in the 2D test seen from +z, so a point
    // above the plane is on the side of their normal when j > i. d with coordinates whose
    // differences to the corners are exact (x, y = 0) and inexact (x, y = 7) reaches the
    // exact and the quadruple-precision stage.
    const Vec3 q(12, 12, 0), r(24, 24, 0);
    for (const Vec3& above : {Vec3(0, 0, 1), Vec3(7, 7, 1)})
        for (int i = 0; i < grid; ++i)
            for (int j = 0; j < grid; ++j)
            {
                const Vec3 p(near_diagonal(i, j).x(), near_diagonal(i, j).y(), 0.0);
                const int expected = (j > i) - (j < i);
                const Vec3 below(above.x(), above.y(), -above.z());
                ASSERT_EQ(orient3d(q, r, p, above), expected) << i << ' ' << j;
                ASSERT_EQ(orient3d(q, r, p, below), -expected) << i << ' ' << j;
                ASSERT_EQ(orient3d(r, q, p, above), -expected) << i << ' ' << j;
                ASSERT_EQ(orient3d(p, q, r, above), expected) << i << ' ' << j;
            }
}

TEST(Orient3d, CoplanarPointsAreZeroAndOneUlpOffIsSigned)
{
    // Points with only two (y, z) pairs lie in one tilted plane exactly.
    auto p = [](double x) { return Vec3(x, 0.4375, 0.375); };
    auto q = [](double x) { return Vec3(x, 0.44643928678592865, 0.44643928678592865); };
    EXPECT_EQ(orient3d(p(0), p(1), q(0.5), q(2)), 0);
    EXPECT_EQ(orient3d(p(0), p(1), q(0.5), p(-3)), 0);
    const Vec3 normal = (p(1) - p(0)).cross(q(0.5) - p(0));
    for (const double towards : {0.0, 1.0})
    {
        const Vec3 off(0.25, 0.4375, std::nextafter(0.375, towards));
        // (off − p(0)) · normal has one non-zero term, δz · normal_z: its sign is exact.
        const int expected = (off - p(0)).dot(normal) > 0 ? 1 : -1;
        EXPECT_EQ(orient3d(p(0), p(1), q(0.5), off), expected) << towards;
        EXPECT_EQ(orient3d(p(1), p(0), q(0.5), off), -expected) << towards;
    }
    // A degenerate triangle spans no plane.
    EXPECT_EQ(orient3d(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2), Vec3(0, 1, 0)), 0);
    EXPECT_EQ(orient3d(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)), 1);
}

TEST(Orient3d, PermutationsOfRandomPointsFollowTheirParity)
{
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    for (int trial = 0; trial < 200; ++trial)
    {
        const Vec3 a = point(), b = point(), c = point(), d = point();
        const int s = orient3d(a, b, c, d);
        ASSERT_NE(s, 0);
        EXPECT_EQ(orient3d(b, c, a, d), s);
        EXPECT_EQ(orient3d(b, a, c, d), -s);
        EXPECT_EQ(orient3d(a, b, d, c), -s);
        EXPECT_EQ(orient3d(d, b, c, a), -s);
    }
}

// Small random triangles in a cube: corners within `size` of a random centre.
std::vector<std::array<Vec3, 3>> random_triangles(int count, double size, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> centre(-1.0, 1.0), offset(-size, size);
    std::vector<std::array<Vec3, 3>> triangles(count);
    for (auto& t : triangles)
    {
        const Vec3 c(centre(rng), centre(rng), centre(rng));
        for (Vec3& corner : t)
            corner = c + Vec3(offset(rng), offset(rng), offset(rng));
    }
    return triangles;
}

TEST(SegmentTriangle, CrossingTouchingAndMissing)
{
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    EXPECT_TRUE(segment_intersects_triangle({0.2, 0.2, -1}, {0.2, 0.2, 1}, a, b, c));  // through
    EXPECT_TRUE(segment_intersects_triangle({0.2, 0.2, 0}, {0.2, 0.2, 1}, a, b, c));  // ends on it
    EXPECT_TRUE(segment_intersects_triangle({0, 0, -1}, {0, 0, 1}, a, b, c));  // through a corner
    EXPECT_TRUE(
        segment_intersects_triangle({0.5, 0.5, -1}, {0.5, 0.5, 1}, a, b, c));  // through a side
    EXPECT_FALSE(segment_intersects_triangle({0.6, 0.6, -1}, {0.6, 0.6, 1}, a, b, c));  // beside it
    EXPECT_FALSE(segment_intersects_triangle({0.2, 0.2, 0.1}, {0.2, 0.2, 1}, a, b, c));  // above it
    // In the triangle's plane: crossing a side, inside, and apart.
    EXPECT_TRUE(segment_intersects_triangle({-1, 0.2, 0}, {2, 0.2, 0}, a, b, c));
    EXPECT_TRUE(segment_intersects_triangle({0.1, 0.1, 0}, {0.2, 0.1, 0}, a, b, c));
    EXPECT_FALSE(segment_intersects_triangle({2, 2, 0}, {3, 2, 0}, a, b, c));
}

TEST(TrianglesIntersect, KnownConfigurations)
{
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    // Piercing, apart, parallel, touching at a corner, coplanar overlap and coplanar apart.
    EXPECT_TRUE(triangles_intersect(a, b, c, {0.2, 0.2, -1}, {0.2, 0.2, 1}, {0.3, -1, 0}));
    EXPECT_FALSE(triangles_intersect(a, b, c, {0, 0, 1}, {1, 0, 1}, {0, 1, 2}));
    EXPECT_FALSE(triangles_intersect(a, b, c, {0, 0, 1e-9}, {1, 0, 1e-9}, {0, 1, 1e-9}));
    EXPECT_TRUE(triangles_intersect(a, b, c, {1, 0, 0}, {2, 0, 1}, {2, 1, -1}));
    EXPECT_TRUE(triangles_intersect(a, b, c, {0.1, 0.1, 0}, {2, 0.1, 0}, {0.1, 2, 0}));
    EXPECT_FALSE(triangles_intersect(a, b, c, {2, 2, 0}, {3, 2, 0}, {2, 3, 0}));
    // A triangle whose plane holds the x axis and its copy far along x: coplanar up to the
    // rounding of the translation, apart.
    const Vec3 p(-0.144727, 0.622416, 0.628192), q(-5.4871e-19, 0.471096, 0.762249),
        r(0.144727, 0.622416, 0.628192);
    const Vec3 x(3, 0, 0);
    EXPECT_FALSE(triangles_intersect(p, q, r, p + x, q + x, r + x));
    EXPECT_FALSE(triangles_intersect(p + x, q + x, r + x, p, q, r));
}

TEST(TrianglesIntersect, ExactlyCoplanarInATiltedPlane)
{
    // Points with only two (y, z) pairs lie in one plane exactly, though double rounds every
    // determinant of them to a value its error bound cannot sign (the offset sides of a bar).
    auto p = [](double x) { return Vec3(x, 0.4375, 0.375); };
    auto q = [](double x) { return Vec3(x, 0.44643928678592865, 0.44643928678592865); };
    EXPECT_TRUE(triangles_intersect(p(0), p(1), q(0.5), p(0.25), q(0), q(1)));  // overlapping
    EXPECT_TRUE(triangles_intersect(p(0), p(1), q(0.5), p(1), p(2), q(1.5)));  // one corner shared
    EXPECT_FALSE(triangles_intersect(p(0), p(1), q(0.5), p(2), p(3), q(2.5)));  // apart
    EXPECT_FALSE(
        triangles_intersect(p(0), p(1), q(0.875), p(1.5), q(1), q(2)));  // apart, side by side
    EXPECT_TRUE(segment_intersects_triangle(p(-1), q(2), p(0), p(1), q(0.5)));  // across it
    EXPECT_FALSE(segment_intersects_triangle(p(-1), q(0), p(0), p(1), q(0.5)));  // beside it
    // One unit in the last place off that plane, on either side: a determinant double cannot
    // sign, signed exactly (the differences of nearby coordinates are exact).
    auto off = [](double x, double towards)
    { return Vec3(x, 0.4375, std::nextafter(0.375, towards)); };
    for (const double towards : {0.0, 1.0})
        EXPECT_FALSE(
            segment_intersects_triangle(off(0.25, towards), off(0.75, towards), p(0), p(1), q(0.5)))
            << towards;
    EXPECT_TRUE(segment_intersects_triangle(off(0.5, 0.0), off(0.5, 1.0), p(0), p(1),
                                            q(0.5)));  // through a side
}

TEST(TrianglesIntersect, SymmetricAndIndependentOfCornerOrder)
{
    const auto triangles = random_triangles(60, 0.4, 7);
    int hits = 0;
    for (std::size_t s = 0; s < triangles.size(); ++s)
        for (std::size_t t = s + 1; t < triangles.size(); ++t)
        {
            const auto& a = triangles[s];
            const auto& b = triangles[t];
            const bool st = triangles_intersect(a[0], a[1], a[2], b[0], b[1], b[2]);
            hits += st;
            EXPECT_EQ(st, triangles_intersect(b[0], b[1], b[2], a[0], a[1], a[2]));
            EXPECT_EQ(st, triangles_intersect(a[2], a[0], a[1], b[1], b[0], b[2]));
        }
    EXPECT_GT(hits, 0) << "the triangles are dense enough to intersect";
}

TEST(TrianglesIntersectApartFromShared, AdjacentTrianglesOnlyTouch)
{
    const std::array<Vec3, 3> t{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    // A shared edge (0, 1): folded at 90°, flat, folded back onto t (a fold).
    EXPECT_FALSE(triangles_intersect_apart_from_shared(
        {0, 1, 2}, t, {1, 0, 3}, {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0.5, 0, 1)}));
    EXPECT_FALSE(triangles_intersect_apart_from_shared(
        {0, 1, 2}, t, {1, 0, 3}, {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0.5, -1, 0)}));
    EXPECT_TRUE(triangles_intersect_apart_from_shared(
        {0, 1, 2}, t, {1, 0, 3}, {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0.5, 0.2, 0)}));
    // A shared vertex 0: a fan neighbour, and a triangle through t beyond the shared vertex.
    EXPECT_FALSE(triangles_intersect_apart_from_shared(
        {0, 1, 2}, t, {0, 2, 3}, {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0)}));
    EXPECT_TRUE(triangles_intersect_apart_from_shared(
        {0, 1, 2}, t, {0, 4, 5}, {Vec3(0, 0, 0), Vec3(0.5, 0.2, -1), Vec3(0.2, 0.5, 1)}));
    // The same geometry without shared indices touches at the shared corner.
    EXPECT_TRUE(triangles_intersect_apart_from_shared(
        {0, 1, 2}, t, {6, 7, 8}, {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0)}));
}

}  // namespace
}  // namespace lapdeform
