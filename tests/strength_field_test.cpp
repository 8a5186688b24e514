#include "test_meshes.h"

#include "test_printers.h"

#include <lapdeform/errors.h>
#include <lapdeform/strength_field.h>

#include <gtest/gtest.h>

#include <cmath>

namespace lapdeform {
namespace {

constexpr double kRoundoff = 1e-12;
constexpr double kInf = std::numeric_limits<double>::infinity();

int grid_index(int i, int j, int nx) { return j * (nx + 1) + i; }

TEST(BfsHops, OneRing)
{
    const Mesh mesh = test::one_ring(7);
    const auto centre = bfs_hops(mesh, {0});
    EXPECT_EQ(centre[0], 0.0);
    for (int k = 1; k <= 7; ++k)
        EXPECT_EQ(centre[k], 1.0);
    const auto rim = bfs_hops(mesh, {1});
    EXPECT_EQ(rim[0], 1.0);
    EXPECT_EQ(rim[2], 1.0);
    EXPECT_EQ(rim[7], 1.0);
    EXPECT_EQ(rim[4], 2.0);
}

TEST(BfsHops, GridRowAndColumnFromCorner)
{
    const int nx = 6, ny = 4;
    const Mesh grid = make_grid(nx, ny);
    const auto d = bfs_hops(grid, {grid_index(0, 0, nx)});
    for (int i = 0; i <= nx; ++i)
        EXPECT_EQ(d[grid_index(i, 0, nx)], i);
    for (int j = 0; j <= ny; ++j)
        EXPECT_EQ(d[grid_index(0, j, nx)], j);
    // With one diagonal per quad, the hop count to (i, j) is max(i, j) or i + j depending on
    // its direction; either way it lies between the two.
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
        {
            EXPECT_GE(d[grid_index(i, j, nx)], std::max(i, j));
            EXPECT_LE(d[grid_index(i, j, nx)], i + j);
        }
}

TEST(BfsHops, LimitLeavesFartherVerticesInfinite)
{
    const int nx = 6;
    const Mesh grid = make_grid(nx, 1);
    const auto d = bfs_hops(grid, {grid_index(0, 0, nx)}, 2.0);
    EXPECT_EQ(d[grid_index(2, 0, nx)], 2.0);
    EXPECT_EQ(d[grid_index(3, 0, nx)], kInf);
}

TEST(Dijkstra, ExactAlongGridLinesAndNeverBelowEuclidean)
{
    const int nx = 8, ny = 6;
    const double h = 0.25;
    const Mesh grid = make_grid(nx, ny, h);
    const int seed = grid_index(0, 0, nx);
    const auto d = dijkstra_distances(grid, {seed});
    for (int i = 0; i <= nx; ++i)
        EXPECT_NEAR(d[grid_index(i, 0, nx)], i * h, kRoundoff);
    for (int j = 0; j <= ny; ++j)
        EXPECT_NEAR(d[grid_index(0, j, nx)], j * h, kRoundoff);

    Mesh bumpy = make_icosphere(3);
    test::jitter(bumpy, 0.02, 3);
    const auto g = dijkstra_distances(bumpy, {0, 17});
    for (auto v : bumpy.vertices())
    {
        const double euclid = std::min((point(bumpy, v) - point(bumpy, Mesh::VertexHandle(0))).norm(),
                                       (point(bumpy, v) - point(bumpy, Mesh::VertexHandle(17))).norm());
        EXPECT_GE(g[v.idx()], euclid - kRoundoff) << "vertex " << v.idx();
    }
}

TEST(Dijkstra, SeedOutOfRangeIsInvalidInput)
{
    const Mesh mesh = test::right_triangle();
    EXPECT_THROW(dijkstra_distances(mesh, {3}), InvalidInput);
    EXPECT_THROW(bfs_hops(mesh, {-1}), InvalidInput);
}

class EveryFalloff : public ::testing::TestWithParam<FalloffKind>
{
};

TEST_P(EveryFalloff, EndpointsAndMonotone)
{
    Falloff f;
    f.kind = GetParam();
    constexpr double kSigmoidEnds = 1e-5;  // 1 − σ(−12) ≈ 1 − 6e−6
    const double tolerance = f.kind == FalloffKind::Sigmoid ? kSigmoidEnds : 0.0;
    EXPECT_NEAR(falloff(f, 0.0), 1.0, tolerance);
    if (f.kind != FalloffKind::None)
    {
        EXPECT_NEAR(falloff(f, 1.0), 0.0, tolerance);
    }
    double previous = falloff(f, 0.0);
    for (int k = 1; k <= 1000; ++k)
    {
        const double value = falloff(f, k / 1000.0);
        EXPECT_LE(value, previous) << "t = " << k / 1000.0;
        previous = value;
    }
}

INSTANTIATE_TEST_SUITE_P(StrengthField, EveryFalloff,
                         ::testing::Values(FalloffKind::Linear, FalloffKind::Sigmoid,
                                           FalloffKind::Smoothstep, FalloffKind::None));

TEST(Falloff, ReportSigmoidAtKnownDistances)
{
    Falloff f;
    f.kind = FalloffKind::Sigmoid;
    const auto one_minus_sigma = [](double x) { return 1.0 - 1.0 / (1.0 + std::exp(-x)); };
    EXPECT_NEAR(falloff(f, 0.0), one_minus_sigma(-12.0), kRoundoff);
    EXPECT_NEAR(falloff(f, 0.0), 0.999993855825398, kRoundoff);
    // Half strength at t = 12/56 ≈ 0.214: the report's transition centre.
    EXPECT_NEAR(falloff(f, 12.0 / 56.0), 0.5, kRoundoff);
    EXPECT_NEAR(falloff(f, 0.214), one_minus_sigma(56 * 0.214 - 12), kRoundoff);
    EXPECT_NEAR(falloff(f, 1.0), std::exp(-44.0), 1e-30);
    // 90 % and 10 % strength about 8 % of d_max apart: ln 81 / 56.
    const double t90 = (12.0 - std::log(9.0)) / 56.0, t10 = (12.0 + std::log(9.0)) / 56.0;
    EXPECT_NEAR(falloff(f, t90), 0.9, kRoundoff);
    EXPECT_NEAR(falloff(f, t10), 0.1, kRoundoff);
    EXPECT_NEAR(t10 - t90, 0.0785, 1e-4);
}

TEST(Falloff, SigmoidConstantsAreSettable)
{
    Falloff f{FalloffKind::Sigmoid, 10.0, 5.0};
    EXPECT_NEAR(falloff(f, 0.5), 0.5, kRoundoff);
}

TEST(Falloff, SmoothstepValues)
{
    Falloff f{FalloffKind::Smoothstep};
    EXPECT_NEAR(falloff(f, 0.5), 0.5, kRoundoff);
    EXPECT_NEAR(falloff(f, 0.25), 1.0 - (3 * 0.0625 - 2 * 0.015625), kRoundoff);
}

TEST(StrengthField, LinearHopsOnAGridRow)
{
    const int nx = 10;
    const Mesh strip = make_grid(nx, 1);
    StrengthOptions o;
    o.distance = DistanceKind::Hops;
    o.falloff.kind = FalloffKind::Linear;
    const auto field = strength_field(strip, {grid_index(0, 0, nx), grid_index(0, 1, nx)}, o);
    EXPECT_EQ(field.max_distance, nx);
    for (int i = 0; i <= nx; ++i)
        EXPECT_NEAR(field.strength[grid_index(i, 0, nx)], 1.0 - double(i) / nx, kRoundoff);
    EXPECT_EQ(field.unreachable, 0);
}

TEST(StrengthField, UnreachableVerticesGetZero)
{
    // Two separate triangles.
    const Mesh mesh = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}},
                                      {{0, 1, 2}, {3, 4, 5}});
    StrengthOptions o;
    o.falloff.kind = FalloffKind::None;
    const auto field = strength_field(mesh, {0}, o);
    EXPECT_EQ(field.unreachable, 3);
    for (int i = 0; i < 3; ++i)
        EXPECT_EQ(field.strength[i], 1.0);
    for (int i = 3; i < 6; ++i)
    {
        EXPECT_EQ(field.strength[i], 0.0);
        EXPECT_EQ(field.distance[i], kInf);
    }
}

