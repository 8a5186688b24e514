// Curve-driven editing: the curve constructions, arc-length targets, local transforms and their
// propagation as known answers, and the session's invariants (rest, rigid motions, a bend,
// retargeting on one factorisation).

#include "test_meshes.h"
#include "test_printers.h"

#include <lapdeform/curve.h>
#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>
#include <lapdeform/shapes.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace lapdeform {
namespace {

constexpr double kExact = 1e-9;     // relative to the bounding-box diagonal: rest and rigid motions
constexpr double kRounding = 1e-12; // values computed in a few floating-point operations
constexpr double kSoftBend = 5e-3;  // soft curve constraints of weight 1 on the bent bar, relative
                                    // to the diagonal (the energy trades them against the bend)
constexpr double kSoftDrag = 0.2;   // share of a drag that soft constraints of weight 1 leave
                                    // between a dragged bar end and its target

using test::diagonal;
using test::max_distance;
using test::vertices_where;

template <typename F> std::string error_of(F&& f)
{
    try
    {
        f();
    }
    catch (const InvalidInput& e)
    {
        return e.what();
    }
    return "no InvalidInput";
}

Polyline polyline(std::initializer_list<std::initializer_list<double>> rows)
{
    Polyline p(static_cast<Eigen::Index>(rows.size()),
               static_cast<Eigen::Index>(rows.begin()->size()));
    Eigen::Index i = 0;
    for (const auto& r : rows)
    {
        Eigen::Index j = 0;
        for (double v : r)
            p(i, j++) = v;
        ++i;
    }
    return p;
}

Positions rows_of(const Positions& P, const VertexIndices& ids)
{
    Positions out(static_cast<Eigen::Index>(ids.size()), 3);
    for (std::size_t k = 0; k < ids.size(); ++k)
        out.row(static_cast<Eigen::Index>(k)) = P.row(ids[k]);
    return out;
}

Polyline project(const Positions& P, const ScreenPlane& view)
{
    Polyline out(P.rows(), 2);
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        out.row(i) = view.project(P.row(i).transpose()).transpose();
    return out;
}

// ---- screen plane ----

TEST(CurveScreen, ViewsHaveRenderAxes)
{
    const ScreenPlane front = parse_screen_plane("front");
    EXPECT_NEAR((front.right - Vec3::UnitX()).norm(), 0.0, kRounding);
    EXPECT_NEAR((front.up - Vec3::UnitY()).norm(), 0.0, kRounding);
    EXPECT_NEAR((front.towards - Vec3::UnitZ()).norm(), 0.0, kRounding);
    const ScreenPlane side = parse_screen_plane("side"); // from +x: −z to the right
    EXPECT_NEAR((side.right + Vec3::UnitZ()).norm(), 0.0, kRounding);
    EXPECT_NEAR((side.up - Vec3::UnitY()).norm(), 0.0, kRounding);
    const ScreenPlane top = parse_screen_plane("top"); // from +y: −z up on the screen
    EXPECT_NEAR((top.right - Vec3::UnitX()).norm(), 0.0, kRounding);
    EXPECT_NEAR((top.up + Vec3::UnitZ()).norm(), 0.0, kRounding);
    const ScreenPlane oblique = parse_screen_plane("30,20");
    const Mat3 axes = (Mat3() << oblique.right, oblique.up, oblique.towards).finished();
    EXPECT_NEAR((axes.transpose() * axes - Mat3::Identity()).norm(), 0.0, kRounding);
    EXPECT_NEAR(axes.determinant(), 1.0, kRounding);
    const Vec3 p(0.3, -1.2, 2.5);
    EXPECT_NEAR((oblique.lift(oblique.project(p), oblique.towards.dot(p)) - p).norm(), 0.0,
                kRounding);
}

TEST(CurveScreen, BadViewsAreRefused)
{
    EXPECT_NE(error_of([] { parse_screen_plane("back"); }).find("'back'"), std::string::npos);
    EXPECT_NE(error_of([] { parse_screen_plane("0,91"); }).find("elevation"), std::string::npos);
}

// ---- curves from ids, waypoints and strokes ----

TEST(CurveConstruction, IdsAreCheckedForRangeRepeatsAndAdjacency)
{
    const Mesh grid = make_grid(4, 4); // vertex (i, j) is j·5 + i
    EXPECT_EQ(curve_from_ids(grid, {0, 1, 2, 7}), (VertexIndices{0, 1, 2, 7}));
    EXPECT_NE(error_of(
                  [&] {
                      curve_from_ids(grid, {0, 1, 0});
                  })
                  .find("vertex 0 is repeated"),
              std::string::npos);
    EXPECT_NE(error_of(
                  [&] {
                      curve_from_ids(grid, {0, 25});
                  })
                  .find("out of range"),
              std::string::npos);
    EXPECT_NE(error_of([&] { curve_from_ids(grid, {3}); }).find("at least 2"), std::string::npos);
    EXPECT_NE(error_of(
                  [&] {
                      curve_from_ids(grid, {0, 1, 3});
                  })
                  .find("vertices 1 and 3"),
              std::string::npos);
    EXPECT_EQ(curve_from_ids(grid, {0, 1, 3}, CurveAdjacency::Sequence), (VertexIndices{0, 1, 3}));
}

TEST(CurveConstruction, WaypointsAreJoinedByShortestPaths)
{
    const Mesh grid = make_grid(4, 4);
    // Along the bottom row, then up the right column: straight lines are the unique shortest paths.
    EXPECT_EQ(curve_from_waypoints(grid, {0, 4, 24}),
              (VertexIndices{0, 1, 2, 3, 4, 9, 14, 19, 24}));
    // Along the diagonal the quads are split on, one edge per quad.
    EXPECT_EQ(curve_from_waypoints(grid, {0, 24}), (VertexIndices{0, 6, 12, 18, 24}));
    EXPECT_NE(error_of(
                  [&] {
                      curve_from_waypoints(grid, {0, 4, 2});
                  })
                  .find("meets the curve again at vertex 3"),
              std::string::npos);
    EXPECT_NE(error_of(
                  [&] {
                      curve_from_waypoints(grid, {0, 0});
                  })
                  .find("follows itself"),
              std::string::npos);
    const Mesh apart = test::make_mesh(
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}}, {{0, 1, 2}, {3, 4, 5}});
    EXPECT_NE(error_of(
                  [&] {
                      curve_from_waypoints(apart, {0, 4});
                  })
                  .find("no path"),
              std::string::npos);
}

