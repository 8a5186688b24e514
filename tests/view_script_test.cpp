// The viewer's script language without a window: what each command parses to, and every
// refusal one line naming the script and the line.

#include <lapdeform/view/script.h>

#include <lapdeform/errors.h>

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace lapdeform::view {
namespace {

Script parse(const std::string& text)
{
    std::istringstream in(text);
    return parse_script(in, "edit.txt");
}

// The one command of a one-line script.
template <class Command>
Command only(const std::string& line)
{
    const Script s = parse(line + "\n");
    EXPECT_EQ(s.lines.size(), 1u) << line;
    const Command* c = s.lines.empty() ? nullptr : std::get_if<Command>(&s.lines.front().command);
    EXPECT_NE(c, nullptr) << line;
    return c != nullptr ? *c : Command{};
}

// The message of the refusal of `text`, which must be one line.
std::string refusal(const std::string& text)
{
    try
    {
        parse(text);
    }
    catch (const InvalidInput& e)
    {
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        return what;
    }
    ADD_FAILURE() << "accepted: " << text;
    return {};
}

TEST(ViewScript, CommandsParseToTheirValues)
{
    const auto rotate = only<script::SetRotation>("rotate y:-15");
    EXPECT_EQ(rotate.axis, Vec3::UnitY());
    EXPECT_EQ(rotate.degrees, -15.0);
    EXPECT_EQ(only<script::SetTranslation>("translate 1,-2,0.5").translation, Vec3(1.0, -2.0, 0.5));
    EXPECT_EQ(only<script::SetPivot>("pivot centroid").pivot, "centroid");
    EXPECT_EQ(only<script::SetPivot>("pivot 0,1,2").pivot, "0,1,2");
    EXPECT_EQ(only<script::SetHandle>("handle group:head").handle, std::vector<std::string>{"group:head"});
    EXPECT_TRUE(only<script::SetFixed>("fixed none").fixed.empty());
    EXPECT_EQ(only<script::SetWeights>("weights uniform").weighting, Weighting::Uniform);
    EXPECT_EQ(only<script::SetDistance>("distance hops").distance, DistanceKind::Hops);
    EXPECT_EQ(only<script::SetFalloff>("falloff linear").falloff.kind, FalloffKind::Linear);
    EXPECT_EQ(only<script::SetInterp>("interp blend").interpolation, Interpolation::MatrixBlend);
    const auto refine = only<script::SetRefinement>("refine 5 0.001");
    EXPECT_EQ(refine.iterations, 5);
    EXPECT_EQ(refine.tolerance, 0.001);
    EXPECT_EQ(only<script::SetRefinement>("refine 3").tolerance, 0.0) << "every iteration runs";
    EXPECT_TRUE(only<script::SetField>("field on").show);
    EXPECT_FALSE(only<script::SetField>("field off").show);
    const auto side = only<script::SetView>("view side").view;
    EXPECT_EQ(side.azimuth, 90.0);
    EXPECT_EQ(side.elevation, 0.0);
    EXPECT_EQ(only<script::Screenshot>("screenshot out/shot.png").path, "out/shot.png");
    EXPECT_EQ(only<script::MeasureFps>("fps 30").frames, 30);
    only<script::Print>("print");
    only<script::Quit>("quit");
}

TEST(ViewScript, CurveCommandsParseToScreenPoints)
{
    const Polyline stroke = only<script::PickCurve>("stroke 1 2 3.5 -4 5 6").stroke;
    ASSERT_EQ(stroke.rows(), 3);
    ASSERT_EQ(stroke.cols(), 2);
    EXPECT_EQ(stroke.row(1), Eigen::RowVector2d(3.5, -4.0));
    only<script::ClearCurve>("stroke none");
    const Polyline shape = only<script::SetCurveShape>("curve-shape 0 0 1e1 2").shape;
    EXPECT_EQ(shape.row(1), Eigen::RowVector2d(10.0, 2.0));
    const auto target = only<script::SetCurveTarget>("curve-target 7 -1.5 2");
    EXPECT_EQ(target.index, 7);
    EXPECT_EQ(target.target, Eigen::Vector2d(-1.5, 2.0));
    const StrokeOptions band = only<script::SetStrokePick>("stroke-pick band 0.25").stroke;
    EXPECT_EQ(band.pick, StrokePick::Band);
    EXPECT_EQ(band.radius, 0.25);
    const StrokeOptions thin = only<script::SetStrokePick>("stroke-pick thin").stroke;
    EXPECT_EQ(thin.pick, StrokePick::Thin);
    EXPECT_EQ(thin.radius, 0.0) << "0: the default radius";
    EXPECT_EQ(only<script::Save>("save out/posed.obj").path, "out/posed.obj");
    EXPECT_EQ(only<script::SetReach>("curve-reach 0.3").reach, 0.3);
    EXPECT_EQ(refusal("stroke 1 2 3"),
              "edit.txt line 1: stroke '1 2 3': expected X Y X Y ... (at least 2 points)");
    for (const char* text : {"stroke", "stroke 1 2", "stroke 1 2 x 4", "stroke 1 2 inf 4",
                             "curve-shape 1", "curve-target 1 2", "curve-target -1 0 0",
                             "curve-target 1.5 0 0", "curve-target 1 2 3 4", "stroke-pick wide",
                             "stroke-pick band -1", "stroke-pick thin 1 2", "save", "curve-reach 2",
                             "curve-reach x"})
    {
        const std::string what = refusal(std::string("\n") + text + "\n");
        EXPECT_EQ(what.rfind("edit.txt line 2: ", 0), 0u) << text << ": " << what;
    }
}

TEST(ViewScript, CommentsBlankLinesAndLineEndingsAreSkippedAndLinesKeepTheirNumbers)
{
    const Script s = parse("# an edit\n\nrotate x:-15\r\n   \n  falloff sigmoid  \nquit");
    EXPECT_EQ(s.file, "edit.txt");
    ASSERT_EQ(s.lines.size(), 3u);
    EXPECT_EQ(s.lines[0].number, 3);
    EXPECT_EQ(s.lines[1].number, 5);
    EXPECT_EQ(s.lines[2].number, 6);
    EXPECT_EQ(std::get<script::SetFalloff>(s.lines[1].command).falloff.kind, FalloffKind::Sigmoid);
    EXPECT_TRUE(std::holds_alternative<script::Quit>(s.lines[2].command));
    EXPECT_TRUE(parse("").lines.empty());
}

TEST(ViewScript, RefusalsNameTheFileTheLineAndTheValue)
{
    EXPECT_EQ(refusal("rotate x:-15\nspin 3\n"), "edit.txt line 2: unknown command 'spin'");
    EXPECT_EQ(refusal("fps 0"), "edit.txt line 1: fps '0': expected a whole number in [1, 1000000]");
    EXPECT_EQ(refusal("# header\nfield maybe"), "edit.txt line 2: field 'maybe': expected on or off");
    EXPECT_EQ(refusal("screenshot noext"),
              "edit.txt line 1: screenshot 'noext': the screenshot is written as PNG (.png)");
    for (const char* text : {"fps -3", "fps 2.5", "fps many", "fps", "refine 2 -1", "refine 1001",
                             "refine 1.5", "refine 1 2 3", "rotate q:-15", "rotate x", "translate 1,2",
                             "pivot middle", "handle", "fixed", "weights bogus", "distance far",
                             "falloff steep", "interp cubic", "view under", "field", "screenshot",
                             "screenshot shot.jpg", "print now", "quit later"})
    {
        const std::string what = refusal(std::string("\n") + text + "\n");
        EXPECT_EQ(what.rfind("edit.txt line 2: ", 0), 0u) << text << ": " << what;
    }
}

}  // namespace
}  // namespace lapdeform::view