TEST(StrengthField, HandleEverywhereGivesFullStrength)
{
    const Mesh mesh = test::one_ring(5);
    VertexIndices all{0, 1, 2, 3, 4, 5};
    const auto field = strength_field(mesh, all);
    EXPECT_EQ(field.max_distance, 0.0);
    for (double s : field.strength)
        EXPECT_EQ(s, 1.0);
}

TEST(HarmonicField, LinearAcrossAStrip)
{
    // 1 on the left end, 0 on the right: the harmonic function is 1 − x / length.
    const int nx = 12, ny = 3;
    const Mesh strip = make_grid(nx, ny, 0.5);
    VertexIndices left, right;
    for (int j = 0; j <= ny; ++j)
    {
        left.push_back(grid_index(0, j, nx));
        right.push_back(grid_index(nx, j, nx));
    }
    const auto h = harmonic_field(strip, left, right);
    for (auto v : strip.vertices())
        EXPECT_NEAR(h[v.idx()], 1.0 - strip.point(v)[0] / (nx * 0.5), kRoundoff) << "vertex " << v.idx();
}

TEST(HarmonicField, MaximumPrincipleOnABumpySphere)
{
    Mesh sphere = make_icosphere(3);
    test::jitter(sphere, 0.03, 5);
    const auto h = harmonic_field(sphere, {0, 1, 2}, {100, 200, 300, 400});
    for (double value : h)
    {
        EXPECT_GE(value, 0.0);
        EXPECT_LE(value, 1.0);
    }
    EXPECT_EQ(h[0], 1.0);
    EXPECT_EQ(h[300], 0.0);
    // Interior values are strictly between: the field is not a step.
    EXPECT_GT(h[50], 0.0);
    EXPECT_LT(h[50], 1.0);
}

