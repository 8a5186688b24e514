// The comparison protocol: every scheme makes the same edit, the soft-constraint weights are
// raised together until the handle errors agree, and each row is what a session of its own
// options gives.

#include "test_meshes.h"

#include <lapdeform/compare.h>
#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace lapdeform {
namespace {

constexpr double kRoundoff = 1e-10;  // what remains of 0 after a solve, relative to the diagonal

using test::vertices_where;

// A bar along x (10 × 1 × 1): the handle its right end, the fixed set its left end.
struct BarEdit
{
    Mesh mesh = make_bar(10.0, 1.0, 20, 3).mesh;
    ComparisonEdit edit;

    explicit BarEdit(const HandleTransform& transform)
    {
        edit.handle = vertices_where(mesh, [](const Vec3& p) { return p.x() > 10.0 - 1e-9; });
        edit.fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1e-9; });
        edit.transform = transform;
    }
};

DeformationOptions scheme(Weighting weighting, Interpolation interpolation, bool clamp = false)
{
    DeformationOptions o;
    o.laplacian.weighting = weighting;
    o.laplacian.clamp_negative = clamp;
    o.interpolation = interpolation;
    return o;
}

// Uniform, cotangent (plain and clamped) and mean-value weights, each blended and slerped.
std::vector<DeformationOptions> every_scheme()
{
    std::vector<DeformationOptions> schemes;
    for (Interpolation i : {Interpolation::MatrixBlend, Interpolation::Slerp})
    {
        schemes.push_back(scheme(Weighting::Uniform, i));
        schemes.push_back(scheme(Weighting::Cotangent, i));
        schemes.push_back(scheme(Weighting::Cotangent, i, true));
        schemes.push_back(scheme(Weighting::MeanValue, i));
    }
    return schemes;
}

// A bend of 90° about the bar's middle, which every scheme meets differently.
HandleTransform bend() { return HandleTransform::rotation_about(Vec3::UnitZ(), 90.0, Vec3(5.0, 0.0, 0.0)); }

double spread(const ComparisonTable& table)
{
    double lo = table.rows.front().metrics.handle_error_rms, hi = lo;
    for (const ComparisonRow& row : table.rows)
    {
        lo = std::min(lo, row.metrics.handle_error_rms);
        hi = std::max(hi, row.metrics.handle_error_rms);
    }
    return hi - lo;
}

TEST(Compare, IdentityGivesZeroHandleErrorAndUnitVolumeForEveryScheme)
{
    const BarEdit bar{HandleTransform{}};
    ComparisonOptions o;
    o.keep_positions = true;
    const ComparisonTable table = compare(bar.mesh, bar.edit, every_scheme(), o);
    ASSERT_EQ(table.rows.size(), 8u);
    ASSERT_EQ(table.rounds.size(), 1u) << "nothing to disagree on: no weight is raised";
    const Positions rest = positions(bar.mesh);
    for (const ComparisonRow& row : table.rows)
    {
        EXPECT_LT(row.metrics.handle_error_max, kRoundoff);
        ASSERT_TRUE(row.metrics.volume_ratio.has_value());
        EXPECT_NEAR(*row.metrics.volume_ratio, 1.0, kRoundoff);
        EXPECT_LT(row.metrics.detail_residual, kRoundoff);
        EXPECT_LT(test::max_distance(row.positions, rest), kRoundoff * test::diagonal(rest));
        EXPECT_EQ(row.options.handle_weight, 1.0);
    }
}

TEST(Compare, HandleErrorsAgreeWithinTheToleranceAfterRaisingTheWeights)
{
    const BarEdit bar{bend()};
    ComparisonOptions o;
    o.agreement = 1e-6;  // tighter than the schemes' errors at weight 1, so the weights rise
    const ComparisonTable table = compare(bar.mesh, bar.edit, every_scheme(), o);
    ASSERT_GT(table.rounds.size(), 1u);
    for (std::size_t k = 0; k + 1 < table.rounds.size(); ++k)
    {
        EXPECT_GT(table.rounds[k].spread, o.agreement) << "round " << k << " did not need a raise";
        EXPECT_EQ(table.rounds[k + 1].handle_weight, table.rounds[k].handle_weight * o.weight_factor);
    }
    EXPECT_LE(spread(table), o.agreement);
    EXPECT_EQ(table.rounds.back().spread, spread(table));
    // Every row has the weights the last round settled on: one strength for all.
    const double weight = std::pow(o.weight_factor, static_cast<double>(table.rounds.size() - 1));
    for (const ComparisonRow& row : table.rows)
    {
        EXPECT_EQ(row.options.handle_weight, weight);
        EXPECT_EQ(row.options.fixed_weight, weight);
    }
}

