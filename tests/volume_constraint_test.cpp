// The volume constraint (DeformationOptions::preserve_volume): every part's volume held exactly,
// the solution the energy's constrained minimiser, and the invariants of the unconstrained solve.

#include "test_meshes.h"
#include "test_printers.h"
#include "test_solvers.h"

#include <lapdeform/bvh.h>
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

using test::diagonal;
using test::max_distance;
using test::vertices_where;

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
        for (const auto& [a, b, c] : triangles_of(bar))
            faces.push_back({a + copy * n, b + copy * n, c + copy * n});
    }
    return test::make_mesh(points, faces);
}

// `mesh` with every triangle's orientation reversed (inward-facing: a negative volume), and an
// isolated vertex appended if `isolated`.
Mesh variant(const Mesh& mesh, bool reversed, bool isolated)
{
    std::vector<Vec3> points;
    for (auto v : mesh.vertices())
        points.push_back(point(mesh, v));
    if (isolated)
        points.push_back({5, 3, 3});
    std::vector<std::array<int, 3>> faces = triangles_of(mesh);
    if (reversed)
        for (auto& t : faces)
            std::swap(t[1], t[2]);
    return test::make_mesh(points, faces);
}

// The signed volume of the faces whose first vertex satisfies `in_part`.
double part_volume(const Mesh& mesh, const Positions& x, const std::function<bool(int)>& in_part)
{
    double six = 0.0;
    for (const auto& [a, b, c] : triangles_of(mesh))
        if (in_part(a))
            six += Vec3(x.row(a)).dot(Vec3(x.row(b)).cross(Vec3(x.row(c))));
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
                PoseStatistics statistics;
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
        for (const auto& t : triangles_of(bar.mesh))
            for (int j = 0; j < 3; ++j)
            {
                const Vec3 next = x.row(t[(j + 1) % 3]), last = x.row(t[(j + 2) % 3]);
                volume_gradient.row(t[j]) += next.cross(last).transpose();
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
                PoseStatistics statistics;
                EXPECT_LT(max_distance(deformer.deform(T, q, f, &statistics), reference), kExact * diagonal(reference))
                    << to_string(m) << ", " << to_string(s) << ", " << to_string(i);
                EXPECT_GT(statistics.volume_solves, 1);
            }
        }
}

TEST(VolumeConstraint, CommutesWithTranslatingTheProblem)
{
    // Volumes are measured from each part's centre, so an edit far from the origin keeps its
    // volume as exactly and gives the same shape, translated.
    const BarBend bar;
    const Vec3 offset(1e3, -2e3, 5e2);
    Positions far = positions(bar.mesh);
    far.rowwise() += offset.transpose();
    Mesh moved = bar.mesh;
    set_positions(moved, far);
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 90, Vec3(9.5, 0, 0) + offset);
    Positions expected = deform(bar.mesh, bar.handle, bar.fixed, bar.bend, held());
    expected.rowwise() += offset.transpose();
    const Positions x = deform(moved, bar.handle, bar.fixed, bend, held());
    EXPECT_NEAR(signed_volume(bar.mesh, x) / signed_volume(bar.mesh), 1.0, kVolumeExact);
    EXPECT_LT(max_distance(x, expected), kExact * diagonal(expected));
}

TEST(VolumeConstraint, HoldsAnInwardFacingMeshAndSkipsAnIsolatedVertex)
{
    const BarBend bar;
    const Mesh inward = variant(bar.mesh, true, true);
    ASSERT_LT(signed_volume(inward), 0.0);
    Deformer deformer(inward, held());
    deformer.set_constraints(bar.handle, bar.fixed);
    const Positions x = deformer.deform(bar.bend);
    EXPECT_NEAR(signed_volume(inward, x) / signed_volume(inward), 1.0, kVolumeExact);
    const auto isolated = static_cast<Eigen::Index>(inward.n_vertices()) - 1;
    EXPECT_EQ(x.row(isolated), positions(inward).row(isolated)) << "a vertex of no triangle stays";
    // The same shape as the outward mesh's, whose volume has the other sign.
    EXPECT_LT(max_distance(x.topRows(isolated), deform(bar.mesh, bar.handle, bar.fixed, bar.bend, held())),
              kExact * diagonal(x));
}