TEST(HarmonicField, UnreachablePartIsZeroAndOverlapIsInvalid)
{
    const Mesh mesh = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}},
                                      {{0, 1, 2}, {3, 4, 5}});
    const auto h = harmonic_field(mesh, {0}, {1});
    EXPECT_EQ(h[3], 0.0);
    EXPECT_THROW(harmonic_field(mesh, {0}, {0}), InvalidInput);
    EXPECT_THROW(harmonic_field(mesh, {}, {1}), InvalidInput);
}

TEST(StrengthField, HarmonicWithLinearFalloffIsTheHarmonicField)
{
    const int nx = 10;
    const Mesh strip = make_grid(nx, 2);
    const VertexIndices left{grid_index(0, 0, nx), grid_index(0, 1, nx), grid_index(0, 2, nx)};
    const VertexIndices right{grid_index(nx, 0, nx), grid_index(nx, 1, nx), grid_index(nx, 2, nx)};
    StrengthOptions o;
    o.distance = DistanceKind::Harmonic;
    o.falloff.kind = FalloffKind::Linear;
    const auto field = strength_field(strip, left, o, right);
    const auto h = harmonic_field(strip, left, right);
    for (std::size_t i = 0; i < h.size(); ++i)
        EXPECT_NEAR(field.strength[i], h[i], kRoundoff);
    // Without a fixed set the far region is the zero boundary: the far end gets 0.
    const auto far = strength_field(strip, left, o);
    EXPECT_EQ(far.strength[grid_index(nx, 1, nx)], 0.0);
    EXPECT_GT(far.strength[grid_index(nx / 2, 1, nx)], 0.0);
}

TEST(StrengthField, FixedSetGetsZeroStrength)
{
    // A strip with the handle on the left column and the fixed set on the right: t = d_H/(d_H + d_F)
    // is 0 and 1 there, and i/nx along the bottom row.
    const int nx = 8;
    const Mesh strip = make_grid(nx, 1);
    StrengthOptions o;
    o.falloff.kind = FalloffKind::Linear;
    for (DistanceKind d : {DistanceKind::Hops, DistanceKind::Geodesic})
    {
        o.distance = d;
        const auto field = strength_field(strip, {grid_index(0, 0, nx), grid_index(0, 1, nx)}, o,
                                          {grid_index(nx, 0, nx), grid_index(nx, 1, nx)});
        for (int i = 0; i <= nx; ++i)
            EXPECT_NEAR(field.strength[grid_index(i, 0, nx)], 1.0 - double(i) / nx, kRoundoff)
                << to_string(d) << " at column " << i;
    }
}

TEST(StrengthField, NonPositiveSigmoidSlopeIsInvalidInput)
{
    StrengthOptions o;
    o.falloff = {FalloffKind::Sigmoid, -56.0, 12.0};
    EXPECT_THROW(strength_field(test::one_ring(5), {0}, o), InvalidInput);
}

TEST(StrengthField, EmptyHandleIsInvalidInput)
{
    EXPECT_THROW(strength_field(test::one_ring(5), {}), InvalidInput);
}

}  // namespace
}  // namespace lapdeform