TEST(Compare, RowIsWhatASessionOfItsOptionsGives)
{
    const BarEdit bar{bend()};
    ComparisonOptions o;
    o.agreement = 1e-6;
    o.keep_positions = true;
    const ComparisonTable table = compare(bar.mesh, bar.edit, every_scheme(), o);
    for (const ComparisonRow& row : table.rows)
    {
        Deformer deformer(bar.mesh, row.options);
        deformer.set_constraints(bar.edit.handle, bar.edit.fixed);
        const Positions x = deformer.deform(bar.edit.transform);
        EXPECT_EQ(test::max_distance(x, row.positions), 0.0);
        const DeformationMetrics m = measure_deformation(bar.mesh, x, bar.edit.handle, table.targets);
        EXPECT_EQ(m.handle_error_rms, row.metrics.handle_error_rms);
        EXPECT_EQ(m.arap_energy, row.metrics.arap_energy);
    }
    // The targets are the handle's rest points moved by the edit.
    for (std::size_t k = 0; k < bar.edit.handle.size(); ++k)
        EXPECT_LT((table.targets.row(static_cast<Eigen::Index>(k)).transpose() -
                   bar.edit.transform.apply(point(bar.mesh, Mesh::VertexHandle(bar.edit.handle[k]))))
                      .norm(),
                  kRoundoff);
}

TEST(Compare, SchemeComparedWithItselfGivesIdenticalRows)
{
    const BarEdit bar{bend()};
    ComparisonOptions o;
    o.keep_positions = true;
    const DeformationOptions cotan = scheme(Weighting::Cotangent, Interpolation::Slerp);
    const ComparisonTable table = compare(bar.mesh, bar.edit, {cotan, cotan}, o);
    ASSERT_EQ(table.rows.size(), 2u);
    ASSERT_EQ(table.rounds.size(), 1u);
    EXPECT_EQ(table.rounds.front().spread, 0.0);
    const ComparisonRow &a = table.rows[0], &b = table.rows[1];
    EXPECT_EQ(test::max_distance(a.positions, b.positions), 0.0);
    EXPECT_EQ(a.metrics.handle_error_rms, b.metrics.handle_error_rms);
    EXPECT_EQ(a.metrics.detail_residual, b.metrics.detail_residual);
    EXPECT_EQ(a.metrics.volume_ratio, b.metrics.volume_ratio);
    EXPECT_EQ(a.metrics.arap_energy, b.metrics.arap_energy);
}

TEST(Compare, RowOrderFollowsTheInput)
{
    const BarEdit bar{bend()};
    const std::vector<DeformationOptions> forward = every_scheme();
    const std::vector<DeformationOptions> backward(forward.rbegin(), forward.rend());
    const ComparisonTable f = compare(bar.mesh, bar.edit, forward);
    const ComparisonTable b = compare(bar.mesh, bar.edit, backward);
    ASSERT_EQ(f.rows.size(), forward.size());
    ASSERT_EQ(b.rows.size(), forward.size());
    for (std::size_t k = 0; k < forward.size(); ++k)
    {
        const ComparisonRow& row = f.rows[k];
        const ComparisonRow& mirror = b.rows[forward.size() - 1 - k];
        EXPECT_EQ(row.options.laplacian.weighting, forward[k].laplacian.weighting);
        EXPECT_EQ(row.options.laplacian.clamp_negative, forward[k].laplacian.clamp_negative);
        EXPECT_EQ(row.options.interpolation, forward[k].interpolation);
        EXPECT_EQ(row.metrics.handle_error_rms, mirror.metrics.handle_error_rms);
        EXPECT_EQ(row.metrics.detail_residual, mirror.metrics.detail_residual);
    }
}

TEST(Compare, HardConstraintsMeetTheTargetsInOneRound)
{
    const BarEdit bar{bend()};
    std::vector<DeformationOptions> schemes = every_scheme();
    for (DeformationOptions& s : schemes)
        s.constraints = ConstraintMode::Hard;
    const ComparisonTable table = compare(bar.mesh, bar.edit, schemes);
    EXPECT_EQ(table.rounds.size(), 1u);
    for (const ComparisonRow& row : table.rows)
        EXPECT_LT(row.metrics.handle_error_max, kRoundoff);
}

