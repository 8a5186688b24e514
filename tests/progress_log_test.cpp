// The driver's progress lines: the bar and the end lines as pure functions, the log as a sink
// on a stream that is not a terminal, and the driver's stderr under a pipe — with the other
// lines a user acts on: the identity edit's notice, --clamp with uniform weights, degenerate
// triangles under uniform weights, the picture's view, and errors that name the file.

#include "driver_helpers.h"
#include "edit_view.h"
#include "output.h"
#include "progress_log.h"

#include <lapdeform/errors.h>
#include <lapdeform/progress.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

namespace lapdeform {
namespace {

namespace fs = std::filesystem;
using cli::Log;
using test::Outcome;
using test::write_text;

TEST(ProgressBar, FillsInProportionAndClampsItsFraction)
{
    EXPECT_EQ(cli::progress_bar("graph    ", 0.5, 3.2, 10), "graph    [#####     ]  50%  3 s");
    EXPECT_EQ(cli::progress_bar("", 0.0, 0.0, 4), "[    ]   0%  0 s");
    EXPECT_EQ(cli::progress_bar("", 1.0, 12.0, 4), "[####] 100%  12 s");
    // Out of [0, 1], or not a number: clamped, never a bar longer than its width.
    EXPECT_EQ(cli::progress_bar("", 7.0, 1.0, 4), "[####] 100%  1 s");
    EXPECT_EQ(cli::progress_bar("", -1.0, 1.0, 4), "[    ]   0%  1 s");
    EXPECT_EQ(cli::progress_bar("", std::numeric_limits<double>::quiet_NaN(), 1.0, 4), "[    ]   0%  1 s");
    // A cell fills only once its whole share is done.
    EXPECT_EQ(cli::progress_bar("", 0.249, 0.0, 4), "[    ]  24%  0 s");
    EXPECT_EQ(cli::progress_bar("", 0.25, 0.0, 4), "[#   ]  25%  0 s");
}

TEST(ProgressBar, EndLinesListTheFigures)
{
    EXPECT_EQ(cli::end_line("graph    ", {{"surface points", 14.0}, {"edges", 3.0}}, 2.1),
              "graph    14 surface points, 3 edges in 2.10 ms");
    EXPECT_EQ(cli::end_line("refine   ", {{"last step", 0.00125}}, 1500.0), "refine   0.00125 last step in 1.500 s");
    EXPECT_EQ(cli::end_line("basis    ", {}, 1.0), "basis    done in 1.00 ms");
}

TEST(ProgressLog, PrintsTheLongPhasesAndAGraphsFiguresWithoutCarriageReturns)
{
    std::ostringstream out;
    Log log(false, out, false);
    log.begin(Phase::Graph, cli::kAnnouncedGraphVertices);
    log.advance(0.5);
    log.advance(1.0);
    log.end(true, {{"surface points", 10000.0}});
    log.begin(Phase::Analysis, 10);  // small: quiet
    log.advance(1.0);
    log.end(true, {{"unknowns", 10.0}});
    log.begin(Phase::Factorization, cli::kAnnouncedNonZeros);
    log.end(false, {});  // failed: its begin line, no end line
    const std::string text = out.str();
    EXPECT_EQ(text.find('\r'), std::string::npos);
    EXPECT_EQ(text.rfind("graph    building the volumetric graph of 10000 vertices\n"
                         "graph    10000 surface points in ", 0), 0u) << text;
    EXPECT_EQ(text.find("analysis"), std::string::npos) << text;
    EXPECT_NE(text.find("factor   factorising a system of 300000 non-zeros\n"), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3) << text;

    std::ostringstream none;
    Log quiet(true, none, true);
    quiet.begin(Phase::Graph, cli::kAnnouncedGraphVertices);
    quiet.advance(1.0);
    quiet.end(true, {{"edges", 1.0}});
    quiet.line("load     ...");
    EXPECT_EQ(none.str(), "");
}

TEST(ProgressLog, NamesEachSchemeOfAComparison)
{
    std::ostringstream out;
    Log log(false, out, false);
    log.name_schemes({"uniform", "cotan"});
    for (int pass = 0; pass < 2; ++pass)
    {
        log.begin(Phase::Comparison, 2);
        for (int k = 0; k < 2; ++k)
        {
            log.begin(Phase::Scheme, 10);  // a row of the table, however small
            log.end(true, {{"handle RMS error", 0.5}});
        }
        log.end(true, {});
    }
    const std::string text = out.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 8) << text;
    EXPECT_EQ(text.rfind("compare  uniform: setting up and posing\ncompare  uniform: 0.5 handle RMS error in ", 0), 0u)
        << text;
    EXPECT_NE(text.find("compare  cotan: setting up and posing\n"), std::string::npos) << text;
    // Each pass names its schemes from the first again.
    std::size_t runs = 0;
    for (auto at = text.find("uniform: setting"); at != std::string::npos; at = text.find("uniform: setting", at + 1))
        ++runs;
    EXPECT_EQ(runs, 2u) << text;
}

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
