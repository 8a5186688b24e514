// Spatial queries: exact triangle predicates on known configurations, the hierarchy against
// brute force on seeded random sets, winding numbers against analytic values.

#include "test_meshes.h"

#include <lapdeform/bvh.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace lapdeform {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double tight = 1e-12;     // exact arithmetic up to rounding
constexpr double winding_tol = 1e-9; // sums of a thousand solid angles

std::vector<Vec3> random_points(int count, unsigned seed, double scale = 1.0)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-scale, scale);
    std::vector<Vec3> points(count);
    for (Vec3& p : points)
        p = Vec3(u(rng), u(rng), u(rng));
    return points;
}

Positions as_positions(const std::vector<Vec3>& points)
{
    Positions x(points.size(), 3);
    for (std::size_t i = 0; i < points.size(); ++i)
        x.row(i) = points[i].transpose();
    return x;
}

// Small random triangles in a cube: corners within `size` of a random centre.
struct TriangleSoup
{
    Positions vertices;
    std::vector<Triangle> triangles;
};

TriangleSoup random_soup(int count, double size, unsigned seed)
{
    const std::vector<Vec3> centres = random_points(count, seed);
    const std::vector<Vec3> offsets = random_points(3 * count, seed + 1, size);
    TriangleSoup soup;
    soup.vertices.resize(3 * count, 3);
    for (int t = 0; t < count; ++t)
    {
        for (int k = 0; k < 3; ++k)
            soup.vertices.row(3 * t + k) = (centres[t] + offsets[3 * t + k]).transpose();
        soup.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    }
    return soup;
}

TEST(TriangleBvh, OverlappingPairsMatchBruteForce)
{
    const TriangleSoup a = random_soup(300, 0.15, 11), b = random_soup(200, 0.15, 12);
    const TriangleBvh ta(a.vertices, a.triangles), tb(b.vertices, b.triangles);
    auto corners_intersect = [](const TriangleBvh& x, int s, const TriangleBvh& y, int t) {
        const auto p = x.corners(s), q = y.corners(t);
        return triangles_intersect(p[0], p[1], p[2], q[0], q[1], q[2]);
    };
    // Between the two soups, through the hierarchy and by all pairs.
    std::vector<std::array<int, 2>> pairs;
    ta.overlapping_pairs(tb, {}, pairs);
    std::set<std::array<int, 2>> found, expected;
    for (const auto& [s, t] : pairs)
        if (corners_intersect(ta, s, tb, t))
            found.insert({s, t});
    for (int s = 0; s < 300; ++s)
        for (int t = 0; t < 200; ++t)
            if (corners_intersect(ta, s, tb, t))
                expected.insert({s, t});
    EXPECT_FALSE(expected.empty());
    EXPECT_EQ(found, expected);

    // Within one soup: each unordered pair once.
    ta.overlapping_pairs(ta, {}, pairs);
    found.clear();
    expected.clear();
    for (const auto& [s, t] : pairs)
    {
        EXPECT_LT(s, t);
        if (corners_intersect(ta, s, ta, t))
        {
            EXPECT_TRUE(found.insert({s, t}).second) << "pair listed twice";
        }
    }
    for (int s = 0; s < 300; ++s)
        for (int t = s + 1; t < 300; ++t)
            if (corners_intersect(ta, s, ta, t))
                expected.insert({s, t});
    EXPECT_EQ(found, expected);

    // Only the wanted triangles (every third), in both modes.
    std::vector<char> wanted(300, 0);
    for (int s = 0; s < 300; s += 3)
        wanted[s] = 1;
    ta.overlapping_pairs(ta, wanted, pairs);
    found.clear();
    for (const auto& [s, t] : pairs)
        if (corners_intersect(ta, s, ta, t))
            found.insert({s, t});
    std::set<std::array<int, 2>> wanted_expected;
    for (const auto& e : expected)
        if (wanted[e[0]] || wanted[e[1]])
            wanted_expected.insert(e);
    EXPECT_EQ(found, wanted_expected);
    std::vector<int> box_hits;
    ta.overlapping(Box3(Vec3(-0.2, -0.2, -0.2), Vec3(0.2, 0.2, 0.2)), box_hits);
    for (int s = 0; s < 300; ++s)
    {
        Box3 box;
        for (const Vec3& p : ta.corners(s))
            box.extend(p);
        EXPECT_EQ(std::count(box_hits.begin(), box_hits.end(), s),
                  box.intersects(Box3(Vec3(-0.2, -0.2, -0.2), Vec3(0.2, 0.2, 0.2))) ? 1 : 0);
    }
}