TEST(VolumeConstraint, EachPartKeepsItsOwnVolume)
{
    // Two bars bent by one handle over both right ends, about a pivot between them: they lose
    // different shares of their volume, so one multiplier for both could not hold each.
    const Mesh mesh = two_bars();
    const int n = static_cast<int>(mesh.n_vertices()) / 2;
    const VertexIndices handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 9.0; });
    const VertexIndices fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1.0; });
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 90, {9.5, 2, 0});
    const Positions P = positions(mesh);
    const std::function<bool(int)> first = [n](int v) { return v < n; };
    const std::function<bool(int)> second = [n](int v) { return v >= n; };
    const auto ratio = [&](const Positions& x, const std::function<bool(int)>& part) {
        return part_volume(mesh, x, part) / part_volume(mesh, P, part);
    };
    for (Method m : {Method::Surface, Method::Volumetric})
    {
        DeformationOptions free = held(m);
        free.preserve_volume = false;
        const Positions loose = deform(mesh, handle, fixed, bend, free);
        ASSERT_GT(std::abs(ratio(loose, first) - ratio(loose, second)), 1e-3) << to_string(m);
        const Positions x = deform(mesh, handle, fixed, bend, held(m));
        EXPECT_NEAR(ratio(x, first), 1.0, kVolumeExact) << to_string(m);
        EXPECT_NEAR(ratio(x, second), 1.0, kVolumeExact) << to_string(m);
    }
}

TEST(VolumeConstraint, APartWithEveryPointHeldKeepsWhatItIsGiven)
{
    // Hard constraints, the second bar all handle: scaled by 1.1 it has 1.331 of its volume and
    // nothing of it can move; the first bar, whose right end the handle moves, is held.
    const Mesh mesh = two_bars();
    const int n = static_cast<int>(mesh.n_vertices()) / 2;
    const VertexIndices handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 9.0 || p.y() > 2; });
    const VertexIndices fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1.0 && p.y() < 2; });
    const auto grow = HandleTransform::from_linear(1.1 * Mat3::Identity(), {5, 4, 0});
    Deformer deformer(mesh, held(Method::Surface, Interpolation::Slerp, ConstraintMode::Hard));
    deformer.set_constraints(handle, fixed);
    const Positions x = deformer.deform(grow);
    const Positions P = positions(mesh);
    const std::function<bool(int)> first = [n](int v) { return v < n; };
    const std::function<bool(int)> second = [n](int v) { return v >= n; };
    EXPECT_NEAR(part_volume(mesh, x, first) / part_volume(mesh, P, first), 1.0, kVolumeExact);
    EXPECT_NEAR(part_volume(mesh, x, second) / part_volume(mesh, P, second), 1.331, 1e-12);
}

TEST(VolumeConstraint, APartOutsideTheRegionStaysAtRest)
{
    // The second bar lies outside the region of interest: nothing of it moves; the first bar's
    // volume is held.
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
    // Every refinement's solve is held too (for vgl over every graph point the refinement needs).
    const BarBend bar;
    for (Method m : {Method::Surface, Method::Volumetric})
        for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
        {
            DeformationOptions o = held(m, i);
            Deformer deformer(bar.mesh, o);
            deformer.set_constraints(bar.handle, bar.fixed);
            PoseStatistics once;
            deformer.deform(bar.bend, &once);
            deformer.set_refinement(3);
            PoseStatistics statistics;
            const Positions x = deformer.deform(bar.bend, &statistics);
            EXPECT_NEAR(bar.volume_ratio(x), 1.0, kVolumeExact) << to_string(m) << ", " << to_string(i);
            EXPECT_EQ(statistics.iterations, 3);
            EXPECT_GE(statistics.volume_solves, once.volume_solves + 3) << "each refinement's solve";
            o.rotation_iterations = 3;
            EXPECT_LT(max_distance(deform(bar.mesh, bar.handle, bar.fixed, bar.bend, o), x), kExact * diagonal(x))
                << "a session built with the refinement";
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
