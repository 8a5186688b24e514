// The viewer's model without a window: each action gives what a session of the same options
// gives, a refused action changes nothing, and the script runs on it as the controls do.

#include "driver_helpers.h"
#include "temp_dir.h"
#include "test_meshes.h"

#include <lapdeform/view/model.h>
#include <lapdeform/view/script.h>

#include <lapdeform/curve.h>
#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/selection.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

namespace lapdeform::view {
namespace {

constexpr double kRoundoff = 1e-10;  // relative to the bounding-box diagonal
constexpr double kSoftDrag = 0.2;   // share of a drag that soft constraints of weight 1 leave

using test::max_distance;

// A bar along x (10 × 1 × 1), its right end the handle, its left end fixed.
class ViewModel : public ::testing::Test
{
  protected:
    Shape bar_ = make_bar(10.0, 1.0, 20, 3);
    VertexIndices right_ = test::vertices_where(bar_.mesh, [](const Vec3& p) { return p.x() > 10.0 - 1e-9; });
    VertexIndices left_ = test::vertices_where(bar_.mesh, [](const Vec3& p) { return p.x() < 1e-9; });
    double diagonal_ = test::diagonal(positions(bar_.mesh));

    Model model(DeformationOptions options = {}, std::string input = "bar.obj") const
    {
        Session s;
        s.input = std::move(input);
        s.handle = {"group:right_end"};
        s.fixed = {"group:left_end"};
        s.options = options;
        MeshFile file;
        file.mesh = bar_.mesh;
        file.groups = bar_.groups;
        return Model(file, s);
    }

    // What a session of `options` gives for `transform`, computed apart from the model.
    Positions expected(const HandleTransform& transform, const DeformationOptions& options = {}) const
    {
        Deformer deformer(bar_.mesh, options);
        deformer.set_constraints(right_, left_);
        return deformer.deform(transform);
    }
};

TEST_F(ViewModel, StartsAtRestFactorised)
{
    const Model m = model();
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m.status().rfind("factorised in ", 0), 0u) << m.status();
    EXPECT_EQ(m.handle(), right_);
    EXPECT_LT(max_distance(m.current(), positions(bar_.mesh)), kRoundoff * diagonal_);
}

TEST_F(ViewModel, PoseIsWhatASessionOfTheSameOptionsGives)
{
    Model m = model();
    m.set_pivot("5,0,0");
    m.set_rotation(Vec3::UnitZ(), 90.0);
    m.set_translation(Vec3(0.0, 1.0, 0.0));
    ASSERT_TRUE(m.ok()) << m.status();
    const auto bend = HandleTransform::rotation_about(Vec3::UnitZ(), 90.0, Vec3(5, 0, 0), Vec3(0, 1, 0));
    EXPECT_EQ(max_distance(m.current(), expected(bend)), 0.0);
    // The centroid pivot is the mean of the handle's rest points.
    m.set_pivot("centroid");
    Vec3 centroid = Vec3::Zero();
    for (int i : right_)
        centroid += point(bar_.mesh, Mesh::VertexHandle(i));
    centroid /= static_cast<double>(right_.size());
    const auto about_centroid = HandleTransform::rotation_about(Vec3::UnitZ(), 90.0, centroid, Vec3(0, 1, 0));
    EXPECT_LT(max_distance(m.current(), expected(about_centroid)), kRoundoff * diagonal_);
    // Turning adds to the angle.
    m.set_translation(Vec3::Zero());
    m.set_pivot("origin");
    m.set_rotation(Vec3::UnitX(), 10.0);
    m.turn(0.5);
    m.turn(0.5);
    EXPECT_EQ(m.session().degrees, 11.0);
    EXPECT_LT(max_distance(m.current(), expected(HandleTransform::rotation_about(Vec3::UnitX(), 11.0))),
              kRoundoff * diagonal_);
}

TEST_F(ViewModel, NewOptionsFactoriseAgain)
{
    Model m = model();
    m.set_rotation(Vec3::UnitY(), 30.0);
    DeformationOptions o = m.session().options;
    o.laplacian.weighting = Weighting::Uniform;
    o.interpolation = Interpolation::MatrixBlend;
    m.set_options(o);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(max_distance(m.current(), expected(HandleTransform::rotation_about(Vec3::UnitY(), 30.0), o)), 0.0);
    m.set_refinement(3, 0.0);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m.statistics().iterations, 3);
    o.rotation_iterations = 3;
    EXPECT_LT(max_distance(m.current(), expected(HandleTransform::rotation_about(Vec3::UnitY(), 30.0), o)),
              kRoundoff * diagonal_);
    EXPECT_THROW(m.set_refinement(-1, 0.0), InvalidInput);
    EXPECT_THROW(m.set_refinement(kMaxRefinements + 1, 0.0), InvalidInput);
    EXPECT_THROW(m.set_refinement(1, -1.0), InvalidInput);
    EXPECT_EQ(m.session().options.rotation_iterations, 3);
}