// A 4 × 4 sheet in z = 0 (vertices at integer x, y in [−2, 2]) in front of a 2 × 2 sheet in
// z = −1 (vertices at x, y in {−0.5, 0.5, 1.5}), every back vertex behind the front sheet.
Mesh two_sheets()
{
    Mesh mesh;
    auto add_sheet = [&](int n, double x0, double z)
    {
        const int first = static_cast<int>(mesh.n_vertices());
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
                mesh.add_vertex(Mesh::Point(x0 + i, x0 + j, z));
        auto v = [&](int i, int j) { return Mesh::VertexHandle(first + j * (n + 1) + i); };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
            {
                mesh.add_face(v(i, j), v(i + 1, j), v(i + 1, j + 1));
                mesh.add_face(v(i, j), v(i + 1, j + 1), v(i, j + 1));
            }
    };
    add_sheet(4, -2.0, 0.0);
    add_sheet(2, -0.5, -1.0);
    return mesh;
}

TEST(CurveConstruction, StrokePicksOnlyVisibleVerticesInStrokeOrder)
{
    const Mesh mesh = two_sheets();
    // y = 0.25 lies 0.25 from the front row y = 0 and from the back row y = 0.5.
    const Polyline stroke = polyline({{-3.0, 0.25}, {3.0, 0.25}});
    // From the front every back vertex is hidden: the front row, left to right.
    const VertexIndices front = curve_from_stroke(mesh, parse_screen_plane("front"), stroke, {0.3});
    EXPECT_EQ(front, (VertexIndices{10, 11, 12, 13, 14}));
    // From behind (screen x = −world x) the back row y = 0.5 is in front and hides the front
    // vertices at x = 0 and 1 (behind the back sheet); x = −2, −1 and 2 are seen past its edge.
    const ScreenPlane back = parse_screen_plane("180,0");
    EXPECT_NEAR((back.right + Vec3::UnitX()).norm(), 0.0, kRounding);
    const VertexIndices behind = curve_from_stroke(mesh, back, stroke, {0.3});
    // Screen x from −3 to 3 is world x from 3 to −3: 14 (x = 2), the back row 30, 29, 28 (x =
    // 1.5, 0.5, −0.5), then 11 (x = −1) and 10 (x = −2).
    EXPECT_EQ(behind, (VertexIndices{14, 30, 29, 28, 11, 10}));
    const std::vector<char> visible =
        visible_vertices(mesh, positions(mesh), parse_screen_plane("front"));
    for (int i = 25; i < 34; ++i)
        EXPECT_FALSE(visible[i]) << "back vertex " << i;
    EXPECT_NE(error_of(
                  [&]
                  {
                      curve_from_stroke(mesh, parse_screen_plane("front"),
                                        polyline({{9.0, 9.0}, {9.5, 9.0}}), {0.3});
                  })
                  .find("picks 0 visible vertices"),
              std::string::npos);
}

