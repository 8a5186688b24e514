// The volume constraint (DeformationOptions::preserve_volume): every part's volume held exactly,
// the solution the energy's constrained minimiser, and the invariants of the unconstrained solve.

#include "test_meshes.h"
#include "test_printers.h"
#include "test_solvers.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <functional>
#include <numeric>

namespace lapdeform {
namespace {

constexpr double kExact = 1e-9;         // relative to the bounding-box diagonal
constexpr double kVolumeExact = 1e-10;  // of V'/V: what the constraint holds
// Of the energy gradient: the part of it not along the volume gradient at the solution (the
// iteration stops at steps of 1e-10 of the diagonal; measured on the bar: 2e-10).
constexpr double kStationary = 1e-8;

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

// Two bars along x (10 × 1 × 1), the second 4 units above the first: two closed parts.
Mesh two_bars()
{
    const Mesh bar = make_bar(10.0, 1.0, 30, 4).mesh;
    std::vector<Vec3> points;
    std::vector<std::array<int, 3>> faces;
    const int n = static_cast<int>(bar.n_vertices());
    for (int copy = 0; copy < 2; ++copy)
    {
        for (auto v : bar.vertices())
            points.push_back(point(bar, v) + Vec3(0, 4.0 * copy, 0));
        for (auto f : bar.faces())
        {
            std::array<int, 3> t{};
            int k = 0;
            for (auto v : bar.fv_range(f))
                t[static_cast<std::size_t>(k++)] = v.idx() + copy * n;
            faces.push_back(t);
        }
    }
    return test::make_mesh(points, faces);
}

// The signed volume of the faces whose first vertex satisfies `in_part`.
double part_volume(const Mesh& mesh, const Positions& x, const std::function<bool(int)>& in_part)
{
    double six = 0.0;
    for (auto f : mesh.faces())
    {
        std::array<Vec3, 3> p;
        std::array<int, 3> v{};
        int k = 0;
        for (auto h : mesh.fv_range(f))
        {
            v[static_cast<std::size_t>(k)] = h.idx();
            p[static_cast<std::size_t>(k++)] = x.row(h.idx()).transpose();
        }
        if (in_part(v[0]))
            six += p[0].dot(p[1].cross(p[2]));
    }
    return six / 6.0;
}

// A bar with its right end (x > 9) as handle and its left end (x < 1) fixed, bent by 90° about
// the handle's centroid: the surface method loses 17 % of the volume there.
struct BarBend
{
    Mesh mesh = make_bar(10.0, 1.0, 30, 4).mesh;
    VertexIndices handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 9.0; });
    VertexIndices fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1.0; });
    HandleTransform bend = HandleTransform::rotation_about({0, 0, 1}, 90, {9.5, 0, 0});

    double volume_ratio(const Positions& x) const { return signed_volume(mesh, x) / signed_volume(mesh); }
};

DeformationOptions held(Method method = Method::Surface, Interpolation interpolation = Interpolation::Slerp,
                        ConstraintMode constraints = ConstraintMode::Soft)
{
    DeformationOptions o;
    o.method = method;
    o.interpolation = interpolation;
    o.constraints = constraints;
    o.preserve_volume = true;
    return o;
}

TEST(VolumeConstraint, HoldsTheVolumeOfABentBar)
{
    const BarBend bar;
    DeformationOptions free;
    ASSERT_LT(bar.volume_ratio(deform(bar.mesh, bar.handle, bar.fixed, bar.bend, free)), 0.9);
    for (Method m : {Method::Surface, Method::Volumetric})
        for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
            for (ConstraintMode c : {ConstraintMode::Soft, ConstraintMode::Hard})
            {
                Deformer deformer(bar.mesh, held(m, i, c));
                deformer.set_constraints(bar.handle, bar.fixed);
                RefinementStatistics statistics;
                const Positions x = deformer.deform(bar.bend, &statistics);
                EXPECT_NEAR(bar.volume_ratio(x), 1.0, kVolumeExact)
                    << to_string(m) << ", " << to_string(i) << ", " << to_string(c);
                EXPECT_GT(statistics.volume_solves, 1) << "one solve cannot also make it stationary";
            }
}