TEST_F(ViewModel, RefusedActionLeavesTheSessionAsItWas)
{
    Model m = model();
    m.set_rotation(Vec3::UnitZ(), 45.0);
    const Positions before = m.current();
    m.set_handle({"group:nowhere"});
    EXPECT_FALSE(m.ok());
    EXPECT_NE(m.status().find("nowhere"), std::string::npos) << m.status();
    EXPECT_EQ(m.session().handle, std::vector<std::string>{"group:right_end"});
    EXPECT_EQ(m.handle(), right_);
    EXPECT_EQ(max_distance(m.current(), before), 0.0);
    // A handle overlapping the fixed set cannot be factorised either.
    m.set_handle({"group:left_end"});
    EXPECT_FALSE(m.ok());
    EXPECT_EQ(m.handle(), right_);
    // The next action that succeeds clears the refusal.
    m.set_rotation(Vec3::UnitZ(), 40.0);
    EXPECT_TRUE(m.ok()) << m.status();
    EXPECT_THROW(m.set_pivot("middle"), InvalidInput);
    EXPECT_EQ(m.session().pivot, "origin");
    // No handle: the rest shape, nothing to factorise against.
    m.set_handle({});
    EXPECT_TRUE(m.ok()) << m.status();
    EXPECT_TRUE(m.handle().empty());
    EXPECT_EQ(max_distance(m.current(), positions(bar_.mesh)), 0.0);
    EXPECT_TRUE(m.panel().scalar.empty());
}

// A new handle or fixed set refactors the session the model has, and poses as a fresh session
// with those sets would; only new options build a new session.
TEST_F(ViewModel, NewSelectionsRefactorTheSessionAndNewOptionsBuildOne)
{
    Model m = model();
    const HandleTransform turn = HandleTransform::rotation_about(Vec3::UnitZ(), 40.0);
    m.set_rotation(Vec3::UnitZ(), 40.0);
    const VertexIndices middle = select_vertices("group:middle", bar_.mesh, bar_.groups);
    m.set_handle({"group:middle"});
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m.handle(), middle);
    Deformer fresh(bar_.mesh);
    fresh.set_constraints(middle, left_);
    EXPECT_LT(max_distance(m.current(), fresh.deform(turn)), kRoundoff * diagonal_);
    m.set_fixed({});
    ASSERT_TRUE(m.ok()) << m.status();
    fresh.set_constraints(middle, {});
    EXPECT_LT(max_distance(m.current(), fresh.deform(turn)), kRoundoff * diagonal_);
    EXPECT_EQ(m.sessions_built(), 1);

    m.set_handle({"group:right_end"});
    m.set_fixed({"group:left_end"});
    EXPECT_LT(max_distance(m.current(), expected(turn)), kRoundoff * diagonal_);
    EXPECT_EQ(m.sessions_built(), 1);
    DeformationOptions uniform;
    uniform.laplacian.weighting = Weighting::Uniform;
    m.set_options(uniform);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m.sessions_built(), 2);
    EXPECT_LT(max_distance(m.current(), expected(turn, uniform)), kRoundoff * diagonal_);
}

