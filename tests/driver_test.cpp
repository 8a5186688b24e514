// The driver end to end: real processes on generated meshes, and every bad input the issue lists.

#include "driver_helpers.h"

#include <lapdeform/colormap.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/metrics.h>
#include <lapdeform/shapes.h>
#include <lapdeform/solver.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lapdeform {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::read_text;
using test::write_text;

class Driver : public test::DriverTest
{
  protected:
    // Expects a failure with one line on stderr mentioning `needle`, and no file `output` made.
    void expect_refused(const std::string& args, const std::string& needle, const fs::path& output = "out.obj")
    {
        SCOPED_TRACE(args);
        const Outcome r = run(args);
        EXPECT_NE(r.exit_code, 0);
        EXPECT_EQ(r.stderr_lines(), 1) << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir_ / output)) << output;
    }

    // `deform ARGS -o OUTPUT --quiet` over an existing OUTPUT under an address-space limit
    // (`ulimit -v`, kB), which makes an allocation fail as an exhausted machine does; `timeout`
    // ends a hang.
    Outcome deform_under_limit(const std::string& args, const std::string& output,
                               const char* limit_kb)
    {
        write_text(dir_ / output, "previous result\n");
        return test::run_driver(dir_, "deform " + args + " -o " + output + " --quiet",
                                std::string("ulimit -v ") + limit_kb + " && timeout 60");
    }
};

constexpr const char* kOutOfMemory =
    "lapdeform: out of memory (a large factorisation shrinks with --constraints hard or a --roi)\n";