TEST(TriangleBvh, SelfIntersectionsOfAMeshMatchBruteForce)
{
    // A smooth sphere has none; jittered strongly, it has some, found alike both ways.
    for (const double amount : {0.0, 0.2})
    {
        Mesh sphere = make_icosphere(2);
        test::jitter(sphere, amount, 5);
        const std::vector<Triangle> triangles = triangles_of(sphere);
        const TriangleBvh bvh(positions(sphere), triangles);
        std::vector<std::array<int, 2>> pairs;
        bvh.overlapping_pairs(bvh, {}, pairs);
        std::set<std::array<int, 2>> found, expected;
        for (const auto& [s, t] : pairs)
            if (triangles_intersect_apart_from_shared(triangles[s], bvh.corners(s), triangles[t], bvh.corners(t)))
                found.insert({s, t});
        const int faces = static_cast<int>(triangles.size());
        for (int s = 0; s < faces; ++s)
            for (int t = s + 1; t < faces; ++t)
                if (triangles_intersect_apart_from_shared(triangles[s], bvh.corners(s), triangles[t], bvh.corners(t)))
                    expected.insert({s, t});
        EXPECT_EQ(found, expected) << amount;
        EXPECT_EQ(expected.empty(), amount == 0.0) << amount;
    }
}

// The first hit by brute force, computed independently: the ray meets the plane, and the point
// lies on the inner side of all three edges.
std::optional<double> brute_first_hit(const TriangleSoup& soup, const Vec3& o, const Vec3& d)
{
    std::optional<double> best;
    for (const Triangle& t : soup.triangles)
    {
        const Vec3 a = soup.vertices.row(t[0]), b = soup.vertices.row(t[1]), c = soup.vertices.row(t[2]);
        const Vec3 n = (b - a).cross(c - a);
        const double along = n.dot(d);
        if (along == 0.0)
            continue;
        const double s = n.dot(a - o) / along;
        if (s < 0.0)
            continue;
        const Vec3 x = o + s * d;
        if (n.dot((b - a).cross(x - a)) >= 0 && n.dot((c - b).cross(x - b)) >= 0 && n.dot((a - c).cross(x - c)) >= 0)
            if (!best || s < *best)
                best = s;
    }
    return best;
}

TEST(TriangleBvh, RayCastsMatchBruteForce)
{
    const TriangleSoup soup = random_soup(400, 0.1, 21);
    const TriangleBvh bvh(soup.vertices, soup.triangles);
    const std::vector<Vec3> origins = random_points(200, 22, 1.5), directions = random_points(200, 23);
    // Half the rays aim at a triangle's centroid, so they hit something; the rest anywhere.
    std::vector<Vec3> aims = directions;
    for (int k = 0; k < 100; ++k)
    {
        const auto c = bvh.corners(k);
        aims[k] = (c[0] + c[1] + c[2]) / 3.0 - origins[k];
    }
    int hits = 0;
    for (int k = 0; k < 200; ++k)
    {
        const auto hit = bvh.cast_ray(origins[k], aims[k]);
        const auto expected = brute_first_hit(soup, origins[k], aims[k]);
        ASSERT_EQ(hit.has_value(), expected.has_value()) << k;
        if (hit)
        {
            ++hits;
            EXPECT_NEAR(hit->t, *expected, tight * (1.0 + *expected)) << k;
            // A bound shorter than the hit sees nothing.
            EXPECT_FALSE(bvh.cast_ray(origins[k], aims[k], 0.5 * hit->t).has_value());
        }
    }
    EXPECT_GE(hits, 100);
}

TEST(TriangleBvh, RayFromAVertexIgnoresItsTriangles)
{
    const Mesh sphere = make_icosphere(3);
    const TriangleBvh bvh(positions(sphere), triangles_of(sphere));
    const Vec3 p = point(sphere, Mesh::VertexHandle(0));
    const auto hit = bvh.cast_ray(p, -p, 3.0, 0);  // through the centre to the other side
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->t, 2.0, 2e-2);  // the chord is the diameter, less the facets' sag
    EXPECT_FALSE(bvh.cast_ray(p, p, 3.0, 0).has_value());  // outwards: nothing
}

