// The Volumetric Graph Laplacian as a deformation: the same invariants as the surface method,
// and the volume it is for.

#include "test_meshes.h"
#include "test_printers.h"
#include "test_solvers.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <tuple>

namespace lapdeform {
namespace {

constexpr double kExact = 1e-9;  // relative to the bounding-box diagonal

using test::diagonal;
using test::max_distance;

// A bar along x (10 × 1 × 1), handle = its right end, fixed = its left end.
struct BarCase
{
    Mesh mesh = make_bar(10.0, 1.0, 30, 4).mesh;
    VertexIndices handle, fixed;

    BarCase()
    {
        for (auto v : mesh.vertices())
        {
            if (point(mesh, v).x() > 9.0)
                handle.push_back(v.idx());
            else if (point(mesh, v).x() < 1.0)
                fixed.push_back(v.idx());
        }
    }

    Vec3 handle_centroid() const
    {
        Vec3 c = Vec3::Zero();
        for (int i : handle)
            c += point(mesh, Mesh::VertexHandle(i));
        return c / static_cast<double>(handle.size());
    }
};

DeformationOptions volumetric(Interpolation interpolation = Interpolation::Slerp,
                              GraphEnergy energy = GraphEnergy::Laplacian,
                              double shell_fraction = 1.0)
{
    DeformationOptions o;
    o.method = Method::Volumetric;
    o.interpolation = interpolation;
    o.graph_energy = energy;
    o.graph.shell_fraction = shell_fraction;
    return o;
}

// The deformer's largest distance from a rigid motion of every constraint, which it must reproduce.
double rigid_motion_error(const Deformer& deformer, const BarCase& bar)
{
    const auto r = test::rigid_motion(bar.mesh, bar.handle, bar.fixed,
                                      HandleTransform::rotation_about({0.3, -1, 2}, 110, {4, 0, 0}, {1, -2, 0.5}));
    return max_distance(deformer.deform(r.transforms, r.handle_targets, r.fixed_targets), r.expected) /
           diagonal(r.expected);
}

// The invariants hold for either graph term, on the unsimplified graph and on one whose shells
// have a quarter of the surface's vertices.
class VolumetricEnergy : public ::testing::TestWithParam<std::tuple<GraphEnergy, double>>
{
  protected:
    static DeformationOptions volumetric(Interpolation interpolation)
    {
        return lapdeform::volumetric(interpolation, std::get<0>(GetParam()), std::get<1>(GetParam()));
    }
};

TEST_P(VolumetricEnergy, IdentityReturnsTheInput)
{
    const BarCase bar;
    for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
    {
        const Positions x = deform(bar.mesh, bar.handle, bar.fixed, HandleTransform{}, volumetric(i));
        EXPECT_LT(max_distance(x, positions(bar.mesh)), kExact * diagonal(x)) << to_string(i);
    }
}

TEST_P(VolumetricEnergy, RigidMotionOfEveryConstraintIsReproducedExactly)
{
    // The graph's interior points take the rotation too: every term vanishes at the rigid motion.
    const BarCase bar;
    for (ConstraintMode mode : {ConstraintMode::Soft, ConstraintMode::Hard})
    {
        DeformationOptions o = volumetric(Interpolation::Slerp);
        o.constraints = mode;
        Deformer deformer(bar.mesh, o);
        deformer.set_constraints(bar.handle, bar.fixed);
        EXPECT_LT(rigid_motion_error(deformer, bar), kExact) << to_string(mode);
    }
}

TEST_P(VolumetricEnergy, RefinementKeepsTheIdentityAndRigidMotionsExact)
{
    // The local step fits every graph point's rotation: I at rest, the motion's rotation under
    // a rigid motion, where every term vanishes again.
    const BarCase bar;
    for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
    {
        DeformationOptions o = volumetric(i);
        o.rotation_iterations = 2;
        Deformer deformer(bar.mesh, o);
        deformer.set_constraints(bar.handle, bar.fixed);
        const Positions x = deformer.deform(HandleTransform{});
        EXPECT_LT(max_distance(x, positions(bar.mesh)), kExact * diagonal(x)) << to_string(i);
        EXPECT_LT(rigid_motion_error(deformer, bar), kExact) << to_string(i);
    }
}

TEST_P(VolumetricEnergy, SetRefinementEqualsConstructingWithIt)
{
    // Refinement turned on and off again in a factored session gives what a session built with
    // it gives: the rotation weights and the blend's basis (now over every graph point) follow.
    const BarCase bar;
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 90, bar.handle_centroid());
    for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
    {
        DeformationOptions o = volumetric(i);
        Deformer session(bar.mesh, o);
        session.set_constraints(bar.handle, bar.fixed);
        const Positions explicit_x = session.deform(bend);
        const double size = diagonal(explicit_x);
        session.set_refinement(3);
        o.rotation_iterations = 3;
        Deformer built(bar.mesh, o);
        built.set_constraints(bar.handle, bar.fixed);
        const Positions refined = built.deform(bend);
        EXPECT_GT(max_distance(refined, explicit_x), 1e-6 * size) << to_string(i);
        EXPECT_LT(max_distance(session.deform(bend), refined), kExact * size) << to_string(i);
        session.set_refinement(0);
        EXPECT_LT(max_distance(session.deform(bend), explicit_x), kExact * size) << to_string(i);
    }
}

TEST_P(VolumetricEnergy, EveryBackEndAndPosePathAgree)
{
    const BarCase bar;
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 90, bar.handle_centroid());
    for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
    {
        DeformationOptions o = volumetric(i);
        o.solver = SolverKind::LU;
        const Positions reference = deform(bar.mesh, bar.handle, bar.fixed, bend, o);
        for (SolverKind s : available_solvers())
        {
            o.solver = s;
            Deformer deformer(bar.mesh, o);
            deformer.set_constraints(bar.handle, bar.fixed);
            EXPECT_LT(max_distance(deformer.deform(bend), reference), kExact * diagonal(reference))
                << to_string(s) << ", " << to_string(i);
            // The general solve, with the per-vertex transforms the pose path used.
            const auto T = propagate(bend, deformer.strength().strength, i);
            Positions q(bar.handle.size(), 3), f(bar.fixed.size(), 3);
            for (std::size_t k = 0; k < bar.handle.size(); ++k)
                q.row(k) = bend.apply(point(bar.mesh, Mesh::VertexHandle(bar.handle[k]))).transpose();
            for (std::size_t k = 0; k < bar.fixed.size(); ++k)
                f.row(k) = point(bar.mesh, Mesh::VertexHandle(bar.fixed[k])).transpose();
            EXPECT_LT(max_distance(deformer.deform(T, q, f), reference), kExact * diagonal(reference))
                << to_string(s) << ", " << to_string(i);
        }
    }
}

