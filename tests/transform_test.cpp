#include "test_meshes.h"
#include "test_printers.h"

#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>
#include <lapdeform/metrics.h>
#include <lapdeform/transform.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lapdeform {
namespace {

constexpr double kRoundoff = 1e-12;
constexpr double kFitted = 1e-10;  // a rotation fitted by SVD to exactly rotated edge vectors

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

Mat3 random_rotation(std::mt19937& rng)
{
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    return rotation(Vec3(normal(rng), normal(rng), normal(rng)), angle(rng));
}

TEST(ProcrustesRotation, MaximisesTheTraceOverRotations)
{
    // R maximises tr(R S) over SO(3): no other rotation does better.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> entry(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial)
    {
        Mat3 S;
        for (int k = 0; k < 9; ++k)
            S(k / 3, k % 3) = entry(rng);
        const Mat3 R = procrustes_rotation(S);
        EXPECT_NEAR(R.determinant(), 1.0, kRoundoff);
        EXPECT_LT(max_abs(R.transpose() * R - Mat3::Identity()), kRoundoff);
        for (int k = 0; k < 50; ++k)
            EXPECT_LE((random_rotation(rng) * S).trace(), (R * S).trace() + kRoundoff);
    }
}

TEST(ProcrustesRotation, CorrectsAReflectionAlongTheWeakestDirection)
{
    // S = diag(3, 2, −1): V Uᵀ would be the reflection diag(1, 1, −1); the rotation that best
    // fits is the identity (tr = 4; turning either strong direction over costs more).
    const Mat3 R = procrustes_rotation(Vec3(3.0, 2.0, -1.0).asDiagonal());
    EXPECT_LT(max_abs(R - Mat3::Identity()), kRoundoff);
}

TEST(FitRotations, RecoverAnExactRotationOfARandomPointSet)
{
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> coordinate(-1.0, 1.0), weight(0.1, 2.0);
    std::uniform_int_distribution<int> other(0, 39);
    constexpr int kPoints = 40;
    Positions P(kPoints, 3);
    for (int i = 0; i < kPoints; ++i)
        P.row(i) << coordinate(rng), coordinate(rng), coordinate(rng);
    // Five random neighbours each, random positive weights, and a negative one that must not
    // count; point 0 has only the negative one and point 1 none: both get I.
    std::vector<Eigen::Triplet<double>> entries;
    for (int i = 2; i < kPoints; ++i)
    {
        for (int k = 0; k < 5; ++k)
        {
            const int j = other(rng);
            if (j != i)
                entries.emplace_back(i, j, weight(rng));
        }
        entries.emplace_back(i, (i + 1) % kPoints, -weight(rng));
    }
    entries.emplace_back(0, 5, -1.0);
    RotationWeights W(kPoints, kPoints);
    W.setFromTriplets(entries.begin(), entries.end());

    const Mat3 R = random_rotation(rng);
    const Vec3 t(0.5, -3.0, 2.0);
    const Positions X = (P * R.transpose()).rowwise() + t.transpose();
    const std::vector<Mat3> fitted = fit_rotations(W, P, X);
    ASSERT_EQ(fitted.size(), static_cast<std::size_t>(kPoints));
    EXPECT_LT(max_abs(fitted[0] - Mat3::Identity()), kRoundoff);
    EXPECT_LT(max_abs(fitted[1] - Mat3::Identity()), kRoundoff);
    for (int i = 2; i < kPoints; ++i)
        EXPECT_LT(max_abs(fitted[i] - R), kFitted) << "point " << i;
}

TEST(FitRotations, WithTheReferenceWeightsAreTheArapRotations)
{
    // metrics.h's ARAP rotations are this fit with the clamped cotangent weights.
    const Mesh mesh = make_icosphere(2);
    const Positions P = positions(mesh);
    Positions X = P;
    for (Eigen::Index i = 0; i < X.rows(); ++i)  // a twist about z with a bulge: no rigid motion
    {
        const double a = 1.5 * P(i, 2);
        X.row(i) << std::cos(a) * P(i, 0) - std::sin(a) * P(i, 1),
            std::sin(a) * P(i, 0) + std::cos(a) * P(i, 1), P(i, 2) * (1.0 + 0.3 * P(i, 0));
    }
    LaplacianOptions reference;
    reference.weighting = Weighting::Cotangent;
    reference.normalization = Normalization::None;
    reference.clamp_negative = true;
    const RotationWeights W = -laplacian_matrix(mesh, reference).L;
    const std::vector<Mat3> fitted = fit_rotations(W, P, X);
    const std::vector<Mat3> arap = arap_rotations(mesh, X);
    ASSERT_EQ(fitted.size(), arap.size());
    for (std::size_t i = 0; i < arap.size(); ++i)
        EXPECT_LT(max_abs(fitted[i] - arap[i]), kRoundoff) << "vertex " << i;
}

TEST(FitRotations, SizesThatDoNotMatchAreInvalidInput)
{
    const RotationWeights W(3, 3);
    EXPECT_THROW(fit_rotations(W, Positions::Zero(3, 3), Positions::Zero(2, 3)), InvalidInput);
    EXPECT_THROW(fit_rotations(RotationWeights(3, 2), Positions::Zero(3, 3), Positions::Zero(3, 3)),
                 InvalidInput);
}

}  // namespace
}  // namespace lapdeform
