// The interactive viewer, started as a user starts it but under Xvfb with a script of edits: its
// screenshot shows the mesh where the view projects it and the controls beside it.

#include "driver_helpers.h"
#include "test_meshes.h"

#include <lapdeform/mesh_io.h>
#include <lapdeform/render.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

namespace lapdeform {
namespace {

// The window the viewer opens and the controls' width (view/src/window.cpp).
constexpr int kWidth = 1280;
constexpr int kHeight = 720;
constexpr int kPanel = 380;
// Two curve sessions on the same stroke and target agree to rounding, relative to the diagonal.
constexpr double kSamePose = 1e-9;

class Viewer : public test::DriverTest
{
  protected:
    void SetUp() override
    {
        if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0)
            GTEST_SKIP() << "xvfb-run is not installed (package xvfb): the viewer needs a display";
        DriverTest::SetUp();
    }

    // Runs `lapdeform view ARGS --script script.txt` on a virtual screen.
    test::Outcome view(const std::string& args, const std::string& script) const
    {
        test::write_text(dir_ / "script.txt", script);
        const std::string xvfb = "xvfb-run -a -s '-screen 0 " + std::to_string(kWidth) + "x" +
                                 std::to_string(kHeight) + "x24'";
        return test::run_driver(dir_, "view " + args + " --script script.txt", xvfb);
    }
};

TEST_F(Viewer, ScriptedEditEndsInAScreenshotOfTheMesh)
{
    const test::Outcome r = view("creature.obj --handle group:head -q",
                                 "rotate x:-15\nfalloff sigmoid\nweights cotan\nview side\n"
                                 "print\nscreenshot shot.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // `print` gives the equivalent deform command line.
    EXPECT_NE(r.out.find("lapdeform deform creature.obj"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--handle group:head"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--falloff sigmoid"), std::string::npos) << r.out;
    const Image shot = read_png(dir_ / "shot.png");
    ASSERT_EQ(shot.width, kWidth);
    ASSERT_EQ(shot.height, kHeight);
    const Rgb white{255, 255, 255};
    // The creature, seen from the side, covers the middle of the view; the view's corners are
    // background; the controls (ImGui's dark theme) fill the left.
    const int centre_x = kPanel + (kWidth - kPanel) / 2;
    EXPECT_NE(shot.at(centre_x, kHeight / 2), white);
    EXPECT_EQ(shot.at(kWidth - 1, 0), white);
    EXPECT_EQ(shot.at(kWidth - 1, kHeight - 1), white);
    const Rgb panel = shot.at(kPanel / 2, kHeight - 20);
    EXPECT_LT(panel[0] + panel[1] + panel[2], 3 * 128);
}

TEST_F(Viewer, PrintedCommandReproducesTheSession)
{
    // Every option the session was started with or changed to reaches the printed command: run
    // as printed, it writes what the same edit written by hand writes.
    const std::string options = "--method vgl --graph-energy edges --lattice-spacing 1.5 --handle-weight 2";
    const test::Outcome r = view("creature.obj --handle group:head " + options + " -q",
                                 "rotate 1,1,0:33.3333333\nrefine 5 0.001\nprint\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string prefix = "lapdeform deform ";
    const auto start = r.out.find(prefix);
    ASSERT_NE(start, std::string::npos) << r.out;
    std::string printed = r.out.substr(start + prefix.size());
    printed = printed.substr(0, printed.find('\n'));
    for (const char* flag : {"--method vgl", "--graph-energy edges", "--lattice-spacing 1.5",
                             "--handle-weight 2", "--rotation-iterations 5", "--rotation-tolerance 0.001"})
        EXPECT_NE(printed.find(flag), std::string::npos) << flag << " in " << printed;
    printed.replace(printed.find("OUTPUT.obj"), 10, "printed.obj");
    ASSERT_EQ(run("deform " + printed + " --quiet").exit_code, 0) << printed;
    ASSERT_EQ(run("deform creature.obj -o by_hand.obj --handle group:head --rotate 1,1,0:33.3333333 " + options +
                  " --rotation-iterations 5 --rotation-tolerance 0.001 --quiet")
                  .exit_code,
              0);
    EXPECT_EQ(test::read_text(dir_ / "printed.obj"), test::read_text(dir_ / "by_hand.obj"));
}

TEST_F(Viewer, CurveDrawnOnTheTailPosesAsTheCurveCommandDoes)
{
    // From the side (screen x = −z, y = y) a stroke along the tail, then its new shape, curled
    // down: the saved pose is `lapdeform curve` of the same stroke and target, the body fixed.
    const std::string stroke = "150 20 200 50 235 100 248 125";
    const std::string shape = "150 20 190 10 215 40 205 70";
    const test::Outcome r = view("creature.obj --fixed group:body -q",
                                 "view side\nstroke " + stroke + "\ncurve-shape " + shape +
                                     "\nsave shaped.obj\nscreenshot shot.png\nquit\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto points = [](std::string xy) {
        std::string lines;
        std::istringstream in(xy);
        for (std::string x, y; in >> x >> y;)
            lines += x + " " + y + "\n";
        return lines;
    };
    test::write_text(dir_ / "stroke.txt", points(stroke));
    test::write_text(dir_ / "shape.txt", points(shape));
    const test::Outcome c = run("curve creature.obj -o by_command.obj --curve stroke:stroke.txt "
                                "--view side --target shape.txt --fixed group:body --quiet");
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const Positions saved = positions(read_mesh(dir_ / "shaped.obj").mesh);
    const Positions expected = positions(read_mesh(dir_ / "by_command.obj").mesh);
    const Positions rest = positions(read_mesh(creature_).mesh);
    ASSERT_EQ(saved.rows(), expected.rows());
    // The files hold 17 significant digits; the two paths lift the same targets apart.
    EXPECT_LT(test::max_distance(saved, expected), kSamePose * test::diagonal(rest));
    EXPECT_GT(test::max_distance(saved, rest), 0.05 * test::diagonal(rest)) << "the tail moved";
    // The targets are drawn over the mesh, in their red.
    const Image shot = read_png(dir_ / "shot.png");
    int red = 0;
    for (int y = 0; y < shot.height; ++y)
        for (int x = kPanel; x < shot.width; ++x)
        {
            const Rgb c = shot.at(x, y);
            red += c[0] > 180 && c[1] < 70 && c[2] < 100;
        }
    EXPECT_GT(red, 20);
}

TEST_F(Viewer, BadScriptLineIsOneLineNamingIt)
{
    const test::Outcome r = view("creature.obj --handle group:head", "rotate x:-15\nspin 3\n");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("script.txt line 2: unknown command 'spin'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lapdeform