TEST_P(VolumetricEnergy, KeepsMoreVolumeThanTheSurfaceOnABend)
{
    // The 90° bend the method is for: the surface alone loses volume where the bar turns.
    const BarCase bar;
    const auto bend = HandleTransform::rotation_about({0, 0, 1}, 90, bar.handle_centroid());
    DeformationOptions surface;
    const Positions xs = deform(bar.mesh, bar.handle, bar.fixed, bend, surface);
    const Positions xv = deform(bar.mesh, bar.handle, bar.fixed, bend, volumetric(Interpolation::Slerp));
    const auto volume = [&](const Positions& x) {
        return *measure_deformation(bar.mesh, x, {}, Positions(0, 3)).volume_ratio;
    };
    const double vs = volume(xs);
    const double vv = volume(xv);
    EXPECT_LT(vs, 0.95) << "the surface method should lose volume on this bend";
    constexpr double kMargin = 0.02;  // vgl must be closer to 1 by at least this much
    EXPECT_LT(std::abs(vv - 1.0) + kMargin, std::abs(vs - 1.0)) << "surface " << vs << ", vgl " << vv;
}

INSTANTIATE_TEST_SUITE_P(Volumetric, VolumetricEnergy,
                         ::testing::Combine(::testing::Values(GraphEnergy::Laplacian, GraphEnergy::Edges),
                                            ::testing::Values(1.0, 0.25)));