TEST(TriangleBvh, NearestPointsMatchBruteForce)
{
    const TriangleSoup soup = random_soup(300, 0.1, 31);
    const TriangleBvh bvh(soup.vertices, soup.triangles);
    std::vector<TriangleBvh> singles;
    for (const Triangle& t : soup.triangles)
        singles.emplace_back(soup.vertices, std::vector<Triangle>{t});
    for (const Vec3& p : random_points(100, 32, 1.3))
    {
        const NearestPoint near = bvh.nearest(p);
        double expected = std::numeric_limits<double>::infinity();
        for (const TriangleBvh& single : singles)
            expected = std::min(expected, single.nearest(p).distance);
        EXPECT_NEAR(near.distance, expected, tight);
        EXPECT_NEAR((near.point - p).norm(), near.distance, tight);
        // Within a radius below the distance there is nothing.
        EXPECT_EQ(bvh.nearest(p, 0.5 * expected).triangle, -1);
    }
    // Analytic: a triangle's closest point to a point above its interior is the foot.
    const TriangleBvh one(as_positions({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}), {{0, 1, 2}});
    const NearestPoint foot = one.nearest({0.5, 0.5, 3});
    EXPECT_NEAR((foot.point - Vec3(0.5, 0.5, 0)).norm(), 0.0, tight);
    EXPECT_NEAR(foot.distance, 3.0, tight);
    EXPECT_NEAR(one.nearest({3, 3, 0}).distance, std::sqrt(2.0) * 2.0, tight);  // to the hypotenuse
}

TEST(TriangleBvh, SegmentTestsMatchBruteForce)
{
    const TriangleSoup soup = random_soup(300, 0.1, 41);
    const TriangleBvh bvh(soup.vertices, soup.triangles);
    const std::vector<Vec3> from = random_points(200, 42), to = random_points(200, 43);
    int hits = 0;
    for (int k = 0; k < 200; ++k)
    {
        bool expected = false;
        for (int t = 0; t < 300 && !expected; ++t)
        {
            const auto c = bvh.corners(t);
            expected = segment_intersects_triangle(from[k], to[k], c[0], c[1], c[2]);
        }
        EXPECT_EQ(bvh.intersects_segment(from[k], to[k]), expected) << k;
        hits += expected;
    }
    EXPECT_GT(hits, 20);
}

TEST(WindingNumber, AnalyticSolidAngles)
{
    // The octant triangle covers 1/8 of the sphere seen from the origin; reversed, it is negative.
    EXPECT_NEAR(solid_angle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, Vec3::Zero()), 4.0 * pi / 8.0, tight);
    EXPECT_NEAR(solid_angle({1, 0, 0}, {0, 0, 1}, {0, 1, 0}, Vec3::Zero()), -4.0 * pi / 8.0, tight);
    EXPECT_EQ(solid_angle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}), 0.0);  // from a corner
}

TEST(WindingNumber, InsideAndOutsideOfClosedSurfaces)
{
    const Mesh sphere = make_icosphere(2);
    EXPECT_NEAR(winding_number(sphere, Vec3::Zero()), 1.0, winding_tol);
    EXPECT_NEAR(winding_number(sphere, {0.3, -0.2, 0.5}), 1.0, winding_tol);
    EXPECT_NEAR(winding_number(sphere, {1.5, 0, 0}), 0.0, winding_tol);
    EXPECT_NEAR(winding_number(sphere, {0, 7, -3}), 0.0, winding_tol);
    // The unit cube [0, 1] × [−½, ½]²: its centre sees each of the six faces as 4π/6.
    const Mesh cube = make_bar(1.0, 1.0, 2, 2).mesh;
    ASSERT_EQ(cube.n_faces(), 12u);
    EXPECT_NEAR(winding_number(cube, {0.5, 0, 0}), 1.0, tight);
    EXPECT_NEAR(winding_number(cube, {0.9, 0.4, -0.3}), 1.0, tight);
    EXPECT_NEAR(winding_number(cube, {1.5, 0, 0}), 0.0, tight);
    // Inward-facing: −1 inside.
    Mesh flipped;
    for (const auto v : cube.vertices())
        flipped.add_vertex(cube.point(v));
    for (const Triangle& t : triangles_of(cube))
        flipped.add_face(Mesh::VertexHandle(t[0]), Mesh::VertexHandle(t[2]), Mesh::VertexHandle(t[1]));
    EXPECT_NEAR(winding_number(flipped, {0.5, 0, 0}), -1.0, tight);
}