TEST_F(ViewModel, PanelAndViewFollowTheActions)
{
    Model m = model();
    Panel p = m.panel();
    EXPECT_EQ(p.highlight, right_);
    ASSERT_EQ(p.scalar.size(), bar_.mesh.n_vertices());
    for (int i : right_)
        EXPECT_EQ(p.scalar[static_cast<std::size_t>(i)], 1.0) << "the handle has full strength";
    for (int i : left_)
        EXPECT_EQ(p.scalar[static_cast<std::size_t>(i)], 0.0);
    unsigned long revision = m.revision();
    m.set_show_field(false);
    EXPECT_TRUE(m.panel().scalar.empty());
    EXPECT_GT(m.revision(), revision);
    revision = m.revision();
    m.set_view(View{10.0, 80.0});
    m.orbit(5.0, 20.0);
    EXPECT_GT(m.revision(), revision);
    EXPECT_EQ(m.session().view.azimuth, 15.0);
    EXPECT_EQ(m.session().view.elevation, 89.0) << "the camera stops short of the pole";
}

TEST_F(ViewModel, CommandLineSpellsTheSession)
{
    Model m = model();
    m.set_rotation(Vec3(1.0, 1.0, 0.0), 33.3333333);
    m.set_pivot("centroid");
    m.set_translation(Vec3(0.0, 0.5, 0.0));
    const std::string line = m.session().command_line("out.obj");
    for (const char* part : {"lapdeform deform bar.obj -o out.obj", "--handle group:right_end",
                             "--fixed group:left_end", "--rotate 1,1,0:33.3333333", "--pivot centroid",
                             "--translate 0,0.5,0", "--weights cotan"})
        EXPECT_NE(line.find(part), std::string::npos) << part << " in " << line;
    EXPECT_EQ(model().session().command_line("o.obj").find("--rotate"), std::string::npos)
        << "no rotation, no --rotate";
}