TEST(VolumeConstraint, SolutionIsTheConstrainedMinimiser)
{
    // Stationarity of E(x) − λ (V(x) − V(P)): the gradient of the surface energy
    //     ½ Σ_i ‖(L x)_i − T_i δ_i‖² + ½ Σ_{i∈H∪F} w_i ‖x_i − q_i‖²
    // over the free vertices is parallel to the volume's, and not zero (the constraint acts).
    const BarBend bar;
    for (ConstraintMode c : {ConstraintMode::Soft, ConstraintMode::Hard})
    {
        DeformationOptions o = held(Method::Surface, Interpolation::Slerp, c);
        o.handle_weight = 3.0;  // a weight ≠ 1 shows in the gradient
        Deformer deformer(bar.mesh, o);
        deformer.set_constraints(bar.handle, bar.fixed);
        const Positions x = deformer.deform(bar.bend);
        const auto& L = deformer.laplacian().L;
        const std::vector<Mat3> T = propagate(bar.bend, deformer.strength().strength, o.interpolation);
        const Positions& delta = deformer.laplacian_coordinates();
        Positions delta_prime(delta.rows(), 3);
        for (Eigen::Index i = 0; i < delta.rows(); ++i)
            delta_prime.row(i) = delta.row(i) * T[static_cast<std::size_t>(i)].transpose();
        Positions energy_gradient = L.transpose() * (L * x - delta_prime);
        const Positions P = positions(bar.mesh);
        std::vector<char> free(static_cast<std::size_t>(x.rows()), 1);
        for (int v : bar.handle)
        {
            if (c == ConstraintMode::Soft)
                energy_gradient.row(v) += o.handle_weight * (x.row(v) - bar.bend.apply(P.row(v).transpose()).transpose());
            free[static_cast<std::size_t>(v)] = c == ConstraintMode::Soft;
        }
        for (int v : bar.fixed)
        {
            if (c == ConstraintMode::Soft)
                energy_gradient.row(v) += o.fixed_weight * (x.row(v) - P.row(v));
            free[static_cast<std::size_t>(v)] = c == ConstraintMode::Soft;
        }
        Positions volume_gradient = Positions::Zero(x.rows(), 3);
        for (auto f : bar.mesh.faces())
        {
            std::array<int, 3> v{};
            int k = 0;
            for (auto h : bar.mesh.fv_range(f))
                v[static_cast<std::size_t>(k++)] = h.idx();
            for (int j = 0; j < 3; ++j)
            {
                const Vec3 b = x.row(v[(j + 1) % 3]), d = x.row(v[(j + 2) % 3]);
                volume_gradient.row(v[j]) += b.cross(d).transpose();
            }
        }
        for (std::size_t v = 0; v < free.size(); ++v)
            if (!free[v])
            {
                energy_gradient.row(static_cast<Eigen::Index>(v)).setZero();
                volume_gradient.row(static_cast<Eigen::Index>(v)).setZero();
            }
        const double along = (energy_gradient.array() * volume_gradient.array()).sum() /
                             volume_gradient.squaredNorm();
        const double across = (energy_gradient - along * volume_gradient).norm();
        EXPECT_GT(along, 0.0) << to_string(c) << ": the multiplier pushes outward";
        EXPECT_LT(across, kStationary * energy_gradient.norm()) << to_string(c);
        EXPECT_GT(energy_gradient.norm(), 1e-3 * (L.transpose() * delta_prime).norm())
            << to_string(c) << ": the unconstrained minimiser would have a zero gradient";
    }
}

TEST(VolumeConstraint, KeepsTheIdentityAndRigidMotionsExact)
{
    // Both keep the volume, so the constraint changes nothing.
    const BarBend bar;
    for (Method m : {Method::Surface, Method::Volumetric})
        for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
        {
            Deformer deformer(bar.mesh, held(m, i));
            deformer.set_constraints(bar.handle, bar.fixed);
            const Positions P = positions(bar.mesh);
            EXPECT_LT(max_distance(deformer.deform(HandleTransform{}), P), kExact * diagonal(P))
                << to_string(m) << ", " << to_string(i);
            const auto r = test::rigid_motion(bar.mesh, bar.handle, bar.fixed,
                                              HandleTransform::rotation_about({0.3, -1, 2}, 110, {4, 0, 0}, {1, -2, 0.5}));
            EXPECT_LT(max_distance(deformer.deform(r.transforms, r.handle_targets, r.fixed_targets), r.expected),
                      kExact * diagonal(r.expected))
                << to_string(m) << ", " << to_string(i);
        }
}