TEST(CurveConstruction, StrokeAcrossASpherePicksItsNearSide)
{
    const Mesh sphere = make_icosphere(3);
    const Positions P = positions(sphere);
    const double radius = 0.05;
    const VertexIndices picked = curve_from_stroke(sphere, parse_screen_plane("front"),
                                                   polyline({{-1.2, 0.0}, {1.2, 0.0}}), {radius});
    int hidden_near_stroke = 0;
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        if (std::abs(P(i, 1)) <= radius && P(i, 2) < -0.1)
            ++hidden_near_stroke;
    EXPECT_GT(hidden_near_stroke, 0); // the far side passes under the stroke too
    ASSERT_GE(picked.size(), 10u);
    for (std::size_t k = 0; k < picked.size(); ++k)
    {
        EXPECT_GT(P(picked[k], 2), -kRounding) << "vertex " << picked[k];
        if (k > 0)
        {
            EXPECT_LE(P(picked[k - 1], 0), P(picked[k], 0));
        }
    }
}

TEST(CurveConstruction, ThinStrokePicksOneVertexAStep)
{
    // Vertex (i, j) of the unit grid is j·11 + i; edges 1 and √2 long.
    const Mesh grid = make_grid(10, 6);
    const ScreenPlane front = parse_screen_plane("front");
    // y = 2.3 is 0.3 from row 2 and 0.7 from row 3: each sample's nearest vertex is on row 2.
    const Polyline along_row = polyline({{0.2, 2.3}, {9.8, 2.3}});
    VertexIndices row;
    for (int i = 0; i <= 10; ++i)
        row.push_back(22 + i);
    EXPECT_EQ(curve_from_stroke(grid, front, along_row), row);
    // At the same radius (the mean edge, the thin pick's default) a band takes both rows.
    const double edge = (70.0 + 66.0 + 60.0 * std::sqrt(2.0)) / 196.0;  // 70 + 66 sides, 60 diagonals
    StrokeOptions band{edge, StrokePick::Band};
    EXPECT_EQ(curve_from_stroke(grid, front, along_row, band).size(), 22u);
    // Along the quads' diagonals the curve is a path over the mesh's edges, corner to corner.
    const VertexIndices diagonal =
        curve_from_stroke(grid, front, polyline({{0.1, 0.1}, {5.9, 5.9}}));
    EXPECT_EQ(diagonal, (VertexIndices{0, 12, 24, 36, 48, 60, 72}));
    EXPECT_NO_THROW(curve_from_ids(grid, diagonal, CurveAdjacency::Path));
    // Drawn back and forth, a vertex is taken once, where the stroke first reaches it.
    EXPECT_EQ(curve_from_stroke(grid, front, polyline({{0.1, 2.0}, {2.1, 2.0}, {1.0, 2.0}, {1.0, 3.9}})),
              (VertexIndices{22, 23, 24, 34, 45}));
}

// ---- reading ----

