#include "test_meshes.h"
#include "test_paths.h"

#include "test_printers.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/selection.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace lapdeform {
namespace {

constexpr double kExact = 1e-9;  // relative to the mesh's size: what the issue asks of rigid motions

double diagonal(const Positions& P) { return (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm(); }

double max_distance(const Positions& A, const Positions& B) { return (A - B).rowwise().norm().maxCoeff(); }

VertexIndices vertices_where(const Mesh& mesh, const std::function<bool(const Vec3&)>& inside)
{
    VertexIndices v;
    for (auto h : mesh.vertices())
        if (inside(point(mesh, h)))
            v.push_back(h.idx());
    return v;
}

// A bar along x, handle = its right end, fixed = its left end.
struct BarCase
{
    Mesh mesh = make_bar(10.0, 1.0, 30, 4).mesh;
    VertexIndices handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 9.0; });
    VertexIndices fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1.0; });
};

DeformationOptions options_for(Weighting w, SolverKind s, Interpolation i = Interpolation::Slerp)
{
    DeformationOptions o;
    o.laplacian.weighting = w;
    o.solver = s;
    o.interpolation = i;
    return o;
}

class EveryConfiguration
    : public ::testing::TestWithParam<std::tuple<Weighting, SolverKind, Interpolation>>
{
  protected:
    DeformationOptions options() const
    {
        const auto [w, s, i] = GetParam();
        return options_for(w, s, i);
    }
};

TEST_P(EveryConfiguration, IdentityReturnsTheInput)
{
    const BarCase bar;
    Deformer deformer(bar.mesh, options());
    deformer.set_constraints(bar.handle, bar.fixed);
    const Positions x = deformer.deform(HandleTransform{});
    EXPECT_LT(max_distance(x, positions(bar.mesh)), kExact * diagonal(x));
}

TEST_P(EveryConfiguration, TranslatingEveryConstraintTranslatesEverything)
{
    const BarCase bar;
    Deformer deformer(bar.mesh, options());
    deformer.set_constraints(bar.handle, bar.fixed);
    const Vec3 t(0.3, -2.0, 5.0);
    const Positions P = positions(bar.mesh);
    Positions q(bar.handle.size(), 3), f(bar.fixed.size(), 3);
    for (std::size_t k = 0; k < bar.handle.size(); ++k)
        q.row(k) = P.row(bar.handle[k]) + t.transpose();
    for (std::size_t k = 0; k < bar.fixed.size(); ++k)
        f.row(k) = P.row(bar.fixed[k]) + t.transpose();
    const std::vector<Mat3> identity(P.rows(), Mat3::Identity());
    const Positions x = deformer.deform(identity, q, f);
    EXPECT_LT(max_distance(x, P.rowwise() + t.transpose()), kExact * diagonal(P));
}

TEST_P(EveryConfiguration, RotatingEverythingIsReproducedExactly)
{
    const Mesh mesh = make_icosphere(2);
    Deformer deformer(mesh, options());
    VertexIndices all(mesh.n_vertices());
    std::iota(all.begin(), all.end(), 0);
    deformer.set_constraints(all);
    const auto transform = HandleTransform::rotation_about({1, 2, -0.5}, 75, {0.2, 0.1, 0}, {1, 0, 3});
    const Positions x = deformer.deform(transform);
    Positions expected(mesh.n_vertices(), 3);
    for (auto v : mesh.vertices())
        expected.row(v.idx()) = transform.apply(point(mesh, v)).transpose();
    EXPECT_LT(max_distance(x, expected), kExact * diagonal(expected));
}

TEST_P(EveryConfiguration, ResolveAfterNewPoseEqualsFreshSolve)
{
    const BarCase bar;
    Deformer session(bar.mesh, options());
    session.set_constraints(bar.handle, bar.fixed);
    const auto first = HandleTransform::rotation_about({0, 0, 1}, 20, {10, 0, 0});
    const auto second = HandleTransform::rotation_about({0, 1, 0}, -35, {10, 0, 0}, {0, 1, 0});
    session.deform(first);
    const Positions resolved = session.deform(second);
    const Positions fresh = deform(bar.mesh, bar.handle, bar.fixed, second, options());
    EXPECT_LT(max_distance(resolved, fresh), kExact * diagonal(fresh));
}

INSTANTIATE_TEST_SUITE_P(
    Deformation, EveryConfiguration,
    ::testing::Combine(::testing::Values(Weighting::Uniform, Weighting::Cotangent, Weighting::MeanValue),
                       ::testing::Values(SolverKind::Cholesky, SolverKind::LU),
                       ::testing::Values(Interpolation::MatrixBlend, Interpolation::Slerp)));