TEST(Volumetric, RotationRefinementKeepsMoreVolumeOnATwist)
{
    // The generated bar (658 vertices) twisted by 180° about its axis, its end held: the explicit
    // transforms turn each cross-section by its strength's share of the twist, and the solved
    // bar thins. Refitting the rotations to the solution keeps more of its volume: much more
    // with the edge energy, a little with the surface term alone (measured: 5.9 → 3.6 % lost
    // with edges and 3 iterations, 9.8 → 9.1 % with the surface and 10).
    constexpr double kMargin = 0.005;  // of V'/V: the least gain asserted
    const Mesh mesh = make_bar().mesh;
    VertexIndices handle, fixed;
    for (auto v : mesh.vertices())
    {
        if (point(mesh, v).x() > 9.0)
            handle.push_back(v.idx());
        else if (point(mesh, v).x() < 1.0)
            fixed.push_back(v.idx());
    }
    Vec3 centroid = Vec3::Zero();
    for (int i : handle)
        centroid += point(mesh, Mesh::VertexHandle(i)) / static_cast<double>(handle.size());
    const auto twist = HandleTransform::rotation_about({1, 0, 0}, 180, centroid);
    const auto loss = [&](DeformationOptions o, int iterations) {
        o.rotation_iterations = iterations;
        const Positions x = deform(mesh, handle, fixed, twist, o);
        return std::abs(1.0 - *measure_deformation(mesh, x, {}, Positions(0, 3)).volume_ratio);
    };
    const DeformationOptions edges = volumetric(Interpolation::Slerp, GraphEnergy::Edges);
    EXPECT_LT(loss(edges, 3), loss(edges, 0) - 4 * kMargin);
    const DeformationOptions surface;
    EXPECT_LT(loss(surface, 10), loss(surface, 0) - kMargin);
}

TEST(Volumetric, TheEdgeEnergyFactorsOneRingOfTheGraph)
{
    // KᵀK of the edge term is the graph's weighted Laplacian, of the Laplacian term L_Gᵀ L_G:
    // the same unknowns, a sparser matrix, a sparser factor.
    const BarCase bar;
    const VolumetricGraph graph = volumetric_graph(bar.mesh);
    double nonzeros[2] = {0.0, 0.0};
    for (GraphEnergy energy : {GraphEnergy::Laplacian, GraphEnergy::Edges})
    {
        Deformer deformer(bar.mesh, graph, volumetric(Interpolation::Slerp, energy));
        deformer.set_constraints(bar.handle, bar.fixed);
        EXPECT_EQ(deformer.unknowns(), graph.points.rows());
        nonzeros[energy == GraphEnergy::Edges] = deformer.solver().factor_nonzeros();
    }
    EXPECT_LT(nonzeros[1], nonzeros[0]);
}

TEST(Volumetric, TheGraphIsBuiltOnceAndCanBeShared)
{
    const BarCase bar;
    const DeformationOptions o = volumetric();
    const VolumetricGraph graph = volumetric_graph(bar.mesh, o.graph);
    Deformer shared(bar.mesh, graph, o);
    Deformer own(bar.mesh, o);
    ASSERT_NE(own.graph(), nullptr);
    EXPECT_EQ(own.graph()->points, graph.points);
    shared.set_constraints(bar.handle, bar.fixed);
    own.set_constraints(bar.handle, bar.fixed);
    EXPECT_EQ(own.unknowns(), graph.points.rows());  // soft constraints: every point is unknown
    const auto bend = HandleTransform::rotation_about({0, 1, 0}, 45, bar.handle_centroid());
    EXPECT_EQ(shared.deform(bend), own.deform(bend));
    // Only the surface is the output.
    EXPECT_EQ(own.deform(bend).rows(), static_cast<Eigen::Index>(bar.mesh.n_vertices()));
}

TEST(Volumetric, AGraphOfAnotherMeshOrMethodIsInvalidInput)
{
    const BarCase bar;
    const VolumetricGraph sphere_graph = volumetric_graph(make_icosphere(2));
    EXPECT_THROW(Deformer(bar.mesh, sphere_graph, volumetric()), InvalidInput);
    EXPECT_THROW(Deformer(bar.mesh, volumetric_graph(bar.mesh), DeformationOptions{}), InvalidInput);
    DeformationOptions heavy = volumetric();
    heavy.graph_weight = 0.0;
    EXPECT_THROW(Deformer(bar.mesh, heavy), InvalidInput);
}

TEST(Volumetric, AnOpenMeshIsRefusedWithTheReason)
{
    try
    {
        Deformer(make_grid(4, 4), volumetric());
        FAIL() << "an open mesh has no inside";
    }
    catch (const InvalidInput& e)
    {
        EXPECT_NE(std::string(e.what()).find("open"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace lapdeform