TEST(CurveReading, PolylinesAndIdsKeepTheirOrder)
{
    std::istringstream target("# a target\n0 0\n\n1.5 -2   # a comment\n3 1e1\n");
    EXPECT_EQ(read_polyline(target, "t.txt"), polyline({{0, 0}, {1.5, -2}, {3, 10}}));
    std::istringstream space("0 0 0\n1 2 3\n");
    EXPECT_EQ(read_polyline(space, "s.txt").cols(), 3);
    std::istringstream ids("5 3\n# skip\n9\n");
    EXPECT_EQ(read_curve_ids(ids, "ids.txt"), (VertexIndices{5, 3, 9}));
    auto polyline_error = [](const std::string& text)
    {
        std::istringstream in(text);
        return error_of([&] { read_polyline(in, "t.txt"); });
    };
    EXPECT_NE(polyline_error("0 0\n1 x\n").find("t.txt:2: 'x' is not a finite number"),
              std::string::npos);
    EXPECT_NE(polyline_error("0 0\n1 nan\n").find("t.txt:2:"), std::string::npos);
    EXPECT_NE(
        polyline_error("0 0\n1 2 3\n").find("t.txt:2: a point of 3 coordinates after points of 2"),
        std::string::npos);
    EXPECT_NE(polyline_error("0\n").find("t.txt:1: a point has 2 or 3 coordinates"),
              std::string::npos);
    EXPECT_NE(
        polyline_error("# nothing\n1 2\n").find("t.txt: a polyline needs at least 2 points, got 1"),
        std::string::npos);
    std::istringstream bad_ids("1\n-2\n");
    EXPECT_NE(error_of([&] { read_curve_ids(bad_ids, "ids.txt"); }).find("ids.txt:2: '-2'"),
              std::string::npos);
}

// ---- arc length ----

TEST(CurveArcLength, ResamplingIsExactOnKnownPolylines)
{
    // Lengths 3 and 4 (a 3-4-5 corner), with a repeated point between.
    const Polyline corner = polyline({{0, 0}, {3, 0}, {3, 0}, {3, 4}});
    const std::vector<double> s = arc_lengths(corner);
    EXPECT_EQ(s, (std::vector<double>{0.0, 3.0, 3.0, 7.0}));
    const Polyline q = resample_by_arc_length(corner, {-1.0, 0.0, 1.5, 3.0, 5.0, 7.0, 9.0});
    const Polyline expected = polyline({{0, 0}, {0, 0}, {1.5, 0}, {3, 0}, {3, 2}, {3, 4}, {3, 4}});
    EXPECT_EQ(q, expected);
    // In space: a helix-free zigzag of unit steps.
    const Polyline zigzag = polyline({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}});
    EXPECT_EQ(arc_lengths(zigzag).back(), 3.0);
    EXPECT_EQ(resample_by_arc_length(zigzag, {2.25}), polyline({{1, 1, 0.25}}));
    EXPECT_NE(error_of(
                  [] {
                      resample_by_arc_length(polyline({{0, 0}}), {0.0});
                  })
                  .find("at least 2"),
              std::string::npos);
}

TEST(CurveArcLength, TargetsMapArcLengthFractions)
{
    // A rest curve of uneven steps 1, 2, 3 along x (in the front plane, and in space when flat),
    // and a target twice as long along y: the fractions 0, 1/6, 1/2, 1 land at 0, 2, 6, 12.
    const Positions rest = polyline({{0, 0, 5}, {1, 0, 6}, {3, 0, 7}, {6, 0, 8}});
    const Positions flat = polyline({{0, 0, 5}, {1, 0, 5}, {3, 0, 5}, {6, 0, 5}});
    const Positions in_space = curve_targets(flat, polyline({{0, 0, 0}, {0, 12, 0}}));
    EXPECT_NEAR(max_distance(in_space, polyline({{0, 0, 0}, {0, 2, 0}, {0, 6, 0}, {0, 12, 0}})),
                0.0, kRounding);
    // In the front plane the rest curve's depth (z) stays; its projection has the same steps.
    const Positions on_screen =
        curve_targets(rest, polyline({{0, 0}, {0, 12}}), parse_screen_plane("front"));
    EXPECT_NEAR(max_distance(on_screen, polyline({{0, 0, 5}, {0, 2, 6}, {0, 6, 7}, {0, 12, 8}})),
                0.0, kRounding);
    EXPECT_NE(error_of(
                  [&] {
                      curve_targets(rest, polyline({{0, 0}, {0, 0}}));
                  })
                  .find("zero length"),
              std::string::npos);
    EXPECT_NE(error_of(
                  [&] {
                      curve_targets(rest, polyline({{0, 0}, {0, NAN}}));
                  })
                  .find("point 1 is not finite"),
              std::string::npos);
    const Positions end_on = polyline({{0, 0, 0}, {0, 0, 1}});
    EXPECT_NE(error_of(
                  [&] {
                      curve_targets(end_on, polyline({{0, 0}, {1, 0}}));
                  })
                  .find("end-on"),
              std::string::npos);
}