TEST(VolumeConstraint, EveryBackEndAndPosePathAgree)
{
    const BarBend bar;
    for (Method m : {Method::Surface, Method::Volumetric})
        for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
        {
            DeformationOptions o = held(m, i);
            o.solver = SolverKind::LU;
            const Positions reference = deform(bar.mesh, bar.handle, bar.fixed, bar.bend, o);
            for (SolverKind s : available_solvers())
            {
                o.solver = s;
                Deformer deformer(bar.mesh, o);
                deformer.set_constraints(bar.handle, bar.fixed);
                EXPECT_LT(max_distance(deformer.deform(bar.bend), reference), kExact * diagonal(reference))
                    << to_string(m) << ", " << to_string(s) << ", " << to_string(i);
                // The general solve, with the transforms and targets of the pose.
                const auto T = propagate(bar.bend, deformer.strength().strength, i);
                const Positions P = positions(bar.mesh);
                Positions q(bar.handle.size(), 3), f(bar.fixed.size(), 3);
                for (std::size_t k = 0; k < bar.handle.size(); ++k)
                    q.row(k) = bar.bend.apply(P.row(bar.handle[k]).transpose()).transpose();
                for (std::size_t k = 0; k < bar.fixed.size(); ++k)
                    f.row(k) = P.row(bar.fixed[k]);
                EXPECT_LT(max_distance(deformer.deform(T, q, f), reference), kExact * diagonal(reference))
                    << to_string(m) << ", " << to_string(s) << ", " << to_string(i);
            }
        }
}

TEST(VolumeConstraint, EachPartKeepsItsOwnVolume)
{
    // Two bars, both bent (by one handle over both right ends): one multiplier each.
    const Mesh mesh = two_bars();
    const int n = static_cast<int>(mesh.n_vertices()) / 2;
    const VertexIndices handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 9.0; });
    const VertexIndices fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1.0; });
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 90, {9.5, 2, 0});
    Deformer deformer(mesh, held());
    deformer.set_constraints(handle, fixed);
    const Positions x = deformer.deform(bend);
    const Positions P = positions(mesh);
    for (const auto& in_part : {std::function<bool(int)>([n](int v) { return v < n; }),
                                std::function<bool(int)>([n](int v) { return v >= n; })})
        EXPECT_NEAR(part_volume(mesh, x, in_part) / part_volume(mesh, P, in_part), 1.0, kVolumeExact);
}

TEST(VolumeConstraint, APartHeldEverywhereIsLeftAsItIs)
{
    // The second bar lies outside the region of interest: nothing of it can move, so its volume
    // is not asked of it; the first bar's is held.
    const Mesh mesh = two_bars();
    const int n = static_cast<int>(mesh.n_vertices()) / 2;
    const VertexIndices handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 9.0 && p.y() < 2; });
    const VertexIndices fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1.0 && p.y() < 2; });
    VertexIndices region(static_cast<std::size_t>(n));
    std::iota(region.begin(), region.end(), 0);
    Deformer deformer(mesh, held());
    deformer.set_constraints(handle, fixed, region);
    const Positions x = deformer.deform(HandleTransform::rotation_about({0, 0, 1}, 90, {9.5, 0, 0}));
    const Positions P = positions(mesh);
    EXPECT_NEAR(part_volume(mesh, x, [n](int v) { return v < n; }) /
                    part_volume(mesh, P, [n](int v) { return v < n; }),
                1.0, kVolumeExact);
    EXPECT_EQ(x.bottomRows(n), P.bottomRows(n));
}

TEST(VolumeConstraint, RefinementHoldsItInEveryStep)
{
    const BarBend bar;
    for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
    {
        DeformationOptions o = held(Method::Surface, i);
        o.rotation_iterations = 3;
        Deformer deformer(bar.mesh, o);
        deformer.set_constraints(bar.handle, bar.fixed);
        RefinementStatistics statistics;
        const Positions x = deformer.deform(bar.bend, &statistics);
        EXPECT_NEAR(bar.volume_ratio(x), 1.0, kVolumeExact) << to_string(i);
        EXPECT_EQ(statistics.iterations, 3);
        EXPECT_GE(statistics.volume_solves, 4) << "the first solve and each refinement's";
    }
}

TEST(VolumeConstraint, AMeshWithABoundaryIsRefused)
{
    DeformationOptions o = held();
    try
    {
        Deformer deformer(make_grid(4, 4), o);  // 4 × 4 squares: 16 boundary edges
        FAIL() << "expected InvalidInput";
    }
    catch (const InvalidInput& e)
    {
        EXPECT_NE(std::string(e.what()).find("closed mesh"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("16 boundary edges"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace lapdeform
