#include "test_printers.h"

#include <lapdeform/errors.h>
#include <lapdeform/transform.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace lapdeform {
namespace {

constexpr double kRoundoff = 1e-12;

Mat3 rotation(const Vec3& axis, double degrees)
{
    return Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

double max_abs(const Mat3& A) { return A.cwiseAbs().maxCoeff(); }

TEST(HandleTransform, RotationAboutPivotThenTranslation)
{
    const auto t = HandleTransform::rotation({0, 0, 1}, 90, {1, 0, 0}, {0, 0, 2});
    // (2, 0, 0) is 1 from the pivot along x; a quarter turn about z puts it at (1, 1, 0), then +2z.
    EXPECT_LT((t.apply({2, 0, 0}) - Vec3(1, 1, 2)).norm(), kRoundoff);
    EXPECT_LT((t.apply({1, 0, 0}) - Vec3(1, 0, 2)).norm(), kRoundoff);  // the pivot only translates
}

TEST(HandleTransform, ZeroAxisIsInvalidInput)
{
    EXPECT_THROW(HandleTransform::rotation({0, 0, 0}, 15), InvalidInput);
}

TEST(Polar, RecoversRotationAndStretch)
{
    const Mat3 R = rotation({1, 2, 3}, 40);
    Mat3 S;
    S << 2.0, 0.3, 0.0, 0.3, 1.5, 0.1, 0.0, 0.1, 0.8;
    const auto polar = polar_decomposition(R * S);
    EXPECT_LT(max_abs(polar.rotation - R), kRoundoff);
    EXPECT_LT(max_abs(polar.stretch - S), kRoundoff);
    EXPECT_NEAR(polar.rotation.determinant(), 1.0, kRoundoff);
}

class EveryInterpolation : public ::testing::TestWithParam<Interpolation>
{
};

TEST_P(EveryInterpolation, IdentityAtZeroAndTheMapAtOne)
{
    const Mat3 A = rotation({0.2, 1, -0.4}, 70) * Vec3(1.2, 1.2, 1.2).asDiagonal();
    EXPECT_LT(max_abs(blend_linear(A, 0.0, GetParam()) - Mat3::Identity()), kRoundoff);
    EXPECT_LT(max_abs(blend_linear(A, 1.0, GetParam()) - A), kRoundoff);
}

TEST_P(EveryInterpolation, PropagateMatchesBlendPerVertex)
{
    const Mat3 A = rotation({1, 0, 0}, 30);
    const std::vector<double> s{0.0, 0.25, 0.5, 1.0};
    const auto T = propagate(A, s, GetParam());
    ASSERT_EQ(T.size(), s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
        EXPECT_LT(max_abs(T[i] - blend_linear(A, s[i], GetParam())), kRoundoff);
}

INSTANTIATE_TEST_SUITE_P(Transform, EveryInterpolation,
                         ::testing::Values(Interpolation::MatrixBlend, Interpolation::Slerp));

TEST(Slerp, HalfwayIsHalfTheAngleAndStaysARotation)
{
    const Mat3 A = rotation({0, 1, 0}, 90);
    const Mat3 half = blend_linear(A, 0.5, Interpolation::Slerp);
    EXPECT_LT(max_abs(half - rotation({0, 1, 0}, 45)), kRoundoff);
    EXPECT_NEAR(half.determinant(), 1.0, kRoundoff);
}

TEST(Slerp, ScaleIsBlendedLinearly)
{
    const Mat3 A = rotation({0, 0, 1}, 60) * 3.0;
    const Mat3 half = blend_linear(A, 0.5, Interpolation::Slerp);
    EXPECT_LT(max_abs(half - rotation({0, 0, 1}, 30) * 2.0), kRoundoff);
}

TEST(MatrixBlend, ShrinksWhereRotationIsPartial)
{
    // The report's blend of a 90° rotation at s = ½ scales the rotated plane by cos 45°: the
    // detail loss the paper's interpolation avoids.
    const Mat3 A = rotation({0, 0, 1}, 90);
    const Mat3 half = blend_linear(A, 0.5, Interpolation::MatrixBlend);
    EXPECT_NEAR(half.determinant(), 0.5, kRoundoff);
    EXPECT_NEAR((half * Vec3::UnitX()).norm(), std::sqrt(0.5), kRoundoff);
}

TEST(PartialTransform, InterpolatesRotationAndTranslation)
{
    const auto full = HandleTransform::rotation({1, 0, 0}, 60, {0, 1, 0}, {4, 0, 0});
    const auto half = partial_transform(full, 0.5, Interpolation::Slerp);
    EXPECT_LT(max_abs(half.linear - rotation({1, 0, 0}, 30)), kRoundoff);
    EXPECT_LT((half.translation - Vec3(2, 0, 0)).norm(), kRoundoff);
    EXPECT_EQ(half.pivot, full.pivot);
    const auto none = partial_transform(full, 0.0, Interpolation::Slerp);
    EXPECT_LT((none.apply({3, -1, 2}) - Vec3(3, -1, 2)).norm(), kRoundoff);
}

}  // namespace
}  // namespace lapdeform
