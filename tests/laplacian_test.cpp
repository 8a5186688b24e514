#include "test_meshes.h"
#include "test_paths.h"

#include "test_printers.h"

#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>
#include <lapdeform/mesh_io.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace lapdeform {
namespace {

constexpr double kExact = 1e-15;        // a few ulps of values of order 1
constexpr double kRoundoff = 1e-12;     // sums of a few dozen such values
constexpr double kScaleRoundoff = 1e-9; // relative change allowed under scaling by 1e±8
// Less than what uniform weights miss linear functions by on an irregular planar mesh of unit
// spacing: a tenth of it (its vertices lie up to 0.28 from their grid points).
constexpr double kUniformMiss = 0.1;

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& A) { return Eigen::MatrixXd(A); }

LaplacianOptions with(Weighting w, Normalization n = Normalization::Row)
{
    LaplacianOptions o;
    o.weighting = w;
    o.normalization = n;
    return o;
}

Mesh jittered_sphere()
{
    Mesh m = make_icosphere(2);
    test::jitter(m, 0.05, 7);
    return m;
}

// An irregular planar mesh in a plane through no axis and not through the origin.
Mesh tilted_planar_mesh()
{
    return test::irregular_planar_mesh(
        8, 7, 0.2, 11, HandleTransform::rotation_about({1, 2, 3}, 50, Vec3::Zero(), {4, -3, 7}));
}