TEST_F(ViewModel, SaveWritesThePoseAndNeverTheInput)
{
    const auto dir = std::filesystem::temp_directory_path() /
                     ("lapdeform_view_model_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    std::filesystem::create_directories(dir);
    const std::filesystem::path input = dir / "bar.obj";
    write_mesh(input, bar_.mesh, bar_.groups);
    const auto bytes = [](const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string original = bytes(input);
    ASSERT_FALSE(original.empty());
    Model m = model({}, input.string());
    m.set_rotation(Vec3::UnitZ(), 20.0);
    const std::string path = (dir / "posed.obj").string();
    m.save(path);
    EXPECT_LT(max_distance(positions(read_mesh(path).mesh), m.current()), kRoundoff * diagonal_);
    EXPECT_THROW(m.save((dir / "posed.txt").string()), InvalidInput);
    // The input itself, and through a `..` detour, is refused and left byte for byte as it was.
    EXPECT_THROW(m.save(input.string()), InvalidInput);
    EXPECT_THROW(m.save((dir / ".." / dir.filename() / "bar.obj").string()), InvalidInput);
    EXPECT_EQ(bytes(input), original);
    std::filesystem::remove_all(dir);
}

TEST_F(ViewModel, ScriptRunsOnTheModelAsTheControlsDo)
{
    Model m = model();
    std::istringstream text("rotate z:90\npivot 5,0,0\nweights uniform\nprint\nfield off\n"
                            "screenshot shot.png\nfps 3\nquit\nhandle group:nowhere\n");
    const Script script = parse_script(text, "edit.txt");
    std::ostringstream printed;
    std::vector<WindowRequest> requests;
    for (std::size_t k = 0; k + 1 < script.lines.size(); ++k)
        requests.push_back(run_line(m, script, script.lines[k], printed));
    DeformationOptions uniform;
    uniform.laplacian.weighting = Weighting::Uniform;
    EXPECT_EQ(max_distance(m.current(), expected(HandleTransform::rotation_about(Vec3::UnitZ(), 90.0, Vec3(5, 0, 0)),
                                                 uniform)),
              0.0);
    EXPECT_EQ(printed.str(), m.session().command_line("OUTPUT.obj") + "\n");
    EXPECT_FALSE(m.session().show_field);
    EXPECT_EQ(requests[5].screenshot, std::optional<std::string>("shot.png"));
    EXPECT_EQ(requests[6].fps_frames, 3);
    EXPECT_TRUE(requests[7].quit);
    EXPECT_FALSE(requests[0].quit || requests[0].screenshot || requests[0].fps_frames != 0);
    try
    {
        run_line(m, script, script.lines.back(), printed);
        ADD_FAILURE() << "a handle that selects nothing was accepted";
    }
    catch (const InvalidInput& e)
    {
        EXPECT_EQ(std::string(e.what()).rfind("edit.txt line 9: ", 0), 0u) << e.what();
    }
}

// ---- curve mode ----

// The bar seen from the front (camera on +z): screen x is world x, screen y world y.
class ViewModelCurve : public ViewModel
{
  protected:
    // The front face's middle row, y = 0 and z = 0.5, from x = 1 to 9 (rings 10/19 apart): what
    // a stroke along y = 0 over that span picks, one vertex a step.
    VertexIndices front_row_ = sorted_by_x(test::vertices_where(bar_.mesh, [](const Vec3& p) {
        return std::abs(p.y()) < 1e-9 && std::abs(p.z() - 0.5) < 1e-9 && p.x() > 1.0 - 1e-9 &&
               p.x() < 9.0 + 1e-9;
    }));

    VertexIndices sorted_by_x(VertexIndices ids) const
    {
        const Positions P = positions(bar_.mesh);
        std::sort(ids.begin(), ids.end(), [&](int a, int b) { return P(a, 0) < P(b, 0); });
        return ids;
    }

    static Polyline points(std::initializer_list<std::array<double, 2>> xy)
    {
        Polyline p(static_cast<Eigen::Index>(xy.size()), 2);
        Eigen::Index k = 0;
        for (const auto& q : xy)
            p.row(k++) << q[0], q[1];
        return p;
    }

    Model curve_model(DeformationOptions options = {}) const
    {
        Model m = model(options);
        m.set_view(View{0.0, 0.0});
        m.pick_curve(points({{1.1, 0.0}, {8.9, 0.0}}));
        return m;
    }
};

TEST_F(ViewModelCurve, StrokePicksTheVisibleRowAndItsRestTargetsGiveTheRestShape)
{
    ASSERT_EQ(front_row_.size(), 16u);  // x = 2·10/19, ..., 17·10/19
    const Model m = curve_model();
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m.curve(), front_row_);
    // The targets start at the curve's own points, projected: the rest shape.
    for (std::size_t k = 0; k < front_row_.size(); ++k)
    {
        const Vec3 p = point(bar_.mesh, Mesh::VertexHandle(front_row_[k]));
        EXPECT_EQ(m.curve_targets().row(static_cast<Eigen::Index>(k)), Eigen::RowVector2d(p.x(), p.y()));
    }
    EXPECT_LT(max_distance(m.current(), positions(bar_.mesh)), kRoundoff * diagonal_);
    EXPECT_LT(m.curve_max_error(), kRoundoff * diagonal_);
    // The panel highlights the curve; its field is 1 on the curve, 0 on the fixed end.
    const Panel p = m.panel();
    EXPECT_EQ(p.highlight, front_row_);
    for (int i : front_row_)
        EXPECT_EQ(p.scalar[static_cast<std::size_t>(i)], 1.0);
    for (int i : left_)
        EXPECT_EQ(p.scalar[static_cast<std::size_t>(i)], 0.0);
    // A band of about an edge's radius takes the front face's rows at y = ±0.5 too.
    Model band = model();
    band.set_view(View{0.0, 0.0});
    band.set_stroke({0.55, StrokePick::Band});
    band.pick_curve(points({{1.1, 0.0}, {8.9, 0.0}}));
    ASSERT_TRUE(band.ok()) << band.status();
    EXPECT_EQ(band.curve().size(), 3 * front_row_.size());
}

TEST_F(ViewModelCurve, DraggedTargetIsReachedOnOneFactorisation)
{
    for (ConstraintMode mode : {ConstraintMode::Hard, ConstraintMode::Soft})
    {
        DeformationOptions o;
        o.constraints = mode;
        Model m = curve_model(o);
        ASSERT_TRUE(m.ok()) << m.status();
        m.set_reach(0.0);  // each point alone
        const int last = static_cast<int>(front_row_.size()) - 1;
        const Eigen::Vector2d moved(9.0, 1.5);
        m.set_curve_target(last, moved);
        m.set_curve_target(last - 1, m.curve_targets().row(last - 1).transpose() + Eigen::Vector2d(0.0, 1.0));
        m.set_curve_target(last - 1, Eigen::Vector2d(8.5, 1.0));
        ASSERT_TRUE(m.ok()) << m.status();
        EXPECT_EQ(m.curve_factorizations(), 1) << "a drag is a pose, not a factorisation";
        // The vertex goes to its target at its rest depth, z = 0.5: exactly with hard
        // constraints, as far as the soft energy trades it otherwise (the pose's own error).
        const Vec3 wanted(9.0, 1.5, 0.5);
        const double off = (Vec3(m.current().row(front_row_.back())) - wanted).norm();
        const double drag = (point(bar_.mesh, Mesh::VertexHandle(front_row_.back())) - wanted).norm();
        const double allowed = mode == ConstraintMode::Hard ? kRoundoff * diagonal_ : kSoftDrag * drag;
        EXPECT_LE(off, allowed + kRoundoff * diagonal_) << "constraints " << static_cast<int>(mode);
        // The fixed end stays (hard: exactly).
        if (mode == ConstraintMode::Hard)
        {
            for (int i : left_)
                EXPECT_EQ(Vec3(m.current().row(i)), point(bar_.mesh, Mesh::VertexHandle(i)));
        }
    }
}

TEST_F(ViewModelCurve, DragBendsTheCurveWithinItsReach)
{
    Model m = curve_model();
    m.set_reach(0.25);
    const Polyline rest = m.curve_targets();
    const Eigen::Index last = rest.rows() - 1;
    const double length = rest(last, 0) - rest(0, 0);  // a straight row along x
    m.set_curve_target(static_cast<int>(last), rest.row(last).transpose() + Eigen::Vector2d(0.0, 1.0));
    ASSERT_TRUE(m.ok()) << m.status();
    // Each target moves up by 1 − smoothstep(d / (0.25 L)), d its distance along the row from
    // the dragged one: 1 there, 0 from a quarter of the row on.
    for (Eigen::Index j = 0; j <= last; ++j)
    {
        const double t = std::min(1.0, (rest(last, 0) - rest(j, 0)) / (0.25 * length));
        const double lift = 1.0 - t * t * (3.0 - 2.0 * t);
        EXPECT_EQ(m.curve_targets()(j, 0), rest(j, 0)) << j;
        EXPECT_NEAR(m.curve_targets()(j, 1), lift, kRoundoff) << j;
    }
    EXPECT_EQ(m.curve_targets()(last, 1), 1.0);
    EXPECT_THROW(m.set_reach(1.5), InvalidInput);
    EXPECT_THROW(m.set_reach(-0.1), InvalidInput);
    EXPECT_EQ(m.session().reach, 0.25);
}

TEST_F(ViewModelCurve, DrawnShapeIsTheSessionsArcLengthPose)
{
    Model m = curve_model();
    const Polyline arc = points({{1.0, 0.0}, {5.0, 1.0}, {8.0, 3.0}});
    m.set_curve_shape(arc);
    ASSERT_TRUE(m.ok()) << m.status();
    CurveDeformer session(bar_.mesh);
    VertexIndices fixed = left_;
    session.set_curves({front_row_}, fixed);
    const CurvePose expected = session.pose({arc});
    EXPECT_LT(max_distance(m.current(), expected.positions), kRoundoff * diagonal_);
    EXPECT_NEAR(m.curve_max_error(), expected.max_error, kRoundoff * diagonal_);
    // Refused: no change. A shape of one point, a target out of range.
    const Positions before = m.current();
    EXPECT_THROW(m.set_curve_target(99, Eigen::Vector2d(0.0, 0.0)), InvalidInput);
    m.set_curve_shape(points({{1.0, 0.0}, {1.0, 0.0}}));
    EXPECT_FALSE(m.ok());
    EXPECT_EQ(max_distance(m.current(), before), 0.0);
    // A new fixed set keeps the curve and its targets and refactors the same session.
    m.set_fixed({});
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m.curve_factorizations(), 2);
    EXPECT_EQ(m.curve(), front_row_);
    // Leaving curve mode, the handle session is back at its pose, with the new fixed set.
    m.clear_curve();
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_TRUE(m.curve().empty());
    EXPECT_EQ(m.panel().highlight, right_);
    EXPECT_LT(max_distance(m.current(), positions(bar_.mesh)), kRoundoff * diagonal_);
}