TEST_F(Driver, ReportsHeadEditOnTheCreature)
{
    const Outcome r = run("deform creature.obj -o raised.obj --handle group:head --rotate x:-15 "
                      "--preset report --report report.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("setup"), std::string::npos);

    const MeshFile in = read_mesh(creature_);
    const MeshFile out = read_mesh(dir_ / "raised.obj");
    ASSERT_EQ(out.mesh.n_vertices(), in.mesh.n_vertices());
    EXPECT_EQ(out.groups.names, in.groups.names);  // groups survive, so the result can be edited again
    const Positions P = positions(in.mesh), X = positions(out.mesh);
    ASSERT_TRUE(X.allFinite());
    const VertexIndices head = in.groups.vertices(in.mesh, "head");
    double head_rise = 0.0;
    for (int i : head)
        head_rise += (X(i, 1) - P(i, 1)) / head.size();
    EXPECT_GT(head_rise, 0.0) << "x:-15 raises a head that points to +z";

    const auto report = nlohmann::json::parse(read_text(dir_ / "report.json"));
    EXPECT_EQ(report["vertices"], in.mesh.n_vertices());
    EXPECT_EQ(report["faces"], in.mesh.n_faces());
    EXPECT_EQ(report["handle_count"], head.size());
    EXPECT_EQ(report["fixed_count"], 0);
    EXPECT_EQ(report["options"]["weights"], "uniform");
    EXPECT_EQ(report["options"]["distance"], "hops");
    EXPECT_EQ(report["options"]["falloff"], "linear");
    EXPECT_EQ(report["options"]["interp"], "blend");
    EXPECT_EQ(report["options"]["solver"], "lu");
    for (const char* t : {"load", "setup", "deform_median"})
        EXPECT_GE(report["timings_ms"][t].get<double>(), 0.0) << t;
    // The closed creature's volume change, split by what each part's surface swept.
    const auto& swept = report["swept_volume"];
    ASSERT_TRUE(swept.is_object()) << swept;
    EXPECT_NEAR(swept["handle"].get<double>() + swept["fixed"].get<double>() + swept["free"].get<double>(),
                report["metrics"]["volume"].get<double>() - 1.0, 1e-12);
}

// With hard constraints the head is exactly turned and the body exactly at rest: the head's faces
// sweep what the rigid turn alone sweeps, the body's nothing.
TEST_F(Driver, ReportsWhatEachPartSwept)
{
    ASSERT_EQ(run("deform creature.obj -o turned.obj --handle group:head --fixed group:body "
                  "--rotate x:-15 --constraints hard --report report.json --quiet").exit_code, 0);
    const MeshFile in = read_mesh(creature_);
    const Positions P = positions(in.mesh);
    const VertexIndices head = in.groups.vertices(in.mesh, "head");
    const Mat3 R = Eigen::AngleAxisd(-15.0 * M_PI / 180.0, Vec3::UnitX()).toRotationMatrix();
    Positions turned = P;
    std::vector<char> in_head(P.rows(), 0);
    for (int i : head)
    {
        turned.row(i) = (R * P.row(i).transpose()).transpose();
        in_head[i] = 1;
    }
    const Eigen::VectorXd swept = swept_volumes(in.mesh, P, turned);
    double head_swept = 0.0;
    for (auto f : in.mesh.faces())
    {
        bool all = true;
        for (auto v : in.mesh.fv_range(f))
            all = all && in_head[v.idx()];
        if (all)
            head_swept += swept(f.idx());
    }
    const auto report = nlohmann::json::parse(read_text(dir_ / "report.json"));
    const auto& split = report["swept_volume"];
    EXPECT_NEAR(split["handle"].get<double>(), head_swept / signed_volume(in.mesh), 1e-9);
    EXPECT_NE(split["handle"].get<double>(), 0.0);
    EXPECT_EQ(split["fixed"].get<double>(), 0.0);
}

TEST_F(Driver, RepeatedHandlesAreTheUnionAndTheInputMayFollowThem)
{
    const Outcome r = run("deform --handle group:head creature.obj --handle group:tail -o out.obj "
                          "--rotate x:-15 --report report.json --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const MeshFile in = read_mesh(creature_);
    VertexIndices both = in.groups.vertices(in.mesh, "head");
    const VertexIndices tail = in.groups.vertices(in.mesh, "tail");
    both.insert(both.end(), tail.begin(), tail.end());
    std::sort(both.begin(), both.end());
    both.erase(std::unique(both.begin(), both.end()), both.end());
    const auto report = nlohmann::json::parse(read_text(dir_ / "report.json"));
    EXPECT_EQ(report["handle_count"], both.size());
}

TEST_F(Driver, RotationIterationsRefineThePoseAndAreReported)
{
    const std::string edit = "deform creature.obj --handle group:tail --fixed group:head --rotate y:40 "
                             "--pivot centroid --quiet";
    ASSERT_EQ(run(edit + " -o explicit.obj").exit_code, 0);
    const Outcome r = run(edit + " -o refined.obj --rotation-iterations 2 --report report.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto report = nlohmann::json::parse(read_text(dir_ / "report.json"));
    EXPECT_EQ(report["options"]["rotation_iterations"], 2);
    EXPECT_EQ(report["refinement"]["iterations"], 2);
    EXPECT_GT(report["refinement"]["last_step"].get<double>(), 0.0);
    const Positions X0 = positions(read_mesh(dir_ / "explicit.obj").mesh);
    const Positions X2 = positions(read_mesh(dir_ / "refined.obj").mesh);
    ASSERT_TRUE(X2.allFinite());
    // The refined transforms move the result (by far more than the files' rounding).
    EXPECT_GT((X2 - X0).cwiseAbs().maxCoeff(), 1e-6 * X0.cwiseAbs().maxCoeff());
    expect_refused("deform creature.obj -o out.obj --handle group:head --rotation-iterations -1 --quiet",
                   "--rotation-iterations");
}

TEST_F(Driver, RotationToleranceEndsTheRefinementEarly)
{
    // A tolerance the first step already meets: one iteration of the thirty runs.
    const Outcome r = run("deform creature.obj -o refined.obj --handle group:tail --fixed group:head --rotate y:40 "
                          "--rotation-iterations 30 --rotation-tolerance 0.5 --report report.json --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto report = nlohmann::json::parse(read_text(dir_ / "report.json"));
    EXPECT_EQ(report["options"]["rotation_tolerance"], 0.5);
    EXPECT_EQ(report["refinement"]["iterations"], 1);
    EXPECT_LE(report["refinement"]["last_step"].get<double>(), 0.5);
    expect_refused("deform creature.obj -o out.obj --handle group:head --rotation-tolerance -1 --quiet",
                   "--rotation-tolerance");
    // Without iterations there is no refinement to stop: refused rather than ignored.
    expect_refused("deform creature.obj -o out.obj --handle group:head "
                   "--rotation-tolerance 1e-3 --quiet",
                   "needs --rotation-iterations");
}

TEST_F(Driver, PreserveVolumeHoldsEveryPartsVolumeAndIsReported)
{
    const Outcome r = run("deform creature.obj -o held.obj --handle group:tail --fixed group:head --rotate y:40 "
                          "--pivot centroid --preserve-volume --report report.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("volume   held with"), std::string::npos) << r.err;
    const auto report = nlohmann::json::parse(read_text(dir_ / "report.json"));
    EXPECT_EQ(report["options"]["preserve_volume"], true);
    EXPECT_GT(report["volume_solves"].get<int>(), 1);
    // The report measures the solution, the file holds it to 17 significant digits: both keep
    // the volume to the constraint's tolerance.
    constexpr double kHeld = 1e-10;
    EXPECT_NEAR(report["metrics"]["volume"].get<double>(), 1.0, kHeld);
    const MeshFile held = read_mesh(dir_ / "held.obj");
    EXPECT_NEAR(signed_volume(held.mesh) / signed_volume(read_mesh(creature_).mesh), 1.0, kHeld);
    // A surface with a boundary has no volume to hold.
    write_mesh(dir_ / "grid.obj", make_grid(6, 6));
    expect_refused("deform grid.obj -o out.obj --handle box:5,5,-1,6,6,1 --fixed box:0,0,-1,1,1,1 "
                   "--translate 0,0,1 --preserve-volume --quiet",
                   "--preserve-volume: grid.obj: the mesh has 24 boundary edges");
    expect_refused("compare grid.obj --handle box:5,5,-1,6,6,1 --translate 0,0,1 --preserve-volume --quiet",
                   "--preserve-volume: grid.obj: the mesh has 24 boundary edges");
}

TEST_F(Driver, FramesShareOneFactorisation)
{
    const Outcome r = run("deform creature.obj -o anim.off --handle group:tail --fixed group:head "
                      "--rotate y:40 --pivot centroid --frames 3 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    for (const char* f : {"anim_000.off", "anim_001.off", "anim_002.off"})
        ASSERT_TRUE(fs::exists(dir_ / f)) << f;
    // Frame 0 is the identity pose: the input itself.
    const Positions P = positions(read_mesh(creature_).mesh);
    const Positions X0 = positions(read_mesh(dir_ / "anim_000.off").mesh);
    EXPECT_LT((X0 - P).cwiseAbs().maxCoeff(), 1e-9 * P.cwiseAbs().maxCoeff());
    const Positions X2 = positions(read_mesh(dir_ / "anim_002.off").mesh);
    EXPECT_GT((X2 - P).cwiseAbs().maxCoeff(), 1.0);
}

TEST_F(Driver, FrameUIsThePoseUOfTheWayThere)
{
    // Frame 1 of 3 of a 90° turn is the 45° edit, also with the report's matrix blend (which
    // blends the per-vertex transforms, never the handle's pose).
    ASSERT_EQ(run("deform creature.obj -o anim.obj --handle group:head --rotate x:-90 --preset report "
                  "--frames 3 --quiet").exit_code, 0);
    ASSERT_EQ(run("deform creature.obj -o half.obj --handle group:head --rotate x:-45 --preset report "
                  "--quiet").exit_code, 0);
    const Positions a = positions(read_mesh(dir_ / "anim_001.obj").mesh);
    const Positions b = positions(read_mesh(dir_ / "half.obj").mesh);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * b.cwiseAbs().maxCoeff());
}

TEST_F(Driver, ErrorsAreOneLineWithoutQuietToo)
{
    const Outcome r = run("deform creature.obj -o out.obj --handle group:nose --rotate x:-15");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.stderr_lines(), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.obj"));
}

TEST_F(Driver, ReportAndOutputsNeverClashOrHalfExist)
{
    expect_refused("deform creature.obj -o out.obj --report out.obj --handle group:head --quiet",
                   "another output");
    expect_refused("deform creature.obj -o out.obj --frames 3 --report out_001.obj --handle group:head --quiet",
                   "another output", "out_000.obj");
    // The report's directory is checked before any work: no mesh is written either.
    expect_refused("deform creature.obj -o out.obj --report nodir/r.json --handle group:head --quiet",
                   "nodir");
    // No temporary file is left beside the outputs.
    for (const auto& entry : fs::directory_iterator(dir_))
        EXPECT_EQ(entry.path().filename().string().find(".lapdeform-"), std::string::npos) << entry.path();
}

TEST_F(Driver, CompareMeasuresEverySchemeOnTheSameEdit)
{
    fs::create_directory(dir_ / "rows");
    const Outcome r = run("compare creature.obj --handle group:head --rotate x:-30 "
                          "--weights uniform,cotan,cotan-clamped,mean-value --interp blend,slerp "
                          "--csv table.csv --json table.json --out-dir rows --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Markdown: a header, a rule and one row per combination.
    EXPECT_GE(std::count(r.out.begin(), r.out.end(), '\n'), 10) << r.out;
    EXPECT_NE(r.out.find("| cotan-clamped | slerp |"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(read_text(dir_ / "table.json"));
    ASSERT_EQ(j["rows"].size(), 8u);
    double lo = 1e300, hi = 0.0;
    for (const auto& row : j["rows"])
    {
        const double e = row["metrics"]["handle_rms"].get<double>();
        lo = std::min(lo, e);
        hi = std::max(hi, e);
        EXPECT_GT(row["metrics"]["volume"].get<double>(), 0.9);  // closed creature: a ratio
        const auto& swept = row["swept_volume"];  // and its change, split by part
        EXPECT_NEAR(swept["handle"].get<double>() + swept["fixed"].get<double>() +
                        swept["free"].get<double>(),
                    row["metrics"]["volume"].get<double>() - 1.0, 1e-12);
        EXPECT_TRUE(fs::exists(dir_ / "rows" /
                               ("creature_" + row["scheme"].get<std::string>() + "_" +
                                row["interp"].get<std::string>() + "_" + row["method"].get<std::string>() + ".obj")));
    }
    EXPECT_LE(hi - lo, 1e-3) << "equal constraint strength across rows";
    const std::string table = read_text(dir_ / "table.csv");
    EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 9);
}

TEST_F(Driver, CompareOutDirMustBeAnExistingDirectory)
{
    const std::string edit = "compare creature.obj --handle group:head --rotate x:-15 --quiet --out-dir ";
    const Outcome missing = run(edit + "rows");
    EXPECT_EQ(missing.exit_code, 1) << missing.err;
    EXPECT_EQ(missing.err, "lapdeform: --out-dir 'rows': no such directory\n");
    write_text(dir_ / "rows", "a file\n");
    const Outcome file = run(edit + "rows");
    EXPECT_EQ(file.exit_code, 1) << file.err;
    EXPECT_EQ(file.err, "lapdeform: --out-dir 'rows': is not a directory\n");
    EXPECT_EQ(read_text(dir_ / "rows"), "a file\n");
}

TEST_F(Driver, ComparePresetReportRunsTheReportsSystemAlone)
{
    const std::string edit = "compare creature.obj --handle group:head --rotate x:-15 --preset report";
    fs::create_directory(dir_ / "rows");
    const Outcome r = run(edit + " --json table.json --out-dir rows --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(read_text(dir_ / "table.json"));
    EXPECT_EQ(j["distance"], "hops");
    EXPECT_EQ(j["falloff"], "linear");
    EXPECT_EQ(j["solver"], "lu");
    EXPECT_EQ(j["handle_weight"], 1.0);  // one row: no weight to raise for agreement
    ASSERT_EQ(j["rows"].size(), 1u);
    EXPECT_EQ(j["rows"][0]["scheme"], "uniform");
    EXPECT_EQ(j["rows"][0]["interp"], "blend");
    EXPECT_EQ(j["rows"][0]["method"], "surface");
    // The row is the report's deformation: what `deform --preset report` writes.
    ASSERT_EQ(run("deform creature.obj -o raised.obj --handle group:head --rotate x:-15 "
                  "--preset report --quiet").exit_code, 0);
    const Positions row = positions(read_mesh(dir_ / "rows/creature_uniform_blend_surface.obj").mesh);
    const Positions raised = positions(read_mesh(dir_ / "raised.obj").mesh);
    EXPECT_LT((row - raised).cwiseAbs().maxCoeff(), 1e-9 * raised.cwiseAbs().maxCoeff());

    // A list given explicitly replaces the preset's one value; the rest of the preset stays.
    const Outcome two = run(edit + " --weights uniform,cotan --json two.json --quiet");
    ASSERT_EQ(two.exit_code, 0) << two.err;
    const auto k = nlohmann::json::parse(read_text(dir_ / "two.json"));
    EXPECT_EQ(k["distance"], "hops");
    EXPECT_EQ(k["solver"], "lu");
    ASSERT_EQ(k["rows"].size(), 2u);
    EXPECT_EQ(k["rows"][0]["scheme"], "uniform");
    EXPECT_EQ(k["rows"][1]["scheme"], "cotan");
    for (const auto& row : k["rows"])
        EXPECT_EQ(row["interp"], "blend");
}

TEST_F(Driver, CompareRefusesWhatCannotBeCompared)
{
    expect_refused("compare creature.obj --handle group:head --rotate x:-15 --weights cotan,bogus --quiet",
                   "bogus");
    expect_refused("compare creature.obj --handle group:head --rotate x:-15 --weights , --quiet", "--weights");
    expect_refused("compare creature.obj --handle all --rotate x:-15 --quiet", "every vertex");
    expect_refused("compare creature.obj --handle group:head --rotate x:-15 --weights cotan --clamp --quiet",
                   "cotan-clamped");
    // An open mesh has no volume ratio: n/a, and the other columns still computed.
    const Shape grid{make_grid(6, 6), {}};
    write_mesh(dir_ / "grid.obj", grid.mesh);
    const Outcome r = run("compare grid.obj --handle box:5,5,-1,6,6,1 --fixed box:0,0,-1,1,1,1 "
                          "--translate 0,0,1 --weights uniform,cotan --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("n/a"), std::string::npos) << r.out;
    // Nor a volume change to split: the deform report says null.
    ASSERT_EQ(run("deform grid.obj -o out.obj --handle box:5,5,-1,6,6,1 --fixed box:0,0,-1,1,1,1 "
                  "--translate 0,0,1 --report report.json --quiet").exit_code, 0);
    const auto report = nlohmann::json::parse(read_text(dir_ / "report.json"));
    EXPECT_TRUE(report["swept_volume"].is_null()) << report["swept_volume"];
    EXPECT_TRUE(report["metrics"]["volume"].is_null());
}

TEST_F(Driver, JsonRecordsTakeFileNamesThatAreNotUtf8)
{
    // Linux file names are bytes: a Latin-1 "café" is no UTF-8, and JSON holds only UTF-8.
    const std::string latin1 = "caf\xe9.obj";
    const std::string replaced = "caf\xef\xbf\xbd.obj";  // U+FFFD in its place
    fs::copy_file(creature_, dir_ / latin1);
    const Outcome deform = run("deform '" + latin1 + "' -o out.obj --handle group:head --rotate x:-15 "
                               "--report report.json --quiet");
    ASSERT_EQ(deform.exit_code, 0) << deform.err;
    EXPECT_EQ(nlohmann::json::parse(read_text(dir_ / "report.json"))["input"], replaced);
    const Outcome check = run("check '" + latin1 + "' --json");
    ASSERT_EQ(check.exit_code, 0) << check.err;
    EXPECT_EQ(nlohmann::json::parse(check.out)["input"], replaced);
}

TEST_F(Driver, FieldWritesStrengthAsQualityAndColour)
{
    const Outcome r = run("field creature.obj --handle group:head --distance geodesic --falloff linear "
                          "-o field.ply --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string ply = read_text(dir_ / "field.ply");
    const std::size_t body = ply.find("end_header\n") + std::string("end_header\n").size();
    ASSERT_NE(body, std::string::npos);
    EXPECT_NE(ply.find("property double quality"), std::string::npos);
    // Vertex records: x, y, z, quality (doubles), red, green, blue (bytes).
    const MeshFile in = read_mesh(creature_);
    const std::size_t record = 4 * sizeof(double) + 3;
    const auto quality = [&](int v) {
        double q;
        std::memcpy(&q, ply.data() + body + v * record + 3 * sizeof(double), sizeof q);
        return q;
    };
    const auto colour = [&](int v) {
        const unsigned char* c =
            reinterpret_cast<const unsigned char*>(ply.data() + body + v * record + 4 * sizeof(double));
        return Rgb{c[0], c[1], c[2]};
    };
    const int head = in.groups.vertices(in.mesh, "head").front();
    EXPECT_EQ(quality(head), 1.0);
    EXPECT_EQ(colour(head), viridis(1.0));
    double lowest = 1.0;
    int farthest = 0;
    for (int v = 0; v < static_cast<int>(in.mesh.n_vertices()); ++v)
        if (quality(v) < lowest)
        {
            lowest = quality(v);
            farthest = v;
        }
    EXPECT_EQ(lowest, 0.0);
    EXPECT_EQ(colour(farthest), viridis(0.0));
    expect_refused("field creature.obj --handle group:head -o field.obj --quiet", ".ply", "field.obj");
}

TEST_F(Driver, PolygonsAreTriangulatedWithANotice)
{
    write_text(dir_ / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    const Outcome r = run("deform quad.obj -o out.obj --handle ids:h.txt --translate 0,0,1 --falloff none");
    // h.txt is missing: fails cleanly first.
    EXPECT_NE(r.exit_code, 0);
    write_text(dir_ / "h.txt", "0 1 2 3\n");
    const Outcome ok = run("deform quad.obj -o out.obj --handle ids:h.txt --translate 0,0,1 --falloff none");
    ASSERT_EQ(ok.exit_code, 0) << ok.err;
    EXPECT_NE(ok.err.find("triangulated"), std::string::npos) << ok.err;
    EXPECT_EQ(read_mesh(dir_ / "out.obj").mesh.n_faces(), 2u);
}

TEST_F(Driver, HelpForTheDriverAndEachCommand)
{
    EXPECT_EQ(run("--help").exit_code, 0);
    EXPECT_EQ(run("deform --help").exit_code, 0);
    EXPECT_EQ(run("generate --help").exit_code, 0);
}

TEST_F(Driver, GenerateWritesTheShippedCreatureAndIsQuietOnRequest)
{
    const Outcome loud = run("generate creature -o loud.obj");
    ASSERT_EQ(loud.exit_code, 0) << loud.err;
    EXPECT_EQ(loud.stderr_lines(), 1) << loud.err;
    EXPECT_NE(loud.err.find("5762 vertices"), std::string::npos) << loud.err;
    for (const auto& [flag, output] : {std::pair{"-q", "q.obj"}, std::pair{"--quiet", "quiet.obj"}})
    {
        SCOPED_TRACE(flag);
        const Outcome r = run(std::string("generate creature -o ") + output + " " + flag);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(r.err, "");
        EXPECT_EQ(r.out, "");
    }
    // The creature that meshes/ ships, byte for byte, whatever is printed.
    for (const char* written : {"loud.obj", "q.obj", "quiet.obj"})
        EXPECT_EQ(read_text(dir_ / written), read_text(creature_)) << written;
}

TEST_F(Driver, BadInputIsRefusedWithOneLineAndNoOutput)
{
    const std::string ok = " -o out.obj --handle group:head --rotate x:-15 --quiet";
    expect_refused("deform missing.obj" + ok, "missing.obj");
    fs::create_directory(dir_ / "folder.obj");
    expect_refused("deform folder.obj" + ok, "folder.obj");
    write_text(dir_ / "garbage.obj", "this is not a mesh\n");
    expect_refused("deform garbage.obj" + ok, "garbage.obj");
    write_text(dir_ / "short.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n");
    expect_refused("deform short.off -o out.obj --handle all --quiet", "short.off");
    write_text(dir_ / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
    expect_refused("deform nan.obj -o out.obj --handle all --quiet", "nan.obj");
    expect_refused("deform creature.obj -o out.obj --handle sphere:0,0,9999,1 --quiet", "sphere");
    expect_refused("deform creature.obj -o out.obj --handle group:nose --quiet", "leg_front_left");
    write_text(dir_ / "ids.txt", "0 1 99999999\n");
    expect_refused("deform creature.obj -o out.obj --handle ids:ids.txt --quiet", "ids.txt");
    expect_refused("deform creature.obj -o out.obj --handle group:head --fixed group:head --quiet", "overlap");
    expect_refused("deform creature.obj -o creature.obj --handle group:head --quiet", "input");
    expect_refused("deform creature.obj -o ./sub/../creature.obj --handle group:head --quiet", "input",
                   "sub");
    expect_refused("deform creature.obj -o out.obj --handle group:head --bogus --quiet", "--bogus");
    expect_refused("deform creature.obj -o out.obj --handle group:head --rotate x:abc --quiet", "--rotate");
    expect_refused("deform creature.obj -o out.obj --handle group:head --rotate 0,0,0:10 --quiet", "--rotate");
    expect_refused("deform creature.obj -o out.obj --handle group:head --weights cotangent --quiet", "--weights");
    expect_refused("deform creature.obj -o out.obj --handle group:head --frames 0 --quiet", "--frames");
    expect_refused("deform creature.obj -o out.obj --handle group:head --falloff sigmoid:1 --quiet", "--falloff");
    expect_refused("deform creature.obj -o out.obj --handle group:head --falloff sigmoid:-56,12 --quiet",
                   "--falloff");
    expect_refused("deform creature.obj -o out.obj --handle group:head --frames 100000000 --quiet", "--frames");
    expect_refused("deform creature.obj -o out.obj --handle group:head --handle-weight 1e308 --quiet",
                   "--handle-weight");
    expect_refused("deform creature.obj -o out.obj --handle ids:. --quiet", "--handle");
    expect_refused("deform creature.obj -o out.obj --handle group:head --weights cotan,uniform --quiet",
                   "--weights");
    expect_refused("deform creature.obj -o out.obj --handle group:head --handle-weight -1 --quiet",
                   "--handle-weight");
    expect_refused("deform creature.obj -o out.xyz --handle group:head --quiet", "out.xyz", "out.xyz");
    expect_refused("deform creature.obj -o nodir/out.obj --handle group:head --quiet", "nodir");
    expect_refused("deform creature.obj --handle group:head --quiet", "--output");
    EXPECT_EQ(read_mesh(creature_).mesh.n_vertices(), make_creature().mesh.n_vertices());
}

TEST_F(Driver, WarnsWhatCheckWouldFindBeforeDeforming)
{
    // Two triangles and a vertex no face uses: deformable, with one warning per finding.
    write_text(dir_ / "loose.obj",
               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 9 9 9\n"
               "f 1 2 3\nf 4 5 6\n");
    const Outcome r = run("deform loose.obj -o out.obj --handle ids:h.txt --fixed ids:f.txt");
    ASSERT_EQ(r.exit_code, 1) << "ids files are missing: refused";
    write_text(dir_ / "h.txt", "0\n");
    write_text(dir_ / "f.txt", "4\n");
    const Outcome ok = run("deform loose.obj -o out.obj --handle ids:h.txt --fixed ids:f.txt --rotate z:10");
    EXPECT_EQ(ok.exit_code, 0) << ok.err;
    EXPECT_NE(ok.err.find("warning: 1 vertex"), std::string::npos) << ok.err;
    EXPECT_NE(ok.err.find("referenced by no face"), std::string::npos) << ok.err;
    EXPECT_NE(ok.err.find("warning: 2 connected parts"), std::string::npos) << ok.err;
    EXPECT_TRUE(fs::exists(dir_ / "out.obj"));
}

TEST_F(Driver, FullDiskIsOneLineAndLosesNothing)
{
    // A file-size limit makes every write past 4 KiB fail as a full disk does (EFBIG; SIGXFSZ
    // ignored, as a full disk sends no signal).
    write_text(dir_ / "out.obj", "previous result\n");
    const Outcome r = test::run_driver(dir_, "deform creature.obj -o out.obj --handle group:head --quiet",
                                       "trap '' XFSZ && ulimit -f 8 &&");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.stderr_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("out.obj: cannot write: File too large"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(".lapdeform-"), std::string::npos) << "names the temporary file: " << r.err;
    EXPECT_EQ(read_text(dir_ / "out.obj"), "previous result\n");
    for (const auto& entry : fs::directory_iterator(dir_))
        EXPECT_TRUE(entry.path().filename() == "out.obj" || entry.path().filename() == "creature.obj")
            << "left behind: " << entry.path();
}

// A selection with a line break and a control byte: one stderr line, the text escaped.
TEST_F(Driver, QuotedTextKeepsTheRefusalOnOneLine)
{
    const Outcome r = run("deform creature.obj --handle \"$(printf 'group:he\\nad\\001')\" --rotate x:10 -o out.obj");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.stderr_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("he\\nad\\x01'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.obj"));
}

TEST_F(Driver, OutOfMemoryIsOneLineAndLosesNothing)
{
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit this test sets";
#else
    if (!solver_available(SolverKind::Cholmod))
        GTEST_SKIP() << "the limits are CHOLMOD's: Eigen's factor of this bar fits in them";
    // A 65k-vertex bar loads in a few MB, its factor needs hundreds. At 300 MB the analysis
    // finds that the factor does not fit and refuses, stating its estimate; at 520 MB (the
    // middle of the limits, about 470 to 560 MB, where this happens) the factor fits the
    // estimate and an allocation fails, where it would be OpenBLAS's buffer, whose mapping
    // OpenBLAS retries forever, unless it is reserved first.
    ASSERT_EQ(run("generate bar --segments 400 --segments-across 40 -o bar.ply --quiet").exit_code, 0);
    for (const char* limit_kb : {"300000", "520000"})
    {
        SCOPED_TRACE(std::string("ulimit -v ") + limit_kb);
        const Outcome r = deform_under_limit(
            "bar.ply --handle slab:longest,0.9,1 --fixed slab:longest,0,0.1 --rotate z:30",
            "out.ply", limit_kb);
        EXPECT_EQ(r.exit_code, 1) << r.err;
        if (std::string(limit_kb) == "300000")
        {
            EXPECT_EQ(r.err.rfind("lapdeform: bar.ply: the surface system: the Cholesky factor", 0), 0u) << r.err;
            EXPECT_NE(r.err.find("needs an estimated"), std::string::npos) << r.err;
            EXPECT_EQ(r.err.find('\n') + 1, r.err.size()) << r.err;
            // The changes that shrink it, as the driver spells them (a surface edit: no graph).
            EXPECT_NE(r.err.find("; it shrinks with --constraints hard or --roi SEL\n"), std::string::npos)
                << r.err;
        }
        else
        {
            EXPECT_EQ(r.err, kOutOfMemory);
        }
        EXPECT_EQ(read_text(dir_ / "out.ply"), "previous result\n");
    }
#endif
}

TEST_F(Driver, AGraphTooLargeIsRefusedNamingTheMethodAndTheGraphsOptions)
{
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit this test sets";
#else
    if (!solver_available(SolverKind::Cholmod))
        GTEST_SKIP() << "the estimate is CHOLMOD's symbolic analysis";
    // The creature's volumetric graph factors into about 120 MiB: at 350 MB of address space the
    // analysis finds about 80 MiB left and refuses, before any numeric work.
    const Outcome r = deform_under_limit("creature.obj --handle group:head --fixed group:body --rotate x:-15 "
                                         "--method vgl",
                                         "out.obj", "350000");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.stderr_lines(), 1) << r.err;
    EXPECT_EQ(r.err.rfind("lapdeform: creature.obj: the volumetric graph's system: the Cholesky factor", 0), 0u)
        << r.err;
    EXPECT_NE(r.err.find("; it shrinks with --constraints hard, --roi SEL, --graph-energy edges or a smaller "
                         "--shell-vertices N\n"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(read_text(dir_ / "out.obj"), "previous result\n");
#endif
}

TEST_F(Driver, LuOutOfMemoryIsOneLineNotACrash)
{
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit this test sets";
#else
    // The LU of the creature's volumetric graph, under limits around what it needs: each limit
    // fits or fails cleanly, UMFPACK's BLAS buffer reserved first (OpenBLAS would retry its
    // mapping forever).
    if (!solver_available(SolverKind::Cholmod))
        GTEST_SKIP() << "without SuiteSparse the LU is Eigen 3.4's SparseLU, which can crash when "
                        "growing its storage fails (a double free at 350 MB)";
    for (const char* limit_kb : {"300000", "350000", "400000"})
    {
        SCOPED_TRACE(std::string("ulimit -v ") + limit_kb);
        const Outcome r = deform_under_limit(
            "creature.obj --handle group:head --method vgl --solver lu", "out.obj", limit_kb);
        ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << "exit " << r.exit_code << ": " << r.err;
        if (r.exit_code == 1)
        {
            EXPECT_EQ(r.err, kOutOfMemory);
            EXPECT_EQ(read_text(dir_ / "out.obj"), "previous result\n");
        }
    }
#endif
}

TEST_F(Driver, FailedRunLeavesAnExistingOutputUntouched)
{
    write_text(dir_ / "out.obj", "previous result\n");
    const Outcome r = run("deform creature.obj -o out.obj --handle group:nose --quiet");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(read_text(dir_ / "out.obj"), "previous result\n");
}

}  // namespace
}  // namespace lapdeform
