// The volume constraint's root finder (lib/src/detail/cubic.h): known roots of cubics, the
// cases where Newton's method alone fails, and the cubics with no real root.
#include "detail/cubic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace lapdeform::detail {
namespace {

constexpr double kRootTolerance = 1e-14;  // absolute: about 45 ulps of a root near 1
constexpr double kResidualUlps = 64.0;    // a root's residual, in ulps of the cubic's terms

// The cubic c₃ (μ − r₁)(μ − r₂)(μ − r₃).
Eigen::Vector4d from_roots(double r1, double r2, double r3, double c3 = 1.0)
{
    return c3 * Eigen::Vector4d(-r1 * r2 * r3, r1 * r2 + r2 * r3 + r1 * r3, -(r1 + r2 + r3), 1.0);
}

double value(const Eigen::Vector4d& c, double mu)
{
    return ((c[3] * mu + c[2]) * mu + c[1]) * mu + c[0];
}

TEST(CubicRoot, FindsTheRootNearTheStart)
{
    const Eigen::Vector4d c = from_roots(1.0, 2.0, 3.0);
    EXPECT_NEAR(cubic_root(c, 0.9), 1.0, kRootTolerance);
    EXPECT_NEAR(cubic_root(c, 2.1), 2.0, kRootTolerance);
    EXPECT_NEAR(cubic_root(c, 3.2), 3.0, kRootTolerance);
    EXPECT_EQ(cubic_root(c, 2.0), 2.0);  // a start on the root stays there
}

TEST(CubicRoot, RandomCubicsGiveARoot)
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> coefficient(-10.0, 10.0), start(-3.0, 3.0);
    for (int k = 0; k < 200; ++k)
    {
        const Eigen::Vector4d c(coefficient(rng), coefficient(rng), coefficient(rng),
                                coefficient(rng));
        const double mu = cubic_root(c, start(rng));
        ASSERT_TRUE(std::isfinite(mu)) << "cubic " << k;
        const double size = std::abs(c[0]) + std::abs(c[1] * mu) + std::abs(c[2] * mu * mu) +
                            std::abs(c[3] * mu * mu * mu);
        EXPECT_LE(std::abs(value(c, mu)), kResidualUlps * std::numeric_limits<double>::epsilon() * size)
            << "cubic " << k;
    }
}

TEST(CubicRoot, WhereNewtonCyclesTheBracketFindsTheRoot)
{
    // μ³ − 2μ + 2 from 0: Newton goes 0 → 1 → 0 → ... for ever. Its one real root is
    // −(1 + √(19/27))^(1/3) − (1 − √(19/27))^(1/3) by Cardano's formula, about −1.7693.
    const Eigen::Vector4d c(2.0, -2.0, 0.0, 1.0);
    const double s = std::sqrt(19.0 / 27.0);
    const double root = -std::cbrt(1.0 + s) - std::cbrt(1.0 - s);
    EXPECT_NEAR(cubic_root(c, 0.0), root, 4 * kRootTolerance);
}

TEST(CubicRoot, ATripleRootIsReached)
{
    // Newton converges only linearly to (μ − 1)³, and the root is only defined to the cube root
    // of its terms' round-off: the search stops at |(μ − 1)³| ≤ 8ε · 8 (8 ulps of the terms'
    // sizes, which add up to 8 near μ = 1), that is |μ − 1| ≤ 2.4e-5.
    constexpr double kTripleRoot = 3e-5;
    EXPECT_NEAR(cubic_root(from_roots(1.0, 1.0, 1.0), 0.0), 1.0, kTripleRoot);
}

TEST(CubicRoot, LowerDegreesAndTheirMissingRoots)
{
    EXPECT_NEAR(cubic_root(Eigen::Vector4d(-3.0, 2.0, 0.0, 0.0), 0.0), 1.5, kRootTolerance);  // linear
    EXPECT_NEAR(cubic_root(Eigen::Vector4d(-4.0, 0.0, 1.0, 0.0), 1.0), 2.0, kRootTolerance);  // μ² = 4
    EXPECT_TRUE(std::isnan(cubic_root(Eigen::Vector4d(1.0, 0.0, 1.0, 0.0), 0.5)));     // μ² = −1
    EXPECT_TRUE(std::isnan(cubic_root(Eigen::Vector4d(1.0, 0.0, 0.0, 0.0), 0.0)));     // 1 = 0
    EXPECT_TRUE(std::isnan(cubic_root(Eigen::Vector4d(NAN, 1.0, 0.0, 0.0), 0.0)));
}

}  // namespace
}  // namespace lapdeform::detail