TEST_F(ViewModelCurve, PrintedCommandWritesWhatTheModelSaved)
{
#ifndef LAPDEFORM_DRIVER
    GTEST_SKIP() << "the driver is not built";
#else
    // After a drag, `save` writes the pose, the curve and its targets; the printed `lapdeform
    // curve` line, run in the same folder, writes the same pose from them. The curve is a band
    // stroke's, whose consecutive vertices need not be neighbours.
    test::TempDir dir;
    write_mesh(dir / "bar.obj", bar_.mesh, bar_.groups);
    Model m = model();
    m.set_view(View{0.0, 0.0});
    m.set_stroke({0.55, StrokePick::Band});
    m.pick_curve(points({{1.1, 0.0}, {8.9, 0.0}}));
    ASSERT_TRUE(m.ok()) << m.status();
    bool apart = false;  // some consecutive curve vertices share no edge
    for (std::size_t k = 1; k < m.curve().size(); ++k)
        apart = apart || !bar_.mesh
                              .find_halfedge(Mesh::VertexHandle(m.curve()[k - 1]), Mesh::VertexHandle(m.curve()[k]))
                              .is_valid();
    ASSERT_TRUE(apart) << "the band's curve is a path: the test would not tell sequence from path";
    m.set_curve_target(static_cast<int>(m.curve().size()) - 1, Eigen::Vector2d(8.5, 2.0));
    ASSERT_TRUE(m.ok()) << m.status();
    m.save((dir / "saved.obj").string());
    std::string line = m.command_line("saved.obj");
    const std::string start = "lapdeform curve bar.obj -o saved.obj ";
    ASSERT_EQ(line.rfind(start + "--curve sequence:saved_curve.txt --target saved_target.txt --match vertices ", 0), 0u)
        << line;
    line.replace(0, start.size(), "curve bar.obj -o driven.obj ");
    const test::Outcome run = test::run_driver(dir / ".", line + " --quiet");
    ASSERT_EQ(run.exit_code, 0) << line << "\n" << run.err;
    const Positions saved = positions(read_mesh(dir / "saved.obj").mesh);
    const Positions driven = positions(read_mesh(dir / "driven.obj").mesh);
    EXPECT_LE(max_distance(saved, driven), kRoundoff * diagonal_) << line;
#endif
}