TEST(Deformation, CholeskyAndLuAgree)
{
    const BarCase bar;
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 60, {10, 0, 0});
    for (Weighting w : {Weighting::Uniform, Weighting::Cotangent, Weighting::MeanValue})
    {
        const Positions chol = deform(bar.mesh, bar.handle, bar.fixed, bend, options_for(w, SolverKind::Cholesky));
        const Positions lu = deform(bar.mesh, bar.handle, bar.fixed, bend, options_for(w, SolverKind::LU));
        EXPECT_LT(max_distance(chol, lu), kExact * diagonal(chol));
    }
}

TEST(Deformation, SolutionSolvesTheNormalEquations)
{
    // (LᵀL + C) x = Lᵀδ' + C q assembled densely from the definitions, not from the Deformer.
    const BarCase bar;
    const DeformationOptions o = options_for(Weighting::Cotangent, SolverKind::Cholesky);
    Deformer deformer(bar.mesh, o);
    deformer.set_constraints(bar.handle, bar.fixed);
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 45, {10, 0, 0});
    const Positions x = deformer.deform(bend);

    const Eigen::MatrixXd L(laplacian_matrix(bar.mesh, o.laplacian).L);
    const Positions P = positions(bar.mesh);
    const auto s = strength_field(bar.mesh, bar.handle, o.strength, bar.fixed).strength;
    const auto T = propagate(bend, s, o.interpolation);
    Positions delta = L * P;
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        delta.row(i) = (T[i] * delta.row(i).transpose()).transpose();
    Eigen::MatrixXd A = L.transpose() * L;
    Eigen::MatrixXd b = L.transpose() * delta;
    for (int i : bar.handle)
    {
        A(i, i) += o.handle_weight;
        b.row(i) += o.handle_weight * bend.apply(P.row(i).transpose()).transpose();
    }
    for (int i : bar.fixed)
    {
        A(i, i) += o.fixed_weight;
        b.row(i) += o.fixed_weight * P.row(i);
    }
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-12);
}

TEST(Deformation, DeformBeforeConstraintsIsInvalidInput)
{
    const Deformer deformer(make_icosphere(1));
    EXPECT_THROW(deformer.deform(HandleTransform{}), InvalidInput);
}

TEST(Deformation, FailedConstraintsKeepTheSessionUsable)
{
    // Two parts, only one constrained: refused before anything changes.
    const Mesh mesh = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}},
                                      {{0, 1, 2}, {3, 4, 5}});
    Deformer deformer(mesh);
    deformer.set_constraints({0}, {4});
    const auto t = HandleTransform::rotation_about({0, 0, 1}, 10);
    const Positions before = deformer.deform(t);
    EXPECT_THROW(deformer.set_constraints({0}), InvalidInput);
    EXPECT_EQ(deformer.deform(t), before);
}

TEST(Deformation, ReportPresetBuildsTheReportsSystem)
{
    const auto o = DeformationOptions::report();
    EXPECT_EQ(o.laplacian.weighting, Weighting::Uniform);
    EXPECT_EQ(o.laplacian.normalization, Normalization::Row);
    EXPECT_EQ(o.strength.distance, DistanceKind::Hops);
    EXPECT_EQ(o.strength.falloff.kind, FalloffKind::Linear);
    EXPECT_EQ(o.interpolation, Interpolation::MatrixBlend);
    EXPECT_EQ(o.solver, SolverKind::LU);
    EXPECT_EQ(o.handle_weight, 1.0);

    // (LᵀL + SᵀS) x = Lᵀδ' + Sᵀq assembled by hand from the report's definitions, solved densely.
    const Mesh mesh = make_icosphere(1);
    const VertexIndices handle{0, 1, 2};
    const auto t = HandleTransform::rotation_about({1, 0, 0}, 15);
    const int n = static_cast<int>(mesh.n_vertices());
    Eigen::MatrixXd L = Eigen::MatrixXd::Identity(n, n);
    for (auto v : mesh.vertices())
        for (auto u : v.vertices())
            L(v.idx(), u.idx()) = -1.0 / v.valence();
    const Positions P = positions(mesh);
    const auto field = strength_field(mesh, handle, o.strength);
    Positions delta = L * P;
    for (int i = 0; i < n; ++i)
        delta.row(i) = ((field.strength[i] * t.linear() +
                         (1 - field.strength[i]) * Mat3::Identity()) *
                        delta.row(i).transpose())
                           .transpose();
    Eigen::MatrixXd A = L.transpose() * L;
    Eigen::MatrixXd b = L.transpose() * delta;
    for (int i : handle)
    {
        A(i, i) += 1.0;
        b.row(i) += t.apply(P.row(i).transpose()).transpose();
    }
    const Eigen::MatrixXd expected = A.ldlt().solve(b);
    const Positions x = deform(mesh, handle, {}, t, o);
    EXPECT_LT(max_distance(x, expected), kExact);
}