TEST(TriangleBvh, LineCrossingsGiveTheWindingNumber)
{
    // The bar's vertices lie on the lines y, z ∈ {−½, −¼, 0, ¼, ½}: lines through its edges and
    // vertices test the tie rule, random lines the general case.
    const Mesh bar = make_bar(4.0, 1.0, 9, 5).mesh;
    const Positions x = positions(bar);
    const std::vector<Triangle> triangles = triangles_of(bar);
    const TriangleBvh bvh(x, triangles);
    std::vector<std::array<double, 2>> lines;
    for (double y : {-0.25, 0.0, 0.25})
        for (double z : {-0.25, 0.0, 0.25, 0.1})
            lines.push_back({y, z});
    for (const Vec3& p : random_points(20, 51, 0.7))
        lines.push_back({p.y(), p.z()});
    for (const auto& [y, z] : lines)
    {
        const std::vector<LineCrossing> crossings = bvh.x_line_crossings(y, z);
        EXPECT_TRUE(std::is_sorted(crossings.begin(), crossings.end(),
                                   [](const LineCrossing& a, const LineCrossing& b) { return a.x < b.x; }));
        int total = 0;
        for (const LineCrossing& c : crossings)
            total += c.sign;
        EXPECT_EQ(total, 0) << "a closed surface: as many ways in as out, at " << y << ", " << z;
        for (double px : {-1.0, 0.3, 1.9, 3.7, 5.0})
        {
            int winding = 0;
            for (const LineCrossing& c : crossings)
                winding += c.x > px ? c.sign : 0;
            EXPECT_NEAR(winding, winding_number(x, triangles, {px, y, z}), winding_tol) << px << ' ' << y << ' ' << z;
        }
    }
}

TEST(PointTree, NearestAndWithinMatchBruteForce)
{
    const std::vector<Vec3> points = random_points(500, 61);
    const PointTree tree(as_positions(points));
    std::vector<int> found;
    for (const Vec3& q : random_points(100, 62, 1.2))
    {
        int best = 0;
        for (int i = 1; i < 500; ++i)
            if ((points[i] - q).squaredNorm() < (points[best] - q).squaredNorm())
                best = i;
        EXPECT_EQ(tree.nearest(q), best);
        tree.within(q, 0.3, found);
        std::vector<int> expected;
        for (int i = 0; i < 500; ++i)
            if ((points[i] - q).norm() <= 0.3)
                expected.push_back(i);
        EXPECT_EQ(found, expected);
    }
    EXPECT_EQ(PointTree().nearest(Vec3::Zero()), -1);
    PointTree().within(Vec3::Zero(), 1.0, found);
    EXPECT_TRUE(found.empty());
}

// The integer points of [0, 4]³, then copies of every seventh: squared distances between them
// and the half-integer points are exact in double, so ties are exact.
Positions grid_with_copies()
{
    std::vector<Vec3> points;
    for (int x = 0; x <= 4; ++x)
        for (int y = 0; y <= 4; ++y)
            for (int z = 0; z <= 4; ++z)
                points.emplace_back(x, y, z);
    const std::size_t n = points.size();
    for (std::size_t i = 0; i < n; i += 7)
        points.push_back(points[i]);
    return as_positions(points);
}

TEST(PointTree, TiesGoToTheLowestIndexWhateverTheHint)
{
    const Positions points = grid_with_copies();
    const PointTree tree(points);
    const int last = static_cast<int>(points.rows()) - 1;
    for (const Vec3& q : {Vec3(0.5, 0.5, 0.5), Vec3(2.5, 1.5, 3.5), Vec3(2, 2, 0.5), Vec3(4, 4, 4), Vec3(7, 0, 0),
                          Vec3(3, 3, 3), Vec3(0, 0, 0), Vec3(1.5, 1.5, 1.5)})
    {
        int expected = 0;
        for (int i = 1; i <= last; ++i)
            if ((points.row(i).transpose() - q).squaredNorm() < (points.row(expected).transpose() - q).squaredNorm())
                expected = i;
        for (const int hint : {-1, 0, 62, last})
            EXPECT_EQ(tree.nearest(q, hint), expected) << q.transpose() << " hint " << hint;
    }
}

TEST(PointTree, WithinIsTheClosedBallInIncreasingOrder)
{
    const Positions points = grid_with_copies();
    const PointTree tree(points);
    std::vector<int> found;
    for (const Vec3& q : {Vec3(2, 2, 2), Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5), Vec3(4, 2, 1)})
        for (const double radius : {0.0, 1.0, std::sqrt(0.75), 1.5})
        {
            tree.within(q, radius, found);
            std::vector<int> expected;
            for (int i = 0; i < points.rows(); ++i)
                if ((points.row(i).transpose() - q).squaredNorm() <= radius * radius)
                    expected.push_back(i);
            EXPECT_EQ(found, expected) << q.transpose() << " radius " << radius;
        }
}

}  // namespace
}  // namespace lapdeform