TEST_F(ViewModelCurve, ScriptDrivesTheCurveAsTheWindowDoes)
{
    Model m = model();
    std::istringstream text("view front\nstroke 1.1 0 8.9 0\ncurve-target 15 9 1.5\n"
                            "curve-shape 1 0 5 1 8 3\nstroke none\ncurve-target 0 0 0\n");
    const Script script = parse_script(text, "curve.txt");
    std::ostringstream out;
    for (std::size_t k = 0; k < 3; ++k)
        run_line(m, script, script.lines[k], out);
    EXPECT_EQ(m.curve(), front_row_);
    EXPECT_EQ(m.curve_targets().row(15), Eigen::RowVector2d(9.0, 1.5));
    Model by_hand = curve_model();
    by_hand.set_curve_target(15, Eigen::Vector2d(9.0, 1.5));
    EXPECT_EQ(max_distance(m.current(), by_hand.current()), 0.0);
    run_line(m, script, script.lines[3], out);
    by_hand.set_curve_shape(points({{1, 0}, {5, 1}, {8, 3}}));
    EXPECT_EQ(max_distance(m.current(), by_hand.current()), 0.0);
    run_line(m, script, script.lines[4], out);
    EXPECT_TRUE(m.curve().empty());
    EXPECT_THROW(run_line(m, script, script.lines[5], out), InvalidInput);
}

}  // namespace
}  // namespace lapdeform::view