// ---- local transforms ----

TEST(CurveTransforms, RotationsTakeTangentsAndScalesFollowLength)
{
    const Positions rest = polyline({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
    const Positions up = polyline({{0, 0, 3}, {0, 2, 3}, {0, 4, 3}}); // along y, twice as long
    const ScreenPlane front = parse_screen_plane("front");
    for (const HandleTransform& t : curve_transforms(rest, up, front))
    {
        EXPECT_NEAR((t.rotation.toRotationMatrix() -
                     Eigen::AngleAxisd(EIGEN_PI / 2, Vec3::UnitZ()).toRotationMatrix())
                        .norm(),
                    0.0, kRounding);
        EXPECT_NEAR((t.stretch - 2.0 * Mat3::Identity()).norm(), 0.0, kRounding);
    }
    CurveTransformOptions clamped{CurveScaling::Clamped, 0.5, 1.5};
    EXPECT_NEAR(curve_transforms(rest, up, front, clamped)[1].stretch(0, 0), 1.5, kRounding);
    CurveTransformOptions off{CurveScaling::Off};
    EXPECT_EQ(curve_transforms(rest, up, front, off)[1].stretch, Mat3::Identity());
    // In space, the minimal rotation from x to z is about −y.
    const Positions rising = polyline({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}});
    const Mat3 R = curve_transforms(rest, rising, std::nullopt)[1].rotation.toRotationMatrix();
    EXPECT_NEAR((R * Vec3::UnitX() - Vec3::UnitZ()).norm(), 0.0, kRounding);
    EXPECT_NEAR((R * Vec3::UnitY() - Vec3::UnitY()).norm(), 0.0, kRounding);
    // A curve that turns back on itself: 180° about the view axis, sign kept by atan2.
    const Positions back = polyline({{2, 0, 0}, {1, 0, 0}, {0, 0, 0}});
    EXPECT_NEAR(std::abs(curve_transforms(rest, back, front)[0].rotation.angle()), EIGEN_PI,
                kRounding);
    EXPECT_NE(error_of(
                  [&] {
                      curve_transforms(rest, up, front, {CurveScaling::Clamped, 0.0, 1.0});
                  })
                  .find("scale range"),
              std::string::npos);
}

TEST(CurveTransforms, PropagationTakesTheNearestCurveAndFades)
{
    const Mesh grid = make_grid(6, 2); // 7 × 3 vertices, (i, j) = j·7 + i
    const VertexIndices left{0, 7, 14}, right{6, 13, 20}, fixed{3};
    StrengthOptions strength;
    strength.falloff.kind = FalloffKind::None;
    const CurveField field = curve_field(grid, {left, right}, fixed, strength);
    for (int j = 0; j < 3; ++j)
    {
        EXPECT_EQ(field.curve[j * 7 + 1], 0);
        EXPECT_EQ(field.curve[j * 7 + 5], 1);
        EXPECT_EQ(field.position[j * 7 + 1], j);
    }
    HandleTransform a, b;
    a.rotation = Eigen::AngleAxisd(0.3, Vec3::UnitZ());
    b.stretch = 2.0 * Mat3::Identity();
    const std::vector<Mat3> T =
        propagate_curve_transforms(field, {{a, a, a}, {b, b, b}}, Interpolation::Slerp);
    EXPECT_NEAR((T[8] - a.linear()).norm(), 0.0, kRounding);
    EXPECT_NEAR((T[12] - b.linear()).norm(), 0.0, kRounding);
    EXPECT_EQ(T[3], Mat3::Identity()); // fixed
    // A linear falloff halfway between the curve and the fixed vertex: half the angle.
    strength.falloff.kind = FalloffKind::Linear;
    const CurveField faded = curve_field(grid, {left}, {6}, strength);
    const Mat3 half = propagate_curve_transforms(faded, {{a, a, a}}, Interpolation::Slerp)[3];
    EXPECT_NEAR((half - Eigen::AngleAxisd(0.15, Vec3::UnitZ()).toRotationMatrix()).norm(), 0.0,
                kRounding);
    EXPECT_NE(error_of(
                  [&] {
                      curve_field(grid, {left, {7, 8}}, {});
                  })
                  .find("vertex 7 is on curve 0"),
              std::string::npos);
    EXPECT_NE(error_of([&] { curve_field(grid, {left}, {14}); }).find("fixed vertex 14"),
              std::string::npos);
}

// ---- the session ----

// A bar along x (10 × 1 × 1) with a curve along the middle of its top face (y = 0.5, z = 0)
// and its left end fixed but for the curve's first vertex.
struct BarCurve
{
    Mesh mesh = make_bar(10.0, 1.0, 20, 3).mesh;
    Positions P = positions(mesh);
    VertexIndices curve;
    VertexIndices fixed;

    BarCurve()
    {
        const VertexIndices ends =
            vertices_where(mesh,
                           [](const Vec3& p)
                           {
                               return std::abs(p.y() - 0.5) < 1e-12 && std::abs(p.z()) < 1e-12 &&
                                      (p.x() < 1e-12 || p.x() > 10.0 - 1e-12);
                           });
        curve = curve_from_waypoints(mesh, ends);
        fixed = vertices_where(mesh, [](const Vec3& p) { return p.x() < 1e-12; });
        fixed.erase(std::find(fixed.begin(), fixed.end(), curve.front()));
    }
};

std::vector<CurveOptions> every_method()
{
    CurveOptions surface;
    CurveOptions hard = surface;
    hard.deformation.constraints = ConstraintMode::Hard;
    CurveOptions vgl = surface;
    vgl.deformation.method = Method::Volumetric;
    CurveOptions blend = surface;
    blend.deformation.interpolation = Interpolation::MatrixBlend;
    return {surface, hard, vgl, blend};
}

TEST(CurveDeformer, RestTargetsGiveTheRestShape)
{
    const BarCurve bar;
    ASSERT_EQ(bar.curve.size(), 20u);
    for (const CurveOptions& options : every_method())
    {
        CurveDeformer session(bar.mesh, options);
        session.set_curves({bar.curve}, bar.fixed);
        const Positions rest = rows_of(bar.P, bar.curve);
        for (const Polyline& target : {Polyline(rest), project(rest, options.view)})
        {
            const CurvePose pose = session.pose({target});
            EXPECT_LE(max_distance(pose.positions, bar.P), kExact * diagonal(bar.P));
            EXPECT_LE(pose.max_error, kExact * diagonal(bar.P));
        }
    }
}

TEST(CurveDeformer, RigidTargetsMoveTheWholeMeshRigidly)
{
    const BarCurve bar;
    const Positions rest = rows_of(bar.P, bar.curve);
    // In the front plane: a turn about the view axis and a shift in the plane. In space: a turn
    // about an axis across the (straight) curve, which the minimal rotation of its tangent is.
    const HandleTransform in_plane =
        HandleTransform::rotation_about(Vec3::UnitZ(), 50.0, Vec3(3, 0, 0), Vec3(1, -2, 0));
    const HandleTransform in_space =
        HandleTransform::rotation_about(Vec3(0, 1, 1), 70.0, Vec3(2, 1, 0), Vec3(0.5, 1, -3));
    for (CurveOptions options : every_method())
    {
        options.deformation.strength.falloff.kind = FalloffKind::None;
        for (int refine : {0, 2})
        {
            options.deformation.rotation_iterations = refine;
            CurveDeformer session(bar.mesh, options);
            session.set_curves({bar.curve});
            for (const bool plane : {true, false})
            {
                const Positions expected =
                    test::rigid_motion(bar.mesh, {}, {}, plane ? in_plane : in_space).expected;
                const Positions moved = rows_of(expected, bar.curve);
                const CurvePose pose =
                    session.pose({plane ? project(moved, options.view) : Polyline(moved)});
                EXPECT_LE(max_distance(pose.positions, expected), kExact * diagonal(bar.P))
                    << "refinement " << refine << (plane ? ", in the plane" : ", in space");
            }
        }
    }
}

// The curve bent into a quarter circle of its own length, curving down in the front plane.
Polyline quarter_arc(double angle, int samples)
{
    const double R = 10.0 / angle;
    Polyline arc(samples + 1, 2);
    for (int k = 0; k <= samples; ++k)
    {
        const double phi = angle * k / samples;
        arc.row(k) << R * std::sin(phi), 0.5 - R * (1.0 - std::cos(phi));
    }
    return arc;
}

TEST(CurveDeformer, BentBarFollowsItsArcAndKeepsTheFixedEnd)
{
    const BarCurve bar;
    const double angle = EIGEN_PI / 2;
    const double R = 10.0 / angle;
    const Vec3 centre(0.0, 0.5 - R, 0.0);
    for (const CurveOptions& options : every_method())
    {
        const CurvePose pose =
            curve_deform(bar.mesh, {bar.curve}, {quarter_arc(angle, 400)}, bar.fixed, options);
        // The targets lie on the arc (within the polyline's sagitta) and keep their depth.
        for (Eigen::Index k = 0; k < pose.targets.rows(); ++k)
        {
            EXPECT_NEAR((pose.targets.row(k).transpose() - centre).norm(), R, 1e-4);
            EXPECT_NEAR(pose.targets(k, 2), 0.0, kRounding);
        }
        const bool hard = options.deformation.constraints == ConstraintMode::Hard;
        EXPECT_LE(pose.max_error, (hard ? kRounding : kSoftBend) * diagonal(bar.P))
            << "max " << pose.max_error << ", rms " << pose.rms_error;
        EXPECT_LE(max_distance(rows_of(pose.positions, bar.fixed), rows_of(bar.P, bar.fixed)),
                  (hard ? kRounding : kSoftBend) * diagonal(bar.P));
        // The far end has turned down by about the arc's angle.
        const Vec3 last = pose.positions.row(bar.curve.back()).transpose();
        const Vec3 before = pose.positions.row(bar.curve[bar.curve.size() - 2]).transpose();
        EXPECT_LT((last - before).normalized().dot(Vec3::UnitY()), -0.9);
    }
}

TEST(CurveDeformer, PreservedVolumeHoldsUnderABend)
{
    const BarCurve bar;
    const double rest = signed_volume(bar.mesh);
    for (const Method method : {Method::Surface, Method::Volumetric})
    {
        CurveOptions options;
        options.deformation.method = method;
        options.deformation.preserve_volume = true;
        options.deformation.rotation_iterations = 2;
        const CurvePose pose =
            curve_deform(bar.mesh, {bar.curve}, {quarter_arc(EIGEN_PI / 2, 200)}, bar.fixed, options);
        EXPECT_NEAR(signed_volume(bar.mesh, pose.positions) / rest, 1.0, kExact);
        EXPECT_GT(pose.statistics.volume_solves, 0);
    }
}

TEST(CurveDeformer, RetargetingFactorsOnceAndEachFrameIsASingleRun)
{
    const BarCurve bar;
    for (const CurveOptions& options : every_method())
    {
        CurveDeformer session(bar.mesh, options);
        session.set_curves({bar.curve}, bar.fixed);
        const int factored = session.deformer().solver().factorizations();
        EXPECT_GE(factored, 1);
        const std::vector<double> angles{0.3, -0.6, 1.2};
        std::vector<Positions> frames;
        for (double a : angles)
            frames.push_back(session.pose({quarter_arc(a, 200)}).positions);
        EXPECT_EQ(session.deformer().solver().factorizations(), factored) << "a pose refactored";
        EXPECT_EQ(session.statistics().factorizations, 1);
        EXPECT_EQ(session.statistics().poses, 3);
        for (std::size_t k = 0; k < angles.size(); ++k)
        {
            const Positions single = curve_deform(bar.mesh, {bar.curve},
                                                  {quarter_arc(angles[k], 200)}, bar.fixed, options)
                                         .positions;
            EXPECT_LE(max_distance(frames[k], single), kRounding * diagonal(bar.P))
                << "frame " << k;
        }
    }
}

TEST(CurveDeformer, PointTargetsAreReachedOneForOne)
{
    const BarCurve bar;
    for (ConstraintMode mode : {ConstraintMode::Soft, ConstraintMode::Hard})
    {
        CurveOptions options;
        options.deformation.constraints = mode;
        CurveDeformer session(bar.mesh, options);
        session.set_curves({bar.curve}, bar.fixed);
        Polyline rest3(static_cast<Eigen::Index>(bar.curve.size()), 3);
        Polyline rest2(rest3.rows(), 2);
        for (Eigen::Index k = 0; k < rest3.rows(); ++k)
        {
            rest3.row(k) = bar.P.row(bar.curve[k]);
            rest2.row(k) = options.view.project(rest3.row(k).transpose()).transpose();
        }
        // The rest curve's own points, in the plane or in space: the rest shape.
        EXPECT_LE(max_distance(session.pose_points({rest2}).positions, bar.P), kExact * diagonal(bar.P));
        EXPECT_LE(max_distance(session.pose_points({rest3}).positions, bar.P), kExact * diagonal(bar.P));
        // The far end's point moved up by 1: that vertex, not an arc-length resample, goes there
        // (hard: exactly; soft: by the energy's trade, as the pose reports), at its rest depth.
        Polyline moved = rest2;
        moved.bottomRows(1) += Eigen::RowVector2d(0.0, 1.0);
        const CurvePose pose = session.pose_points({moved});
        const Vec3 wanted = bar.P.row(bar.curve.back()).transpose() + Vec3(0.0, 1.0, 0.0);
        EXPECT_LE((pose.targets.bottomRows(1).transpose() - wanted).norm(), kRounding);
        const double reached = (pose.positions.row(bar.curve.back()).transpose() - wanted).norm();
        if (mode == ConstraintMode::Hard)
        {
            EXPECT_LE(reached, kExact * diagonal(bar.P));
            EXPECT_LE(pose.max_error, kExact * diagonal(bar.P));
        }
        else
        {
            EXPECT_LE(reached, kSoftDrag * 1.0) << "the end went most of its way";
        }
    }
    CurveDeformer session(bar.mesh);
    session.set_curves({bar.curve}, bar.fixed);
    EXPECT_NE(error_of([&] { session.pose_points({polyline({{0, 0}, {1, 1}})}); })
                  .find("one point of 2 or 3 coordinates per vertex"),
              std::string::npos);
}

// A fixed set that reaches the curve (a group sharing its first ring) yields the curve's
// vertices: they follow the curve, and the rest of the set stays.
TEST(CurveDeformer, FixedVerticesOnTheCurveFollowIt)
{
    const BarCurve bar;
    CurveOptions options;
    options.deformation.constraints = ConstraintMode::Hard;
    CurveDeformer session(bar.mesh, options);
    VertexIndices fixed = bar.fixed;
    fixed.push_back(bar.curve[3]);
    session.set_curves({bar.curve}, fixed);
    EXPECT_EQ(session.deformer().fixed(), bar.fixed);
    const CurvePose bent = session.pose({quarter_arc(1.0, 10)});
    for (int i : bar.fixed)
        EXPECT_LE((bent.positions.row(i) - bar.P.row(i)).norm(), kExact * diagonal(bar.P));
    const Eigen::Index k = 3;
    EXPECT_LE((bent.positions.row(bar.curve[k]) - bent.targets.row(k)).norm(), kExact * diagonal(bar.P))
        << "the curve's vertex is where the curve takes it";
}

TEST(CurveDeformer, BadUseIsRefused)
{
    const BarCurve bar;
    CurveDeformer session(bar.mesh);
    EXPECT_NE(error_of([&] { session.pose({quarter_arc(1.0, 10)}); }).find("call set_curves first"),
              std::string::npos);
    EXPECT_NE(
        error_of([&] { session.set_curves({{bar.curve.front()}}); }).find("curve 0 has 1 vertices"),
        std::string::npos);
    session.set_curves({bar.curve}, bar.fixed);
    EXPECT_NE(error_of([&] { session.pose({}); }).find("0 targets for 1 curves"),
              std::string::npos);
    EXPECT_NE(error_of(
                  [&] {
                      session.pose({polyline({{0, 0}})});
                  })
                  .find("curve 0: "),
              std::string::npos);
    CurveOptions bad;
    bad.transforms.max_scale = 0.1;
    EXPECT_NE(error_of([&] { const CurveDeformer refused(bar.mesh, bad); }).find("scale range"),
              std::string::npos);
}

}  // namespace
}  // namespace lapdeform
