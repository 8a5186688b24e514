// `lapdeform bench` end to end: the figures it prints and records, on the creature meshes/ ships.
// What is checked is the shape of the output and the counts, never a time.

#include "driver_helpers.h"

#include <lapdeform/deformation.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/names.h>
#include <lapdeform/selection.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace lapdeform {
namespace {

namespace fs = std::filesystem;
using test::Outcome;

using BenchDriver = test::DriverTest;

// The benchmarks' edit: the top tenth of the longest axis bent about another axis, the bottom
// tenth fixed.
const std::string kEdit = "bench creature.obj --handle slab:longest,0.9,1 --fixed slab:longest,0,0.1 "
                          "--rotate x:30 --pivot centroid";

// The configuration line `lapdeform bench` prints for `o`: the flags that reproduce the run
// (surface method, unit weights, no refinement).
std::string configuration(const DeformationOptions& o)
{
    return "--weights " + std::string(to_string(o.laplacian.weighting)) +
           " --normalization row --degenerate skip --distance " +
           std::string(to_string(o.strength.distance)) + " --falloff " +
           std::string(to_string(o.strength.falloff.kind)) + " --interp " +
           std::string(to_string(o.interpolation)) + " --solver " + std::string(to_string(o.solver)) +
           " --ordering " + std::string(to_string(o.ordering)) + " --constraints " +
           std::string(to_string(o.constraints)) + " --handle-weight 1 --fixed-weight 1 --method " +
           std::string(to_string(o.method));
}

// "name value" per line → {name: value}; every name once.
std::map<std::string, std::string> figures(const std::string& out)
{
    std::map<std::string, std::string> result;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);)
    {
        const std::size_t space = line.find(' ');
        const std::size_t value = line.find_first_not_of(' ', space);
        EXPECT_NE(value, std::string::npos) << line;
        const bool fresh = result.emplace(line.substr(0, space), line.substr(value)).second;
        EXPECT_TRUE(fresh) << "repeated: " << line;
    }
    return result;
}

