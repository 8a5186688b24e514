#include "test_printers.h"

#include <lapdeform/errors.h>
#include <lapdeform/transform.h>

#include <gtest/gtest.h>

#include <cmath>

namespace lapdeform {
namespace {

constexpr double kRoundoff = 1e-12;

Mat3 rotation(const Vec3& axis, double degrees)
{
    return Eigen::AngleAxisd(degrees * EIGEN_PI / 180.0, axis.normalized()).toRotationMatrix();
}

double max_abs(const Mat3& A) { return A.cwiseAbs().maxCoeff(); }

TEST(HandleTransform, RotationAboutPivotThenTranslation)
{
    const auto t = HandleTransform::rotation_about({0, 0, 1}, 90, {1, 0, 0}, {0, 0, 2});
    // (2, 0, 0) is 1 from the pivot along x; a quarter turn about z puts it at (1, 1, 0), then +2z.
    EXPECT_LT((t.apply({2, 0, 0}) - Vec3(1, 1, 2)).norm(), kRoundoff);
    EXPECT_LT((t.apply({1, 0, 0}) - Vec3(1, 0, 2)).norm(), kRoundoff);  // the pivot only translates
}

TEST(HandleTransform, BadAxisOrReflectionIsInvalidInput)
{
    EXPECT_THROW(HandleTransform::rotation_about({0, 0, 0}, 15), InvalidInput);
    EXPECT_THROW(HandleTransform::rotation_about({1, 0, 0}, std::nan("")), InvalidInput);
    EXPECT_THROW(HandleTransform::from_linear(Vec3(-1, 1, 1).asDiagonal()), InvalidInput);
    EXPECT_THROW(HandleTransform::from_linear(Mat3::Zero()), InvalidInput);
    // A huge axis is still a direction.
    EXPECT_LT(max_abs(HandleTransform::rotation_about({1e200, 0, 0}, 30).linear() - rotation({1, 0, 0}, 30)),
              kRoundoff);
}

TEST(HandleTransform, FromLinearRecoversRotationAndStretch)
{
    const Mat3 R = rotation({1, 2, 3}, 40);
    Mat3 S;
    S << 2.0, 0.3, 0.0, 0.3, 1.5, 0.1, 0.0, 0.1, 0.8;
    const auto t = HandleTransform::from_linear(R * S);
    EXPECT_LT(max_abs(t.rotation.toRotationMatrix() - R), kRoundoff);
    EXPECT_LT(max_abs(t.stretch - S), kRoundoff);
    EXPECT_LT(max_abs(t.linear() - R * S), kRoundoff);
}

class EveryInterpolation : public ::testing::TestWithParam<Interpolation>
{
};

TEST_P(EveryInterpolation, IdentityAtZeroAndTheMapAtOne)
{
    HandleTransform t = HandleTransform::rotation_about({0.2, 1, -0.4}, 70);
    t.stretch = Vec3(1.2, 0.9, 1.1).asDiagonal();
    const LinearBlend blend(t, GetParam());
    EXPECT_LT(max_abs(blend(0.0) - Mat3::Identity()), kRoundoff);
    EXPECT_LT(max_abs(blend(1.0) - t.linear()), kRoundoff);
}

TEST_P(EveryInterpolation, EndsAreTheLimitsOfTheInterior)
{
    // The blend returns I and A at s = 0 and 1 without evaluating its formula: the formula's
    // values just inside must approach them (T is smooth in s, so within |Δs|·‖T'‖).
    HandleTransform t = HandleTransform::rotation_about({0.2, 1, -0.4}, 250);
    t.stretch = Vec3(1.2, 0.9, 1.1).asDiagonal();
    const LinearBlend blend(t, GetParam());
    const double ds = 1e-9;
    const double slope_bound = 10.0;  // ‖T'(s)‖ ≤ θ·‖S‖ + ‖S − I‖ < 10 for this transform
    EXPECT_LT(max_abs(blend(ds) - blend(0.0)), slope_bound * ds);
    EXPECT_LT(max_abs(blend(1.0 - ds) - blend(1.0)), slope_bound * ds);
    EXPECT_EQ(blend(0.0), Mat3::Identity());
    EXPECT_EQ(blend(1.0), t.linear());
}

TEST_P(EveryInterpolation, PropagateMatchesTheBlendPerVertex)
{
    const auto t = HandleTransform::rotation_about({1, 0, 0}, 30);
    const std::vector<double> s{0.0, 0.25, 0.5, 1.0};
    const auto T = propagate(t, s, GetParam());
    ASSERT_EQ(T.size(), s.size());
    const LinearBlend blend(t, GetParam());
    for (std::size_t i = 0; i < s.size(); ++i)
        EXPECT_LT(max_abs(T[i] - blend(s[i])), kRoundoff);
}

INSTANTIATE_TEST_SUITE_P(Transform, EveryInterpolation,
                         ::testing::Values(Interpolation::MatrixBlend, Interpolation::Slerp));

TEST(Slerp, HalfwayIsHalfTheAngleAndStaysARotation)
{
    const LinearBlend blend(HandleTransform::rotation_about({0, 1, 0}, 90), Interpolation::Slerp);
    EXPECT_LT(max_abs(blend(0.5) - rotation({0, 1, 0}, 45)), kRoundoff);
    EXPECT_NEAR(blend(0.5).determinant(), 1.0, kRoundoff);
}

TEST(Slerp, TurnsBeyondHalfARevolutionKeepTheirDirection)
{
    // Half of 190° about +z is 95° about +z (not 85° about −z); half a whole turn is 180°.
    const LinearBlend most(HandleTransform::rotation_about({0, 0, 1}, 190), Interpolation::Slerp);
    EXPECT_LT(max_abs(most(0.5) - rotation({0, 0, 1}, 95)), kRoundoff);
    const LinearBlend whole(HandleTransform::rotation_about({0, 0, 1}, 360), Interpolation::Slerp);
    EXPECT_LT(max_abs(whole(0.5) - rotation({0, 0, 1}, 180)), kRoundoff);
    EXPECT_LT(max_abs(whole(1.0) - Mat3::Identity()), kRoundoff);
}

TEST(Slerp, StretchIsBlendedLinearly)
{
    HandleTransform t = HandleTransform::rotation_about({0, 0, 1}, 60);
    t.stretch = 3.0 * Mat3::Identity();
    const LinearBlend blend(t, Interpolation::Slerp);
    EXPECT_LT(max_abs(blend(0.5) - rotation({0, 0, 1}, 30) * 2.0), kRoundoff);
}

TEST(MatrixBlend, ShrinksWhereRotationIsPartial)
{
    // The report's blend of a 90° rotation at s = ½ scales the rotated plane by cos 45°: the
    // detail loss the paper's interpolation avoids.
    const LinearBlend blend(HandleTransform::rotation_about({0, 0, 1}, 90), Interpolation::MatrixBlend);
    EXPECT_NEAR(blend(0.5).determinant(), 0.5, kRoundoff);
    EXPECT_NEAR((blend(0.5) * Vec3::UnitX()).norm(), std::sqrt(0.5), kRoundoff);
}

TEST(PartialTransform, IsTheFractionOfTheAngleAndTranslation)
{
    const auto full = HandleTransform::rotation_about({1, 0, 0}, 250, {0, 1, 0}, {4, 0, 0});
    const auto half = partial_transform(full, 0.5);
    const auto direct = HandleTransform::rotation_about({1, 0, 0}, 125, {0, 1, 0}, {2, 0, 0});
    for (const Vec3& p : {Vec3(3, -1, 2), Vec3(0, 5, 1)})
        EXPECT_LT((half.apply(p) - direct.apply(p)).norm(), kRoundoff);
    const auto none = partial_transform(full, 0.0);
    EXPECT_LT((none.apply({3, -1, 2}) - Vec3(3, -1, 2)).norm(), kRoundoff);
}

}  // namespace
}  // namespace lapdeform
