// The driver's lines on stderr (the printer itself is tested in progress_printer_test.cpp):
// the phases among the commands' lines under a pipe, and the other lines a user acts on: the
// identity edit's notice, --clamp with uniform weights, degenerate triangles under uniform
// weights, the picture's view, and errors that name the file.

#include "driver_helpers.h"
#include "edit_view.h"
#include "output.h"

#include <lapdeform/errors.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace lapdeform {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::write_text;

TEST(ProgressOutputs, AWritersRefusalNamesTheTargetNotTheTemporaryFile)
{
    const fs::path dir = fs::temp_directory_path() / ("lapdeform_outputs_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path target = dir / "field.ply";
    {
        Outputs outputs(dir / "in.obj");
        outputs.add(target, "--field-out", true);
        try
        {
            outputs.write(target, [](const fs::path& to) {
                throw InvalidInput(to.string() + ": cannot write: the quality of vertex 0 is not finite");
            });
            ADD_FAILURE() << "the writer's refusal was lost";
        }
        catch (const InvalidInput& e)
        {
            EXPECT_EQ(std::string(e.what()), target.string() + ": cannot write: the quality of vertex 0 is not finite");
        }
    }
    EXPECT_TRUE(fs::is_empty(dir));  // the temporary file is gone with the outputs
    fs::remove_all(dir);
}

class ProgressDriver : public test::DriverTest
{
};

TEST_F(ProgressDriver, TheGraphsLineComesBeforeTheSetupsAndAPipeGetsNoCarriageReturn)
{
    const Outcome r = run("deform creature.obj -o out.obj --handle group:head --fixed group:body "
                          "--rotate x:-15 --method vgl --graph-energy edges");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
    const auto graph = r.err.find("\ngraph    ");
    const auto setup = r.err.find("\nsetup    ");
    ASSERT_NE(graph, std::string::npos) << r.err;
    ASSERT_NE(setup, std::string::npos) << r.err;
    EXPECT_LT(graph, setup) << r.err;
    EXPECT_NE(r.err.find("surface points"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("\ngraph    ", graph + 1), std::string::npos) << "one graph line: " << r.err;
}

TEST_F(ProgressDriver, TheIdentityEditGetsANotice)
{
    const Outcome r = run("deform creature.obj -o out.obj --handle group:head");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("note: neither --rotate nor --translate"), std::string::npos) << r.err;
    const Outcome turned = run("deform creature.obj -o out.obj --handle group:head --rotate x:-15");
    EXPECT_EQ(turned.err.find("neither --rotate"), std::string::npos) << turned.err;
    const Outcome quiet = run("deform creature.obj -o out.obj --handle group:head --quiet");
    EXPECT_EQ(quiet.err, "");
}

TEST_F(ProgressDriver, ClampWithUniformWeightsIsWarnedAbout)
{
    const Outcome r = run("deform creature.obj -o out.obj --handle group:head --rotate x:-15 "
                          "--weights uniform --clamp --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "warning: --clamp: uniform weights are never negative, so there is nothing to clamp\n");
    const Outcome cotangent = run("deform creature.obj -o out.obj --handle group:head --rotate x:-15 --clamp --quiet");
    EXPECT_EQ(cotangent.err, "");
}

TEST_F(ProgressDriver, DegenerateTrianglesUnderUniformWeightsAreNoCotangentWarning)
{
    // Two triangles over a third of zero area (a, b, c collinear), all consistently oriented.
    write_text(dir_ / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 1 1 0\n"
                                  "f 1 2 4\nf 2 3 4\nf 1 3 2\n");
    write_text(dir_ / "h.txt", "3\n");
    const std::string edit = "deform flat.obj -o out.obj --handle ids:h.txt --translate 0,0,1 --quiet";
    const Outcome cotangent = run(edit);
    ASSERT_EQ(cotangent.exit_code, 0) << cotangent.err;
    EXPECT_NE(cotangent.err.find("cotangent"), std::string::npos) << cotangent.err;
    const Outcome uniform = run(edit + " --weights uniform");
    ASSERT_EQ(uniform.exit_code, 0) << uniform.err;
    EXPECT_EQ(uniform.err, "");
}

TEST(ProgressViews, TheViewOfAnEditFollowsItsMotion)
{
    EXPECT_EQ(cli::view_of_edit(HandleTransform()), "front");
    EXPECT_EQ(cli::view_of_edit(HandleTransform::rotation_about(Vec3::UnitY(), 30.0)), "0,90");
    EXPECT_EQ(cli::view_of_edit(HandleTransform::rotation_about(Vec3::UnitZ(), -30.0)), "0,0");
    EXPECT_EQ(cli::view_of_edit(HandleTransform::rotation_about(Vec3(1, 0, 1), 30.0)), "45,0");
    // A translation alone: the standard view most nearly across it.
    EXPECT_EQ(cli::view_of_edit(HandleTransform::rotation_about(Vec3::UnitX(), 0.0, Vec3::Zero(), Vec3(0, 0, 2))), "side");
    EXPECT_EQ(cli::view_of_edit(HandleTransform::rotation_about(Vec3::UnitX(), 0.0, Vec3::Zero(), Vec3(0, 1, 0))), "front");
}

}  // namespace
}  // namespace lapdeform