TEST(Deformation, IsolatedVertexKeepsItsPosition)
{
    Mesh mesh = make_icosphere(1);
    const auto lonely = mesh.add_vertex(Mesh::Point(3, 3, 3));
    const auto t = HandleTransform::rotation_about({0, 0, 1}, 30, {}, {1, 0, 0});
    const Positions x = deform(mesh, {0, 1}, {5}, t);
    EXPECT_EQ(x.row(lonely.idx()), Eigen::RowVector3d(3, 3, 3));
    EXPECT_TRUE(x.allFinite());
}

TEST(Deformation, UnconstrainedComponentIsReportedNotSolved)
{
    const Mesh mesh = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}},
                                      {{0, 1, 2}, {3, 4, 5}});
    for (SolverKind s : {SolverKind::Cholesky, SolverKind::LU})
    {
        Deformer deformer(mesh, options_for(Weighting::Cotangent, s));
        try
        {
            deformer.set_constraints({0});
            FAIL() << "expected InvalidInput";
        }
        catch (const InvalidInput& e)
        {
            EXPECT_NE(std::string(e.what()).find("no handle or fixed vertex"), std::string::npos) << e.what();
        }
        deformer.set_constraints({0}, {4});
        EXPECT_TRUE(deformer.deform(HandleTransform::rotation_about({0, 0, 1}, 10)).allFinite());
    }
}

TEST(Deformation, BadConstraintSetsAreInvalidInput)
{
    const BarCase bar;
    Deformer deformer(bar.mesh);
    EXPECT_THROW(deformer.set_constraints({}), InvalidInput);
    EXPECT_THROW(deformer.set_constraints({0, static_cast<int>(bar.mesh.n_vertices())}), InvalidInput);
    EXPECT_THROW(deformer.set_constraints({3}, {3}), InvalidInput);
    EXPECT_THROW(deformer.set_constraints({3, 3}), InvalidInput);
    DeformationOptions heavy;
    heavy.handle_weight = 1e300;
    EXPECT_THROW(Deformer(bar.mesh, heavy), InvalidInput);
}

TEST(Deformation, FarVerticesMoveLessThanTheHandle)
{
    // Bend the bar's right end up; strength falls off towards the fixed left end.
    const BarCase bar;
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 30, {5, 0, 0});
    const Positions P = positions(bar.mesh);
    const Positions x = deform(bar.mesh, bar.handle, bar.fixed, bend);
    const Eigen::VectorXd moved = (x - P).rowwise().norm();
    double handle_min = std::numeric_limits<double>::infinity();
    for (int i : bar.handle)
        handle_min = std::min(handle_min, moved(i));
    for (int i : bar.fixed)
        EXPECT_LT(moved(i), 0.1 * handle_min);
}

// The report's head edit on the tiger it deformed.
TEST(Tiger, RaisingTheHeadWithTheReportPreset)
{
    const auto path = shared_mesh("tiger.obj");
    if (!path)
        GTEST_SKIP() << shared_meshes_hint;
    const MeshFile file = read_mesh(*path);
    const VertexIndices head = select_vertices("group:object11", file.mesh, file.groups);
    const auto raise = HandleTransform::rotation_about({1, 0, 0}, -15);
    const Positions P = positions(file.mesh);
    const Positions x = deform(file.mesh, head, {}, raise, DeformationOptions::report());
    ASSERT_TRUE(x.allFinite());

    const double diag = diagonal(P);
    const Eigen::VectorXd moved = (x - P).rowwise().norm();
    double head_largest = 0.0;
    for (int i : head)
    {
        const Vec3 target = raise.apply(P.row(i).transpose());
        EXPECT_LT((x.row(i).transpose() - target).norm(), 1e-3 * diag) << "head vertex " << i;
        head_largest = std::max(head_largest, moved(i));
    }
    EXPECT_LE(moved.maxCoeff(), head_largest * (1 + 1e-12));
    double tail_largest = 0.0;
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        if (P(i, 2) < -200.0)
            tail_largest = std::max(tail_largest, moved(i));
    EXPECT_LT(tail_largest, 0.5 * head_largest);
}

}  // namespace
}  // namespace lapdeform
