// `lapdeform curve` end to end: a bar's top line bent by a target file, retargeting frames on one
// factorisation, and bad input refused in one line with nothing written.

#include "driver_helpers.h"
#include "test_meshes.h"

#include <lapdeform/curve.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/shapes.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace lapdeform {
namespace {

constexpr double kWritten = 1e-6; // positions through an OBJ file (printed with enough digits)

class CurveDriver : public test::DriverTest
{
  protected:
    void SetUp() override
    {
        DriverTest::SetUp();
        write_mesh(dir_ / "bar.obj", bar_.mesh, bar_.groups);
        const VertexIndices ends =
            test::vertices_where(bar_.mesh,
                                 [](const Vec3& p)
                                 {
                                     return std::abs(p.y() - 0.5) < 1e-12 &&
                                            std::abs(p.z()) < 1e-12 &&
                                            (p.x() < 1e-12 || p.x() > 10.0 - 1e-12);
                                 });
        path_ = "path:" + std::to_string(ends[0]) + "," + std::to_string(ends[1]);
    }

    // An arc of the bar's length bending by `angle` in the front plane, as a target file.
    void write_arc(const std::string& name, double angle) const
    {
        std::string text = "# an arc of length 10\n";
        const double R = 10.0 / angle;
        for (int k = 0; k <= 100; ++k)
        {
            const double phi = angle * k / 100;
            text += std::to_string(R * std::sin(phi)) + " " +
                    std::to_string(0.5 - R * (1.0 - std::cos(phi))) + "\n";
        }
        test::write_text(dir_ / name, text);
    }

    Shape bar_ = make_bar(10.0, 1.0, 20, 3);
    std::string path_;
};

TEST_F(CurveDriver, HardCurveReachesItsTargetAndFramesShareOneFactorisation)
{
    write_arc("bend.txt", 1.0);
    test::Outcome r =
        run("curve bar.obj -o bent.obj --curve " + path_ +
            " --target bend.txt --fixed group:left_end --constraints hard --report r.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json report = nlohmann::json::parse(test::read_text(dir_ / "r.json"));
    EXPECT_EQ(report["frames"][0]["max_error"].get<double>(), 0.0);
    EXPECT_EQ(report["solver"]["factorizations"].get<int>(), 1);
    // The file holds what the library computes for the same edit.
    const MeshFile bent = read_mesh(dir_ / "bent.obj");
    CurveOptions options;
    options.deformation.constraints = ConstraintMode::Hard;
    const VertexIndices curve = report["curve"].get<VertexIndices>();
    VertexIndices fixed;
    for (int i : test::vertices_where(bar_.mesh, [](const Vec3& p) { return p.x() < 1e-12; }))
        if (i != curve.front())
            fixed.push_back(i);
    std::ifstream target(dir_ / "bend.txt");
    const Positions expected =
        curve_deform(bar_.mesh, {curve}, {read_polyline(target, "bend.txt")}, fixed, options)
            .positions;
    EXPECT_LE(test::max_distance(positions(bent.mesh), expected), kWritten);

    // A folder of frames and a file: three frames, one factorisation.
    std::filesystem::create_directories(dir_ / "frames");
    write_arc("frames/a.txt", 0.5);
    write_arc("frames/b.txt", -0.5);
    r = run("curve bar.obj -o wag.obj --curve " + path_ +
            " --target frames --target bend.txt --fixed group:left_end --report w.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    report = nlohmann::json::parse(test::read_text(dir_ / "w.json"));
    EXPECT_EQ(report["solver"]["factorizations"].get<int>(), 1);
    ASSERT_EQ(report["frames"].size(), 3u);
    for (const char* name : {"wag_000.obj", "wag_001.obj", "wag_002.obj"})
        EXPECT_TRUE(std::filesystem::exists(dir_ / name)) << name;
    EXPECT_NE(report["frames"][0]["target"].get<std::string>().find("a.txt"), std::string::npos);
}

TEST_F(CurveDriver, StrokeIsOneVertexAStepUnlessABandIsAsked)
{
    // From the front, along y = 0 from x = 1.1 to 8.9: the front face's row at z = 0.5 (16
    // vertices, x = 2·10/19 ... 17·10/19), and as a band of radius 0.55 the rows at y = ±0.5 too.
    write_arc("bend.txt", 1.0);
    test::write_text(dir_ / "stroke.txt", "1.1 0\n8.9 0\n");
    const std::string common =
        "curve bar.obj -q -o out.obj --curve stroke:stroke.txt --target bend.txt --fixed group:left_end ";
    ASSERT_EQ(run(common + "--report thin.json").exit_code, 0);
    ASSERT_EQ(run(common + "--stroke-pick band --stroke-radius 0.55 --report band.json").exit_code, 0);
    const auto curve_of = [&](const char* report) {
        return nlohmann::json::parse(test::read_text(dir_ / report))["curve"].get<VertexIndices>();
    };
    const Positions P = positions(bar_.mesh);
    const VertexIndices thin = curve_of("thin.json");
    ASSERT_EQ(thin.size(), 16u);
    for (std::size_t k = 0; k < thin.size(); ++k)
    {
        EXPECT_EQ(P(thin[k], 1), 0.0);
        EXPECT_EQ(P(thin[k], 2), 0.5);
        if (k > 0)
        {
            EXPECT_GT(P(thin[k], 0), P(thin[k - 1], 0)) << "in the stroke's order";
        }
    }
    EXPECT_EQ(curve_of("band.json").size(), 48u);
    EXPECT_EQ(nlohmann::json::parse(test::read_text(dir_ / "band.json"))["options"]["stroke_pick"], "band");
    const test::Outcome r = run(common + "--stroke-pick wide");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("--stroke-pick"), std::string::npos) << r.err;
}

TEST_F(CurveDriver, BadInputGetsOneLineAndWritesNothing)
{
    write_arc("bend.txt", 1.0);
    test::write_text(dir_ / "one.txt", "1 2\n");
    test::write_text(dir_ / "three.txt", "0 0\n1 0\n2 0\n");  // not one point per curve vertex
    test::write_text(dir_ / "nan.txt", "0 0\n1 nan\n");
    test::write_text(dir_ / "gap.txt", "0\n2\n");
    test::write_text(dir_ / "far.txt", "100 100\n101 100\n");
    const std::string common = "curve bar.obj -q -o out.obj ";
    const std::pair<std::string, std::string> cases[] = {
        {"--curve ids:gap.txt --target bend.txt",
         "vertices 0 and 2 (positions 0 and 1) share no edge"},
        {"--curve " + path_ + " --target one.txt", "at least 2 points, got 1"},
        {"--curve " + path_ + " --target nan.txt", "nan.txt:2: 'nan' is not a finite number"},
        {"--curve stroke:far.txt --target bend.txt", "picks 0 visible vertices"},
        {"--curve " + path_ + " --target bend.txt --view top,1", "view 'top,1'"},
        {"--curve " + path_ + " --target bend.txt --scale clamped:2,1", "--scale 'clamped:2,1'"},
        {"--curve wiggle:1 --target bend.txt", "expected ids:FILE, sequence:FILE, path:I,J,K or stroke:FILE"},
        {"--curve " + path_ + " --target three.txt --match vertices", "--target 'three.txt': curve 0 has "},
    };
    for (const auto& [args, message] : cases)
    {
        const test::Outcome r = run(common + args);
        EXPECT_EQ(r.exit_code, 1) << args;
        EXPECT_EQ(r.stderr_lines(), 1) << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir_ / "out.obj")) << args;
    }
}

}  // namespace
}  // namespace lapdeform