TEST(CornerCotangents, RightIsoscelesTriangleIsExactlyZeroOneOne)
{
    const auto cot = corner_cotangents({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_EQ(cot[0], 0.0);
    EXPECT_EQ(cot[1], 1.0);
    EXPECT_EQ(cot[2], 1.0);
}

TEST(CornerCotangents, EquilateralTriangleIsOneOverRootThree)
{
    const auto cot = corner_cotangents({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0});
    for (double c : cot)
        EXPECT_NEAR(c, 1.0 / std::sqrt(3.0), kExact);
}

TEST(CornerCotangents, ObtuseCornerIsNegative)
{
    // 120° at vertex 0: cot = −1/√3.
    const auto cot = corner_cotangents({0, 0, 0}, {1, 0, 0}, {-0.5, std::sqrt(3.0) / 2, 0});
    EXPECT_NEAR(cot[0], -1.0 / std::sqrt(3.0), kExact);
}

TEST(CornerCotangents, UnchangedByScaling)
{
    const Vec3 p0(0.3, -0.2, 0.1), p1(1.1, 0.4, -0.3), p2(0.2, 0.9, 0.5);
    const auto reference = corner_cotangents(p0, p1, p2);
    for (double s : {1e-8, 1e8})
    {
        const auto cot = corner_cotangents(s * p0, s * p1, s * p2);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(cot[k], reference[k], kScaleRoundoff * std::abs(reference[k]));
    }
}

TEST(MeanValue, EquilateralHalfAngleTangentIsOneOverRootThree)
{
    EXPECT_NEAR(half_angle_tangent({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}),
                1.0 / std::sqrt(3.0), kExact);
    // tan(45°/2) = √2 − 1 for the right isosceles triangle's 45° corner.
    EXPECT_NEAR(half_angle_tangent({1, 0, 0}, {0, 0, 0}, {0, 1, 0}), std::sqrt(2.0) - 1.0, kExact);
}

TEST(MeanValue, WeightOfRegularOneRingEdge)
{
    // Both angles beside a spoke of a regular hexagon are 60°; the spoke has length 1.
    const Vec3 c(0, 0, 0), j(1, 0, 0);
    const Vec3 prev(0.5, -std::sqrt(3.0) / 2, 0), next(0.5, std::sqrt(3.0) / 2, 0);
    EXPECT_NEAR(mean_value_weight(c, j, prev, next), 2.0 / std::sqrt(3.0), kExact);
}

TEST(MeanValue, HalfAngleTangentsUnchangedByScaling)
{
    const Vec3 c(0.3, -0.2, 0.1), a(1.1, 0.4, -0.3), b(0.2, 0.9, 0.5);
    const double reference = half_angle_tangent(c, a, b);
    for (double s : {1e-8, 1e8})
        EXPECT_NEAR(half_angle_tangent(s * c, s * a, s * b), reference, kScaleRoundoff * reference);
}

TEST(MeanValue, WeightsArePositive)
{
    const Mesh mesh = jittered_sphere();
    const auto L = laplacian_matrix(mesh, with(Weighting::MeanValue, Normalization::None)).L;
    for (int j = 0; j < L.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        {
            if (it.row() != it.col())
            {
                EXPECT_LT(it.value(), 0.0) << "entry (" << it.row() << ", " << it.col() << ")";
            }
        }
}

TEST(DegenerateTriangle, CollinearAndZeroLengthDetected)
{
    EXPECT_TRUE(is_degenerate_triangle({0, 0, 0}, {1, 0, 0}, {2, 0, 0}));
    EXPECT_TRUE(is_degenerate_triangle({0, 0, 0}, {0, 0, 0}, {0, 0, 0}));
    EXPECT_TRUE(is_degenerate_triangle({0, 0, 0}, {1, 0, 0}, {0.5, 1e-12, 0}));
    EXPECT_FALSE(is_degenerate_triangle({0, 0, 0}, {1, 0, 0}, {0.5, 1e-6, 0}));
    EXPECT_FALSE(is_degenerate_triangle({0, 0, 0}, {1e-9, 0, 0}, {0, 1e-9, 0}));  // tiny but shapely
}

class EveryScheme : public ::testing::TestWithParam<std::tuple<Weighting, Normalization>>
{
};

TEST_P(EveryScheme, LinearPrecisionOnAnIrregularPlanarMeshUnlessUniform)
{
    // Cotangent weights (Pinkall & Polthier 1993; the intrinsic Delaunay ones too, a planar
    // mesh's intrinsic triangulation being a planar one) and mean-value weights (Floater 2003)
    // reproduce linear functions: Σ_j w_ij (f_j − f_i) = 0 at every interior vertex of a planar
    // mesh, whatever its triangulation, for every f affine on the plane — as each coordinate of
    // a point of the plane is. Uniform weights do only where a vertex is its neighbours'
    // centroid. That the diagonal is the off-diagonal sum makes L·1 = 0 by construction; L·p = 0
    // needs the weights' geometry, and a mix-up of i and j in the per-halfedge assembly of the
    // asymmetric mean-value weights breaks it.
    const auto [w, n] = GetParam();
    const Mesh mesh = tilted_planar_mesh();
    const Positions P = positions(mesh);
    const Positions LP = laplacian_matrix(mesh, with(w, n)).L * P;
    const double tolerance = kRoundoff * (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
    double uniform_miss = 0.0;
    for (auto v : mesh.vertices())
    {
        if (mesh.is_boundary(v))
            continue;
        if (w == Weighting::Uniform)
        {
            uniform_miss = std::max(uniform_miss, LP.row(v.idx()).norm());
        }
        else
        {
            EXPECT_LT(LP.row(v.idx()).norm(), tolerance) << "vertex " << v.idx();
        }
    }
    if (w == Weighting::Uniform)
    {
        EXPECT_GT(uniform_miss, kUniformMiss);
    }
}

// Whether L stores entry (i, j), zero or not.
bool stores(const Eigen::SparseMatrix<double>& L, int i, int j)
{
    const int* rows = L.innerIndexPtr();
    return std::binary_search(rows + L.outerIndexPtr()[j], rows + L.outerIndexPtr()[j + 1], i);
}

// Compressed, with every column's rows strictly ascending (as Eigen's storage requires), and
// exactly the diagonal and both directions of every edge (of the intrinsic triangulation, whose
// flips change the edges but not their number): on a closed mesh and on a grid with a boundary.
TEST_P(EveryScheme, PatternIsDiagonalPlusBothDirectionsOfEveryEdge)
{
    const auto [w, n] = GetParam();
    for (const Mesh& mesh : {jittered_sphere(), make_grid(5, 4)})
    {
        const auto L = laplacian_matrix(mesh, with(w, n)).L;
        ASSERT_TRUE(L.isCompressed());
        EXPECT_EQ(L.nonZeros(), static_cast<Eigen::Index>(mesh.n_vertices() + 2 * mesh.n_edges()));
        for (int j = 0; j < L.cols(); ++j)
            for (int k = L.outerIndexPtr()[j] + 1; k < L.outerIndexPtr()[j + 1]; ++k)
                EXPECT_LT(L.innerIndexPtr()[k - 1], L.innerIndexPtr()[k]) << "column " << j;
        for (auto v : mesh.vertices())
            EXPECT_TRUE(stores(L, v.idx(), v.idx())) << "vertex " << v.idx();
        if (w == Weighting::IntrinsicDelaunay)
            continue;
        for (auto e : mesh.edges())
        {
            const int a = e.v0().idx(), b = e.v1().idx();
            EXPECT_TRUE(stores(L, a, b) && stores(L, b, a)) << "edge " << a << "–" << b;
        }
    }
}

TEST_P(EveryScheme, ScalingTheMeshScalesTheOperatorAsItsUnitsSay)
{
    // Every operator but raw mean-value weights (units 1/length) is dimensionless.
    const auto [w, n] = GetParam();
    const bool per_length = w == Weighting::MeanValue && n == Normalization::None;
    const Mesh mesh = jittered_sphere();
    const Eigen::MatrixXd reference = dense(laplacian_matrix(mesh, with(w, n)).L);
    for (double s : {1e-8, 1e8})
    {
        const Eigen::MatrixXd expected = per_length ? Eigen::MatrixXd(reference / s) : reference;
        const Eigen::MatrixXd L = dense(laplacian_matrix(test::scaled(mesh, s), with(w, n)).L);
        EXPECT_LT((L - expected).cwiseAbs().maxCoeff(), kScaleRoundoff * expected.cwiseAbs().maxCoeff())
            << "scale " << s;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Laplacian, EveryScheme,
    ::testing::Combine(::testing::Values(Weighting::Uniform, Weighting::Cotangent, Weighting::MeanValue,
                                         Weighting::IntrinsicDelaunay),
                       ::testing::Values(Normalization::None, Normalization::Row)));

TEST(Laplacian, UniformRowNormalisedIsTheReportsOperator)
{
    const Mesh mesh = test::one_ring(6);
    const Eigen::MatrixXd L = dense(laplacian_matrix(mesh, with(Weighting::Uniform)).L);
    EXPECT_EQ(L(0, 0), 1.0);
    for (int j = 1; j <= 6; ++j)
        EXPECT_EQ(L(0, j), -1.0 / 6.0);
    // A rim vertex has the centre and two rim neighbours.
    EXPECT_EQ(L(1, 1), 1.0);
    EXPECT_EQ(L(1, 0), -1.0 / 3.0);
}

TEST(Laplacian, CotangentOfRegularOneRing)
{
    // The triangles of a regular hexagon's fan are equilateral: every angle is 60°.
    const Mesh mesh = test::one_ring(6);
    const Eigen::MatrixXd L = dense(laplacian_matrix(mesh, with(Weighting::Cotangent, Normalization::None)).L);
    for (int j = 1; j <= 6; ++j)
        EXPECT_NEAR(L(0, j), -1.0 / std::sqrt(3.0), kExact);
    EXPECT_NEAR(L(0, 0), 6.0 / std::sqrt(3.0), kRoundoff);
    // A boundary edge has one triangle: ½ cot 60°.
    EXPECT_NEAR(L(1, 2), -0.5 / std::sqrt(3.0), kExact);
}

TEST(Laplacian, CotangentAndUniformAreSymmetricWithoutNormalisation)
{
    const Mesh mesh = jittered_sphere();
    for (Weighting w : {Weighting::Uniform, Weighting::Cotangent})
    {
        const Eigen::MatrixXd L = dense(laplacian_matrix(mesh, with(w, Normalization::None)).L);
        EXPECT_LT((L - L.transpose()).cwiseAbs().maxCoeff(), kRoundoff);
    }
}

TEST(Laplacian, MeanValueIsNotSymmetric)
{
    const Mesh mesh = jittered_sphere();
    const Eigen::MatrixXd L = dense(laplacian_matrix(mesh, with(Weighting::MeanValue, Normalization::None)).L);
    EXPECT_GT((L - L.transpose()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Laplacian, AssembledMatrixEqualsSumOfTriangleKernels)
{
    const Mesh mesh = jittered_sphere();
    const int n = static_cast<int>(mesh.n_vertices());
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(n, n);
    for (auto f : mesh.faces())
    {
        std::array<int, 3> v;
        int k = 0;
        for (auto u : f.vertices())
            v[k++] = u.idx();
        const auto cot = corner_cotangents(point(mesh, Mesh::VertexHandle(v[0])),
                                           point(mesh, Mesh::VertexHandle(v[1])),
                                           point(mesh, Mesh::VertexHandle(v[2])));
        for (int c = 0; c < 3; ++c)
        {
            const int i = v[(c + 1) % 3];
            const int j = v[(c + 2) % 3];
            const double w = 0.5 * cot[c];
            expected(i, j) -= w;
            expected(j, i) -= w;
            expected(i, i) += w;
            expected(j, j) += w;
        }
    }
    const Eigen::MatrixXd L = dense(laplacian_matrix(mesh, with(Weighting::Cotangent, Normalization::None)).L);
    EXPECT_LT((L - expected).cwiseAbs().maxCoeff(), kRoundoff);
}

// Two triangles on edge (0, 1) whose opposite angles are both close to 180°.
Mesh flat_kite()
{
    return test::make_mesh({{0, 0, 0}, {2, 0, 0}, {1, 0.2, 0}, {1, -0.2, 0}}, {{0, 1, 2}, {1, 0, 3}});
}

TEST(Laplacian, NegativeCotangentWeightsCountedAndClamped)
{
    const Mesh kite = flat_kite();
    LaplacianOptions o = with(Weighting::Cotangent, Normalization::None);
    const auto raw = laplacian_matrix(kite, o);
    EXPECT_EQ(raw.negative_weights, 1);
    EXPECT_GT(raw.L.coeff(0, 1), 0.0);  // −w with w < 0

    o.clamp_negative = true;
    const auto clamped = laplacian_matrix(kite, o);
    EXPECT_EQ(clamped.negative_weights, 1);
    EXPECT_EQ(clamped.L.coeff(0, 1), 0.0);
    EXPECT_EQ(clamped.L.nonZeros(), raw.L.nonZeros());  // the pattern stays
    const Eigen::MatrixXd L = dense(clamped.L);
    EXPECT_LT(L.rowwise().sum().cwiseAbs().maxCoeff(), kRoundoff);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
        {
            if (i != j)
            {
                EXPECT_LE(L(i, j), 0.0) << "entry (" << i << ", " << j << ")";
            }
        }
}

TEST(Laplacian, DegenerateTriangleSkippedOrRefused)
{
    // A square split into two triangles, plus a collinear sliver on the bottom edge.
    const Mesh mesh = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0, 0}},
                                      {{0, 2, 3}, {0, 4, 2}, {4, 1, 2}, {0, 1, 4}});
    LaplacianOptions o = with(Weighting::Cotangent);
    const auto skipped = laplacian_matrix(mesh, o);
    EXPECT_EQ(skipped.degenerate_triangles, 1);
    EXPECT_TRUE(Eigen::MatrixXd(skipped.L).allFinite());
    EXPECT_LT(dense(skipped.L).rowwise().sum().cwiseAbs().maxCoeff(), kRoundoff);

    o.degenerate = DegenerateTriangles::Error;
    EXPECT_THROW(laplacian_matrix(mesh, o), InvalidInput);
}

TEST(CornerCotangents, FromLengthsMatchTheGeometricKernel)
{
    const Vec3 p0(0.3, -0.2, 0.1), p1(1.1, 0.4, -0.3), p2(0.2, 0.9, 0.5);
    const auto geometric = corner_cotangents(p0, p1, p2);
    const auto intrinsic =
        corner_cotangents_from_lengths((p2 - p1).norm(), (p0 - p2).norm(), (p1 - p0).norm());
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(intrinsic[k], geometric[k], kRoundoff);
    // Collinear: the 180° corner (opposite the longest side) has cot −∞, the others +∞.
    const auto flat = corner_cotangents_from_lengths(2.0, 1.0, 1.0);
    EXPECT_EQ(flat[0], -std::numeric_limits<double>::infinity());
    EXPECT_EQ(flat[1], std::numeric_limits<double>::infinity());
}

TEST(IntrinsicDelaunay, FlipsTheKitesNegativeEdgeAway)
{
    // The kite's shared edge (0, 1) has weight < 0; its intrinsic flip (2, 3) is Delaunay.
    LaplacianOptions o = with(Weighting::IntrinsicDelaunay, Normalization::None);
    const auto lap = laplacian_matrix(flat_kite(), o);
    EXPECT_EQ(lap.flips, 1);
    EXPECT_EQ(lap.negative_weights, 0);
    EXPECT_EQ(lap.L.coeff(0, 1), 0.0);
    EXPECT_LT(lap.L.coeff(2, 3), 0.0);
    EXPECT_EQ(lap.L.nonZeros(), 4 + 2 * 5);
}

TEST(IntrinsicDelaunay, EqualsCotangentOnADelaunayMesh)
{
    const Mesh mesh = make_icosphere(2);  // every edge already Delaunay
    const auto id = laplacian_matrix(mesh, with(Weighting::IntrinsicDelaunay, Normalization::None));
    EXPECT_EQ(id.flips, 0);
    const Eigen::MatrixXd cot = dense(laplacian_matrix(mesh, with(Weighting::Cotangent, Normalization::None)).L);
    EXPECT_LT((dense(id.L) - cot).cwiseAbs().maxCoeff(), kRoundoff);
}

TEST(IntrinsicDelaunay, NonNegativeWeightsAndLinearPrecisionOnABadPlanarMesh)
{
    // A jittered grid with long slivers: flips give the planar Delaunay triangulation, whose
    // cotangent operator keeps linear precision with non-negative weights.
    Mesh grid = make_grid(8, 7, 0.5);
    test::jitter_interior(grid, 0.22, 4);
    const auto lap = laplacian_matrix(grid, with(Weighting::IntrinsicDelaunay));
    EXPECT_GT(lap.flips, 0);
    const Eigen::MatrixXd L = dense(lap.L);
    for (int i = 0; i < L.rows(); ++i)
        for (int j = 0; j < L.cols(); ++j)
        {
            if (i != j)
            {
                EXPECT_LE(L(i, j), 0.0);
            }
        }
    const Positions LP = lap.L * positions(grid);
    for (auto v : grid.vertices())
        if (!grid.is_boundary(v))
        {
            EXPECT_LT(LP.row(v.idx()).norm(), 1e-10) << "vertex " << v.idx();
        }
}

TEST(IntrinsicDelaunay, SoundOnTheSharedObtuseMesh)
{
    const auto path = shared_mesh("decimated-max.obj");
    if (!path)
        GTEST_SKIP() << shared_meshes_hint;
    const Mesh mesh = read_mesh(*path).mesh;
    const auto cot = laplacian_matrix(mesh, with(Weighting::Cotangent, Normalization::None));
    const auto id = laplacian_matrix(mesh, with(Weighting::IntrinsicDelaunay, Normalization::None));
    EXPECT_GT(cot.negative_weights, 100);
    // Only flips that would duplicate an edge are skipped; those few weights are clamped.
    EXPECT_LE(id.negative_weights, 2);
    EXPECT_GT(id.flips, 0);
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(mesh.n_vertices());
    EXPECT_LT((id.L * ones).cwiseAbs().maxCoeff(), 1e-9);
    for (int j = 0; j < id.L.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(id.L, j); it; ++it)
        {
            if (it.row() != it.col())
            {
                ASSERT_LE(it.value(), 0.0);
            }
        }
}

TEST(IntrinsicDelaunay, FlipsTheTigersCollinearTriangleAway)
{
    const auto path = shared_mesh("tiger.obj");
    if (!path)
        GTEST_SKIP() << shared_meshes_hint;
    const Mesh mesh = read_mesh(*path).mesh;
    EXPECT_EQ(laplacian_matrix(mesh, with(Weighting::Cotangent)).degenerate_triangles, 1);
    const auto id = laplacian_matrix(mesh, with(Weighting::IntrinsicDelaunay));
    EXPECT_EQ(id.degenerate_triangles, 0);
    EXPECT_TRUE(Eigen::MatrixXd(id.L).allFinite());
}

TEST(Laplacian, IsolatedVertexHasZeroRow)
{
    Mesh mesh = test::right_triangle();
    mesh.add_vertex(Mesh::Point(5, 5, 5));
    for (Weighting w : {Weighting::Uniform, Weighting::Cotangent, Weighting::MeanValue})
    {
        const auto lap = laplacian_matrix(mesh, with(w));
        ASSERT_EQ(lap.zero_rows, VertexIndices{3});
        EXPECT_EQ(dense(lap.L).row(3).cwiseAbs().sum(), 0.0);
    }
}

// A deleted vertex (its faces deleted with it, not yet collected) keeps an empty row and column;
// the rest is the operator of the mesh without it.
TEST(Laplacian, DeletedVertexKeepsAnEmptyRowAndColumn)
{
    Mesh mesh = make_icosphere(1);
    mesh.request_vertex_status();
    mesh.request_edge_status();
    mesh.request_halfedge_status();
    mesh.request_face_status();
    mesh.delete_vertex(Mesh::VertexHandle(0), false);
    const auto L = laplacian_matrix(mesh, with(Weighting::Uniform, Normalization::Row)).L;
    ASSERT_TRUE(L.isCompressed());
    EXPECT_EQ(L.col(0).nonZeros(), 0);
    EXPECT_EQ(Eigen::SparseMatrix<double>(L.transpose()).col(0).nonZeros(), 0);
    EXPECT_EQ(L.nonZeros(), static_cast<Eigen::Index>(mesh.n_vertices() - 1 + 2 * (mesh.n_edges() - 5)));
    for (auto v : mesh.vertices())  // rows of the remaining mesh: 1 on the diagonal, summing to 0
    {
        EXPECT_DOUBLE_EQ(L.coeff(v.idx(), v.idx()), 1.0);
        EXPECT_NEAR(L.row(v.idx()).sum(), 0.0, kRoundoff);
    }
}

}  // namespace
}  // namespace lapdeform
