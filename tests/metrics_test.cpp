#include "test_meshes.h"

#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

namespace lapdeform {
namespace {

constexpr double kExact = 1e-14;      // a few ulps of values of order 1
constexpr double kRoundoff = 1e-12;   // sums over a few thousand such values
constexpr double kRigid = 1e-10;      // what remains of 0 after rotating and fitting rotations
constexpr double kDegrees = 180.0 / M_PI;

// A rigid motion x ↦ R x + t.
struct RigidMotion
{
    Mat3 R;
    Vec3 t;

    Positions operator()(const Positions& x) const
    {
        return (x * R.transpose()).rowwise() + t.transpose();
    }
};

// A uniformly random rotation (a normalised Gaussian quaternion) and a translation of up to 5.
RigidMotion random_motion(unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> shift(-5.0, 5.0);
    Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
    q.normalize();
    return {q.toRotationMatrix(), Vec3(shift(rng), shift(rng), shift(rng))};
}

// Half a turn about x: every normal n becomes R n with n · R n < 0 for most triangles, yet
// nothing is turned over.
RigidMotion half_turn()
{
    return {Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix(), Vec3(1.0, -2.0, 3.0)};
}

std::string message_of(const std::function<void()>& f)
{
    try
    {
        f();
    }
    catch (const InvalidInput& e)
    {
        return e.what();
    }
    return "";
}

DeformationMetrics measure(const Mesh& rest, const Positions& deformed)
{
    return measure_deformation(rest, deformed, {}, Positions(0, 3));
}

TEST(Metrics, CornerAnglesOfTheRightIsoscelesTriangle)
{
    const auto angles = corner_angles({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_NEAR(angles[0], M_PI / 2, kExact);
    EXPECT_NEAR(angles[1], M_PI / 4, kExact);
    EXPECT_NEAR(angles[2], M_PI / 4, kExact);
}

TEST(Metrics, CornerAnglesNearZeroAndPiAreAccurate)
{
    // acos(u·v / ‖u‖‖v‖) would lose half the digits of a 1e-9 rad angle; atan2 keeps them.
    const double eps = 1e-9;
    const auto angles = corner_angles({0, 0, 0}, {1, 0, 0}, {1, eps, 0});
    EXPECT_NEAR(angles[0], std::atan(eps), 1e-6 * eps);
    EXPECT_NEAR(angles[1], M_PI / 2, kExact);
    EXPECT_NEAR(angles[0] + angles[1] + angles[2], M_PI, kExact);
}

TEST(Metrics, ClosedMeshesHaveNoBoundary)
{
    EXPECT_TRUE(is_closed(make_icosphere(1)));
    EXPECT_TRUE(is_closed(make_bar(4.0, 1.0, 5, 3).mesh));
    EXPECT_FALSE(is_closed(make_grid(3, 2)));
    EXPECT_FALSE(is_closed(test::right_triangle()));
    EXPECT_FALSE(is_closed(Mesh()));
}

TEST(Metrics, SignedVolumeOfABarIsLengthTimesWidthSquared)
{
    // make_bar documents its signed volume as length · width².
    EXPECT_NEAR(signed_volume(make_bar(10.0, 1.0, 20, 4).mesh), 10.0, 10.0 * kRoundoff);
    EXPECT_NEAR(signed_volume(make_bar(3.0, 0.5, 7, 5).mesh), 0.75, kRoundoff);
}

// The same closed mesh far from the origin: the volume is translation invariant, and measured
// about a point of the surface it keeps its digits (summed from the origin, products of
// coordinates of 2e3 cancel to 1.4e-8 of it, measured).
TEST(Metrics, SignedVolumeFarFromTheOriginKeepsItsDigits)
{
    constexpr double kFarRoundoff = 1e-11;  // doubles near 2e3 are 2.3e-13 apart
    const Mesh sphere = make_icosphere(3);
    const Eigen::RowVector3d offset(1e3, -2e3, 5e2);
    const Positions far = positions(sphere).rowwise() + offset;
    EXPECT_NEAR(signed_volume(sphere, far) / signed_volume(sphere), 1.0, kFarRoundoff);
}

// An open mesh keeps the value from the origin: a flat grid of area A at height z spans a cone
// of volume A·z/3 from the origin, wherever it lies in x and y.
TEST(Metrics, SignedVolumeOfAnOpenMeshIsTheConeFromTheOrigin)
{
    const Mesh grid = make_grid(4, 3, 0.5);  // area 2 × 1.5, normal +z
    for (const Eigen::RowVector3d& offset :
         {Eigen::RowVector3d(0, 0, 2), Eigen::RowVector3d(-7, 3, 2)})
    {
        const Positions lifted = positions(grid).rowwise() + offset;
        EXPECT_NEAR(signed_volume(grid, lifted), 3.0 * 2.0 / 3.0, kRoundoff);
    }
}

TEST(Metrics, RigidMotionDistortsNothing)
{
    const std::vector<std::pair<const char*, Mesh>> meshes{
        {"icosphere", make_icosphere(2)}, {"bar", make_bar(10.0, 1.0, 20, 4).mesh}};
    const std::vector<RigidMotion> motions{random_motion(1), random_motion(2), random_motion(3),
                                           half_turn()};
    for (const auto& [name, mesh] : meshes)
        for (std::size_t k = 0; k < motions.size(); ++k)
        {
            SCOPED_TRACE(std::string(name) + ", motion " + std::to_string(k));
            const Positions X = motions[k](positions(mesh));
            const auto m = measure(mesh, X);
            EXPECT_NEAR(m.detail_residual, 0.0, kRigid);
            ASSERT_TRUE(m.volume_ratio.has_value());
            EXPECT_NEAR(*m.volume_ratio, 1.0, kRigid);
            EXPECT_NEAR(m.edge_distortion_mean, 0.0, kRigid);
            EXPECT_NEAR(m.edge_distortion_max, 0.0, kRigid);
            EXPECT_NEAR(m.area_distortion_mean, 0.0, kRigid);
            EXPECT_NEAR(m.area_distortion_max, 0.0, kRigid);
            EXPECT_NEAR(m.angle_distortion_mean_degrees, 0.0, kRigid);
            EXPECT_NEAR(m.arap_energy, 0.0, kRigid);
            EXPECT_EQ(m.flipped_triangles, 0);
            EXPECT_EQ(m.collapsed_triangles, 0);
        }
}

TEST(Metrics, ArapRotationsOfARigidMotionAreItsRotation)
{
    const Mesh mesh = make_bar(10.0, 1.0, 20, 4).mesh;
    const RigidMotion motion = random_motion(4);
    for (const Mat3& R : arap_rotations(mesh, motion(positions(mesh))))
        EXPECT_LT((R - motion.R).norm(), kRigid);
}

TEST(Metrics, ArapEnergyAndDetailResidualIgnoreARigidMotionOfTheResult)
{
    Mesh mesh = make_icosphere(2);
    Mesh bumpy = mesh;
    test::jitter(bumpy, 0.05, 11);
    const Positions X = positions(bumpy);
    const Positions moved = random_motion(5)(X);

    const auto m = measure(mesh, X);
    const auto m_moved = measure(mesh, moved);
    ASSERT_GT(m.arap_energy, 1e-4);
    ASSERT_GT(m.detail_residual, 1e-2);
    EXPECT_NEAR(m_moved.arap_energy, m.arap_energy, kRigid * m.arap_energy);
    EXPECT_NEAR(m_moved.detail_residual, m.detail_residual, kRigid * m.detail_residual);
    EXPECT_NEAR(arap_energy(mesh, X), m.arap_energy, kExact * m.arap_energy);
}

TEST(Metrics, UniformScaleByTwo)
{
    const double k = 2.0;
    for (const Mesh& mesh : {make_icosphere(2), make_bar(10.0, 1.0, 20, 4).mesh})
    {
        const auto m = measure(mesh, k * positions(mesh));
        ASSERT_TRUE(m.volume_ratio.has_value());
        EXPECT_NEAR(*m.volume_ratio, k * k * k, kExact);
        // Doubling is exact in floating point, so every ratio is exactly k or k²; the means
        // only add the rounding of their sums.
        EXPECT_DOUBLE_EQ(m.area_distortion_max, 2.0 * std::log(k));
        EXPECT_NEAR(m.area_distortion_mean, 2.0 * std::log(k), kRoundoff);
        EXPECT_DOUBLE_EQ(m.edge_distortion_mean, k - 1.0);
        EXPECT_DOUBLE_EQ(m.edge_distortion_max, k - 1.0);
        EXPECT_NEAR(m.angle_distortion_mean_degrees, 0.0, kExact);
        // R_i = I, so E = Σ w ‖k e − e‖² / Σ w ‖e‖² = (k − 1)² and each δ'_i − δ_i = (k − 1) δ_i.
        EXPECT_NEAR(m.arap_energy, (k - 1.0) * (k - 1.0), kRoundoff);
        EXPECT_NEAR(m.detail_residual, k - 1.0, kRoundoff);
        EXPECT_EQ(m.flipped_triangles, 0);
    }
}

TEST(Metrics, RightTriangleMadeEquilateral)
{
    // Angles 90°, 45°, 45° become 60° each: |Δθ| = 30°, 15°, 15°, mean 20°.
    const Mesh rest = test::right_triangle();
    Positions X(3, 3);
    X << 0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0;
    const auto m = measure(rest, X);
    EXPECT_NEAR(m.angle_distortion_mean_degrees, 20.0, kExact * kDegrees);
    // Area 1/2 becomes √3/4; the hypotenuse √2 becomes 1, the legs keep length 1.
    EXPECT_NEAR(m.area_distortion_mean, std::abs(std::log(std::sqrt(3.0) / 2)), kExact);
    EXPECT_NEAR(m.area_distortion_max, m.area_distortion_mean, kExact);
    EXPECT_NEAR(m.edge_distortion_max, 1.0 - 1.0 / std::sqrt(2.0), kExact);
    EXPECT_NEAR(m.edge_distortion_mean, (1.0 - 1.0 / std::sqrt(2.0)) / 3.0, kExact);
    EXPECT_FALSE(m.volume_ratio.has_value());
    EXPECT_EQ(m.flipped_triangles, 0);
}

TEST(Metrics, MirrorImageHasVolumeRatioMinusOne)
{
    const Mesh mesh = make_icosphere(2);
    Positions X = positions(mesh);
    X.col(0) = -X.col(0);
    const auto m = measure(mesh, X);
    ASSERT_TRUE(m.volume_ratio.has_value());
    EXPECT_NEAR(*m.volume_ratio, -1.0, kExact);
    // A reflection keeps every length, area and angle.
    EXPECT_NEAR(m.edge_distortion_max, 0.0, kExact);
    EXPECT_NEAR(m.area_distortion_max, 0.0, kExact);
    EXPECT_NEAR(m.angle_distortion_mean_degrees, 0.0, kExact);
    // Each of the sphere's near-symmetric one-rings mirrored is that one-ring turned: no flip.
    EXPECT_EQ(m.flipped_triangles, 0);
}

TEST(Metrics, OpenMeshHasNoVolumeRatio)
{
    const Mesh grid = make_grid(4, 3);
    const auto m = measure(grid, 2.0 * positions(grid));
    EXPECT_FALSE(m.volume_ratio.has_value());
    EXPECT_DOUBLE_EQ(m.edge_distortion_mean, 1.0);
}

TEST(Metrics, HandleErrorOfOneDisplacedVertex)
{
    // The grid spans [0, 2] × [0, 1]: bounding-box diagonal √5. Handle vertex 7 misses its target
    // by (0.3, 0, 0.4), of length 0.5; handle vertices 0 and 14 meet theirs.
    const Mesh grid = make_grid(4, 2, 0.5);
    const Positions P = positions(grid);
    const VertexIndices handle{0, 7, 14};
    Positions targets(3, 3);
    for (int k = 0; k < 3; ++k)
        targets.row(k) = P.row(handle[k]);
    Positions X = P;
    X.row(7) += Eigen::RowVector3d(0.3, 0.0, 0.4);

    const auto m = measure_deformation(grid, X, handle, targets);
    const double diagonal = std::sqrt(5.0);
    EXPECT_NEAR(m.handle_error_max, 0.5 / diagonal, kExact);
    EXPECT_NEAR(m.handle_error_rms, std::sqrt(0.25 / 3.0) / diagonal, kExact);
}

TEST(Metrics, OneNegativeEdgeOfFive)
{
    // Two flat triangles on the edge from (−1, 0, 0) to (1, 0, 0), apexes at (0, ±tan 5°, 0):
    // both angles opposite the shared edge are 170°, so its weight is cot 170° < 0; the four
    // outer edges face 5° angles and are positive.
    const double h = std::tan(5.0 * M_PI / 180.0);
    const Mesh rhombus =
        test::make_mesh({{-1, 0, 0}, {1, 0, 0}, {0, h, 0}, {0, -h, 0}}, {{0, 1, 2}, {1, 0, 3}});
    EXPECT_NEAR(negative_cotangent_share(rhombus), 1.0 / 5.0, kExact);
    EXPECT_NEAR(measure(rhombus, positions(rhombus)).negative_cotangent_share, 1.0 / 5.0, kExact);
    EXPECT_EQ(negative_cotangent_share(make_icosphere(2)), 0.0);
}

TEST(Metrics, TriangleTurnedInsideOutIsFlipped)
{
    // Grid vertex (2, 2) moved across the edge (3, 2)–(3, 3) of its fan, within the plane: the
    // triangle on that edge now faces −z while its neighbourhood has not turned.
    const Mesh grid = make_grid(4, 4);
    Positions X = positions(grid);
    X.row(2 * 5 + 2) = Eigen::RowVector3d(3.2, 2.5, 0.0);
    const auto m = measure(grid, X);
    EXPECT_EQ(m.flipped_triangles, 1);
    EXPECT_EQ(m.collapsed_triangles, 0);
}

TEST(Metrics, CollapsedTriangleIsCountedNotMeasured)
{
    // The right triangle flattened onto its hypotenuse: area 0, so no finite log-area ratio.
    const Mesh rest = test::right_triangle();
    Positions X(3, 3);
    X << 0.5, 0.5, 0, 1, 0, 0, 0, 1, 0;
    const auto m = measure(rest, X);
    EXPECT_EQ(m.collapsed_triangles, 1);
    EXPECT_EQ(m.area_distortion_max, 0.0);
    EXPECT_EQ(m.flipped_triangles, 0);
    EXPECT_TRUE(std::isfinite(m.angle_distortion_mean_degrees));
}

// Over a closed mesh the faces' sweeps add up to the change of the signed volume, for any
// motion (here random displacements of up to a fifth of the radius), and do not depend on where
// the origin is.
TEST(Metrics, SweptVolumesAddUpToTheVolumeChange)
{
    const Mesh mesh = make_icosphere(3);
    const Positions P = positions(mesh);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> offset(-0.2, 0.2);
    const Positions X = P + Positions::NullaryExpr(P.rows(), 3, [&] { return offset(rng); });
    const Eigen::VectorXd swept = swept_volumes(mesh, P, X);
    ASSERT_EQ(swept.size(), static_cast<Eigen::Index>(mesh.n_faces()));
    EXPECT_NEAR(swept.sum(), signed_volume(mesh, X) - signed_volume(mesh, P), kRoundoff);
    const Eigen::RowVector3d shift(3.0, -7.0, 11.0);
    const Eigen::VectorXd shifted = swept_volumes(mesh, P.rowwise() + shift, X.rowwise() + shift);
    EXPECT_LT((shifted - swept).cwiseAbs().maxCoeff(), kRoundoff);
}

// Known answers: a translation by t sweeps the prism A_f n_f · t; a scaling by k about the
// origin sweeps the growth of each face's cone from the origin, (k³ − 1) p₀ · (p₁ × p₂) / 6;
// a rigid motion of a closed mesh sweeps nothing in all, though each face sweeps some.
TEST(Metrics, SweptVolumesOfATranslationAScalingAndARotation)
{
    const Mesh mesh = make_bar(3.0, 0.5, 7, 5).mesh;
    const Positions P = positions(mesh);
    const Vec3 t(0.3, -0.2, 0.7);
    const Eigen::VectorXd moved = swept_volumes(mesh, P, P.rowwise() + t.transpose());
    constexpr double k = 1.5;
    const Eigen::VectorXd scaled = swept_volumes(mesh, P, k * P);
    for (auto f : mesh.faces())
    {
        std::array<Vec3, 3> p;
        int c = 0;
        for (auto v : mesh.fv_range(f))
            p[c++] = P.row(v.idx()).transpose();
        const Vec3 area_vector = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]);
        EXPECT_NEAR(moved(f.idx()), area_vector.dot(t), kExact);
        EXPECT_NEAR(scaled(f.idx()), (k * k * k - 1.0) * p[0].dot(p[1].cross(p[2])) / 6.0, kExact);
    }
    const Eigen::VectorXd turned = swept_volumes(mesh, P, random_motion(3)(P));
    EXPECT_GT(turned.cwiseAbs().maxCoeff(), 0.01);
    EXPECT_NEAR(turned.sum(), 0.0, kRoundoff);
}

TEST(Metrics, RejectsMismatchedSizes)
{
    const Mesh grid = make_grid(2, 2);
    const Positions P = positions(grid);
    // Each message says what does not match, never the function's name.
    const auto throws_naming = [](const std::function<void()>& f, const std::string& what) {
        const std::string message = message_of(f);
        EXPECT_NE(message.find(what), std::string::npos) << message;
        EXPECT_EQ(message.find("_"), std::string::npos) << "names a function: " << message;
    };
    const std::string five_rows = "the deformed positions have 5 rows, the mesh has 9 vertices";
    throws_naming([&] { measure(grid, P.topRows(5)); }, five_rows);
    throws_naming([&] { measure_deformation(grid, P, {0, 1}, P.topRows(1)); },
                  "1 handle targets for 2 handle vertices");
    throws_naming([&] { measure_deformation(grid, P, {9}, P.topRows(1)); },
                  "handle vertex 9 is out of range");
    throws_naming([&] { measure(Mesh(), Positions(0, 3)); }, "zero diagonal");
    throws_naming([&] { arap_energy(grid, P.topRows(5)); }, five_rows);
    throws_naming([&] { signed_volume(grid, P.topRows(5)); }, five_rows);
    throws_naming([&] { swept_volumes(grid, P, P.topRows(5)); }, five_rows);
    throws_naming([&] { swept_volumes(grid, P.topRows(5), P); }, five_rows);
}

}  // namespace
}  // namespace lapdeform