TEST(Compare, GivenGraphIsTheOneEveryVolumetricRowUses)
{
    Mesh sphere = make_icosphere(2);
    ComparisonEdit edit;
    edit.handle = vertices_where(sphere, [](const Vec3& p) { return p.z() > 0.8; });
    edit.fixed = vertices_where(sphere, [](const Vec3& p) { return p.z() < -0.8; });
    edit.transform = HandleTransform::rotation_about(Vec3::UnitX(), 30.0);
    // A graph of other options than the schemes': no outer shell and a coarser lattice. Rows
    // that used it differ from rows on the default graph and equal rows that build it themselves.
    VolumetricGraphOptions other;
    other.outer_max_offset = 0.0;
    other.lattice_spacing = 2.0;
    const VolumetricGraph graph = volumetric_graph(sphere, other);
    DeformationOptions vgl;
    vgl.method = Method::Volumetric;
    const DeformationOptions surface = scheme(Weighting::Cotangent, Interpolation::Slerp);
    ComparisonOptions given;
    given.graph = &graph;
    const ComparisonTable with_given = compare(sphere, edit, {vgl, surface}, given);
    DeformationOptions vgl_other = vgl;
    vgl_other.graph = other;
    const ComparisonTable with_other = compare(sphere, edit, {vgl_other, surface});
    const ComparisonTable with_default = compare(sphere, edit, {vgl, surface});
    ASSERT_EQ(with_given.rows.size(), 2u);
    for (std::size_t k = 0; k < with_given.rows.size(); ++k)
    {
        EXPECT_EQ(with_given.rows[k].metrics.handle_error_rms, with_other.rows[k].metrics.handle_error_rms);
        EXPECT_EQ(with_given.rows[k].metrics.volume_ratio, with_other.rows[k].metrics.volume_ratio);
    }
    EXPECT_EQ(with_given.rows[0].options.method, Method::Volumetric);
    EXPECT_NE(with_given.rows[0].metrics.volume_ratio, with_default.rows[0].metrics.volume_ratio);
    // The surface row has no graph: the given one changes nothing there.
    EXPECT_EQ(with_given.rows[1].metrics.volume_ratio, with_default.rows[1].metrics.volume_ratio);
}

TEST(Compare, RefusesWhatCannotBeCompared)
{
    const BarEdit bar{bend()};
    const std::vector<DeformationOptions> one{DeformationOptions{}};
    const auto refused = [&](const ComparisonEdit& edit, const std::vector<DeformationOptions>& schemes,
                             const ComparisonOptions& o, const std::string& reason) {
        try
        {
            compare(bar.mesh, edit, schemes, o);
            ADD_FAILURE() << "accepted; expected: " << reason;
        }
        catch (const InvalidInput& e)
        {
            EXPECT_NE(std::string(e.what()).rfind("compare: ", 0), 0u) << "names the function: " << e.what();
            EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
        }
    };
    refused(bar.edit, {}, {}, "no scheme");
    DeformationOptions stronger;
    stronger.handle_weight = 10.0;
    refused(bar.edit, {DeformationOptions{}, stronger}, {}, "weights differ");
    ComparisonEdit edit = bar.edit;
    edit.handle.clear();
    refused(edit, one, {}, "empty");
    for (auto v : bar.mesh.vertices())
        edit.handle.push_back(v.idx());
    edit.fixed.clear();
    refused(edit, one, {}, "every vertex");
    edit = bar.edit;
    edit.handle.push_back(static_cast<int>(bar.mesh.n_vertices()));
    refused(edit, one, {}, "out of range");
    ComparisonOptions o;
    o.timed_poses = 0;
    refused(bar.edit, one, o, "pose");
    o = {};
    o.weight_factor = 1.0;
    refused(bar.edit, one, o, "factor");
    o = {};
    o.agreement = -1.0;
    refused(bar.edit, one, o, "tolerance");
    o.agreement = std::nan("");
    refused(bar.edit, one, o, "tolerance");
}

TEST(Compare, PositionsOnlyWhenAsked)
{
    const BarEdit bar{bend()};
    const std::vector<DeformationOptions> one{DeformationOptions{}};
    EXPECT_EQ(compare(bar.mesh, bar.edit, one).rows.front().positions.rows(), 0);
    ComparisonOptions o;
    o.keep_positions = true;
    EXPECT_EQ(compare(bar.mesh, bar.edit, one, o).rows.front().positions.rows(),
              static_cast<Eigen::Index>(bar.mesh.n_vertices()));
}

}  // namespace
}  // namespace lapdeform