TEST_F(BenchDriver, PrintsOneLinePerFigureAndTheSameAsJson)
{
    const Outcome r = run(kEdit + " --poses 3 --repetitions 2 --json bench.json --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;

    const MeshFile creature = read_mesh(creature_);
    const std::size_t handle = select_vertices("slab:longest,0.9,1", creature.mesh).size();
    const std::size_t fixed = select_vertices("slab:longest,0,0.1", creature.mesh).size();

    const auto f = figures(r.out);
    for (const char* name :
         {"input", "vertices", "faces", "handle", "fixed", "longest_axis", "configuration",
          "repetitions", "poses", "load_ms", "setup_median_ms", "setup_min_ms", "setup_max_ms",
          "pose_median_ms", "pose_min_ms", "pose_max_ms", "peak_rss_mib", "loaded_rss_mib",
          "peak_above_loaded_mib"})
        EXPECT_EQ(f.count(name), 1u) << name;
    EXPECT_EQ(f.size(), 19u);
    EXPECT_EQ(f.at("vertices"), std::to_string(creature.mesh.n_vertices()));
    EXPECT_EQ(f.at("faces"), std::to_string(creature.mesh.n_faces()));
    EXPECT_EQ(f.at("handle"), std::to_string(handle));
    EXPECT_EQ(f.at("fixed"), std::to_string(fixed));
    EXPECT_EQ(f.at("longest_axis"), "z");  // the creature is longest from tail to snout
    EXPECT_EQ(f.at("configuration"), configuration(DeformationOptions{}));

    const auto j = nlohmann::json::parse(test::read_text(dir_ / "bench.json"));
    EXPECT_EQ(j.at("vertices").get<std::size_t>(), creature.mesh.n_vertices());
    EXPECT_EQ(j.at("handle_count").get<std::size_t>(), handle);
    EXPECT_EQ(j.at("fixed_count").get<std::size_t>(), fixed);
    EXPECT_EQ(j.at("repetitions"), 2);
    EXPECT_EQ(j.at("poses"), 3);
    const auto& t = j.at("timings_ms");
    EXPECT_EQ(t.at("setup").size(), 2u);
    EXPECT_EQ(t.at("pose").size(), 6u);  // every pose of every repetition
    for (const char* name : {"load", "setup_median", "setup_min", "setup_max", "pose_median",
                             "pose_min", "pose_max"})
        EXPECT_TRUE(t.at(name).is_number()) << name;
    EXPECT_LE(t.at("setup_min").get<double>(), t.at("setup_median").get<double>());
    EXPECT_LE(t.at("setup_median").get<double>(), t.at("setup_max").get<double>());
    EXPECT_LE(t.at("pose_min").get<double>(), t.at("pose_median").get<double>());
    EXPECT_LE(t.at("pose_median").get<double>(), t.at("pose_max").get<double>());
    const auto& m = j.at("memory_mib");
    EXPECT_GE(m.at("peak_rss").get<double>(), m.at("loaded_rss").get<double>());
    EXPECT_EQ(j.at("configuration").at("solver"), to_string(DeformationOptions{}.solver));
    EXPECT_EQ(j.at("arguments").at("--rotate"), nlohmann::json::array({"x:30"}));
    EXPECT_EQ(j.at("arguments").at("--pivot"), nlohmann::json::array({"centroid"}));
}

TEST_F(BenchDriver, TakesTheEditsDeformationOptions)
{
    const Outcome r = run(kEdit + " --poses 1 --repetitions 1 --preset report --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(figures(r.out).at("configuration"), configuration(DeformationOptions::report()));
    const Outcome lu = run(kEdit + " --poses 1 --repetitions 1 --solver lu --interp blend --quiet");
    ASSERT_EQ(lu.exit_code, 0) << lu.err;
    DeformationOptions explicit_options;
    explicit_options.solver = SolverKind::LU;
    explicit_options.interpolation = Interpolation::MatrixBlend;
    EXPECT_EQ(figures(lu.out).at("configuration"), configuration(explicit_options));
    // The volumetric method names its graph term and weight; a refinement, its count and
    // tolerance (on the small bar: a graph costs more than the edit).
    write_mesh(dir_ / "bar.obj", make_bar().mesh);
    const Outcome vgl = run("bench bar.obj --handle slab:longest,0.9,1 --fixed slab:longest,0,0.1 --rotate x:30 "
                            "--poses 1 --repetitions 1 --method vgl --graph-energy edges --graph-weight 10 "
                            "--rotation-iterations 2 --constraints hard --quiet");
    ASSERT_EQ(vgl.exit_code, 0) << vgl.err;
    DeformationOptions volumetric;
    volumetric.constraints = ConstraintMode::Hard;
    volumetric.method = Method::Volumetric;
    EXPECT_EQ(figures(vgl.out).at("configuration"),
              configuration(volumetric) +
                  " --graph-energy edges --graph-weight 10 --rotation-iterations 2 --rotation-tolerance 0");
}

TEST_F(BenchDriver, ConfigurationLineReproducesTheRun)
{
    // The configuration, pasted into deform, is the same edit as the options it came from:
    // choices off every default, numbers that six digits would round.
    const std::string options = "--weights mean-value --normalization none --clamp --distance hops "
                                "--falloff sigmoid:7.123456789,1.25 --interp blend --constraints hard "
                                "--handle-weight 0.30000000000000004 --fixed-weight 3e-2 "
                                "--rotation-iterations 2 --rotation-tolerance 1e-3";
    const Outcome r = run(kEdit + " --poses 1 --repetitions 1 " + options + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string configuration = figures(r.out).at("configuration");
    const std::string edit = "deform creature.obj --handle slab:longest,0.9,1 --fixed slab:longest,0,0.1 "
                             "--rotate x:30 --pivot centroid --quiet ";
    ASSERT_EQ(run(edit + "-o given.obj " + options).exit_code, 0);
    const Outcome pasted = run(edit + "-o pasted.obj " + configuration);
    ASSERT_EQ(pasted.exit_code, 0) << configuration << ": " << pasted.err;
    EXPECT_EQ(test::read_text(dir_ / "pasted.obj"), test::read_text(dir_ / "given.obj")) << configuration;
}

TEST_F(BenchDriver, BadArgumentsAreRefusedWithOneLine)
{
    for (const std::string& args :
         {kEdit + " --poses 0", kEdit + " --repetitions 0", kEdit + " --solver qr",
          kEdit + " --weights cotan,uniform", kEdit + " --json creature.obj",
          std::string("bench creature.obj --handle slab:longest,0.9,2")})
    {
        SCOPED_TRACE(args);
        const Outcome r = run(args + " --quiet");
        EXPECT_NE(r.exit_code, 0);
        EXPECT_EQ(r.stderr_lines(), 1) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
    }
    EXPECT_TRUE(fs::exists(creature_));
}

// A volumetric setup tells of its phases on stderr as deform's does (the graph, the
// factorisation); the poses run with no sink, and stdout keeps its table of figures.
TEST_F(BenchDriver, ReportsTheSetupsProgressAndKeepsItsTable)
{
    const Outcome r = run(kEdit + " --method vgl --poses 2 --repetitions 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> lines;
    std::istringstream err(r.err);
    for (std::string line; std::getline(err, line);)
        lines.push_back(line);
    const auto first = [&](const std::string& prefix) {
        for (std::size_t k = 0; k < lines.size(); ++k)
            if (lines[k].rfind(prefix, 0) == 0)
                return k;
        return lines.size();
    };
    const std::size_t graph = first("graph    "), factor = first("factor   "), done = first("bench    repetition 1/1");
    ASSERT_LT(graph, lines.size()) << r.err;
    ASSERT_LT(factor, lines.size()) << r.err;
    ASSERT_LT(done, lines.size()) << r.err;
    EXPECT_LT(graph, factor) << r.err;
    EXPECT_LT(factor, done) << r.err;
    EXPECT_EQ(done + 1, lines.size()) << "a line after the setup's: " << r.err;

    const auto f = figures(r.out);
    EXPECT_EQ(f.size(), 19u) << r.out;
    for (const char* name : {"setup_median_ms", "pose_median_ms", "peak_rss_mib"})
        EXPECT_EQ(f.count(name), 1u) << name;
    EXPECT_NE(f.at("configuration").find("--method vgl"), std::string::npos) << r.out;

    const Outcome quiet = run(kEdit + " --method vgl --poses 2 --repetitions 1 --quiet");
    ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
    EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

}  // namespace
}  // namespace lapdeform
