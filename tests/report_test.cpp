// lapdeform::report: the records and tables of the library's results, on hand-built values and
// small meshes whose answers are known.

#include "test_meshes.h"

#include <lapdeform/benchmark.h>
#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>
#include <lapdeform/options/names.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/report/comparison.h>
#include <lapdeform/report/mesh_check.h>
#include <lapdeform/report/records.h>
#include <lapdeform/report/run_records.h>
#include <lapdeform/shapes.h>
#include <lapdeform/timing.h>
#include <lapdeform/validation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace lapdeform {
namespace {

constexpr double kExact = 1e-12;  // sums of a few products of small integers
constexpr double kRoundoff = 1e-9;  // sums over a few hundred faces of rotated coordinates
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Metrics whose every field differs from the others, so that a column reading the wrong field
// shows.
DeformationMetrics distinct_metrics()
{
    DeformationMetrics m;
    m.handle_error_rms = 0.125;
    m.handle_error_max = 0.25;
    m.detail_residual = 0.5;
    m.volume_ratio = 0.75;
    m.edge_distortion_mean = 1.5;
    m.edge_distortion_max = 2.5;
    m.area_distortion_mean = 3.5;
    m.area_distortion_max = 4.5;
    m.angle_distortion_mean_degrees = 5.5;
    m.arap_energy = 6.5;
    m.negative_cotangent_share = 0.0625;
    m.flipped_triangles = 7;
    m.collapsed_triangles = 8;
    return m;
}

// The closed tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward-oriented: volume 1/6.
Mesh tetrahedron()
{
    return test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                           {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}});
}

TEST(MetricColumns, NamesAreUniqueAndEachReadsItsOwnField)
{
    const DeformationMetrics m = distinct_metrics();
    std::set<std::string> names;
    std::set<double> values;
    bool tabulated = true;
    for (const MetricColumn& c : metric_columns())
    {
        EXPECT_TRUE(names.insert(c.name).second) << c.name;
        EXPECT_TRUE(values.insert(c.value(m)).second) << c.name << " reads another's field";
        EXPECT_FALSE(c.tabulated && !tabulated) << c.name << ": the table's columns come first";
        tabulated = c.tabulated;
        EXPECT_NE(std::string(c.meaning), "");
    }
    EXPECT_EQ(names.size(), 13u) << "every field of DeformationMetrics once";
    EXPECT_EQ(metric_columns().front().value(m), m.handle_error_rms);
}

TEST(MetricColumns, VolumeOfAnOpenMeshIsNaN)
{
    DeformationMetrics m = distinct_metrics();
    m.volume_ratio.reset();
    for (const MetricColumn& c : metric_columns())
        EXPECT_EQ(std::isnan(c.value(m)), std::string(c.name) == "volume") << c.name;
}

TEST(MetricsJson, KeysAreTheTableNamesAndValuesItsValues)
{
    const DeformationMetrics m = distinct_metrics();
    const nlohmann::json j = report::metrics_json(m);
    ASSERT_EQ(j.size(), metric_columns().size());
    for (const MetricColumn& c : metric_columns())
    {
        ASSERT_TRUE(j.contains(c.name)) << c.name;
        EXPECT_EQ(j[c.name].get<double>(), c.value(m)) << c.name;
        EXPECT_EQ(j[c.name].is_number_integer(), c.count) << c.name;
    }
    EXPECT_EQ(j["flipped"], 7);
    EXPECT_EQ(j["collapsed"], 8);
    EXPECT_EQ(j["volume"], 0.75);

    DeformationMetrics open = m;
    open.volume_ratio.reset();
    EXPECT_TRUE(report::metrics_json(open)["volume"].is_null());
}

TEST(Cell, FiveSignificantDigitsAndNaAsNotApplicable)
{
    EXPECT_EQ(report::cell(1.0 / 3.0), "0.33333");
    EXPECT_EQ(report::cell(123456.0), "1.2346e+05");
    EXPECT_EQ(report::cell(0.0), "0");
    EXPECT_EQ(report::cell(kNaN), "n/a");
}

TEST(SweptVolumeJson, ScalingAboutAVertexSweepsNothingThroughItsPlane)
{
    // Scaling by k about the origin sweeps (k³ − 1) p₀ · (p₁ × p₂) / 6 per face: zero for every
    // face through the origin, so the whole change (k³ − 1) V is the far face's, which is free.
    const Mesh mesh = tetrahedron();
    const double k = 2.0;
    const Positions scaled = k * positions(mesh);
    const nlohmann::json j = report::swept_volume_json(mesh, scaled, {0, 1, 2}, {3});
    EXPECT_NEAR(j["handle"].get<double>(), 0.0, kExact);
    EXPECT_NEAR(j["fixed"].get<double>(), 0.0, kExact);
    EXPECT_NEAR(j["free"].get<double>(), k * k * k - 1.0, kExact);
}

TEST(SweptVolumeJson, TranslationSweepsAreaTimesNormalMotion)
{
    // Translating by t sweeps A_f n_f · t: the base (area ½, normal −z) sweeps −½ for t = +z,
    // the volume V = 1/6 is unchanged, so the other faces sweep +½.
    const Mesh mesh = tetrahedron();
    Positions moved = positions(mesh);
    moved.col(2).array() += 1.0;
    const nlohmann::json j = report::swept_volume_json(mesh, moved, {0, 1, 2}, {});
    EXPECT_NEAR(j["handle"].get<double>(), -3.0, kExact);
    EXPECT_NEAR(j["free"].get<double>(), 3.0, kExact);
    EXPECT_NEAR(j["fixed"].get<double>(), 0.0, kExact);
}

TEST(SweptVolumeJson, OpenMeshHasNone)
{
    const Mesh mesh = test::right_triangle();
    EXPECT_TRUE(report::swept_volume_json(mesh, positions(mesh), {0}, {1}).is_null());
}

TEST(OptionsJson, RecordsEveryPrintedOptionAsTheTablePrintsIt)
{
    const DeformationOptions o = DeformationOptions::report();
    const nlohmann::json j = report::options_json(o);
    std::size_t printed = 0;
    for (const options::OptionSpec& s : options::option_table())
    {
        if (!s.print)
            continue;
        ++printed;
        const nlohmann::json& v = j.at(std::string(s.key));
        const std::string text = s.print(o);
        switch (s.kind)
        {
        case options::ValueKind::Switch: EXPECT_EQ(v.get<bool>(), text == "true") << s.key; break;
        case options::ValueKind::Real:
            EXPECT_EQ(v.get<double>(), options::parse_number(s.flag, text)) << s.key;
            break;
        case options::ValueKind::Integer: EXPECT_EQ(v.get<int>(), std::stoi(text)) << s.key; break;
        default: EXPECT_EQ(v.get<std::string>(), text) << s.key;
        }
    }
    EXPECT_EQ(j.size(), printed);
    EXPECT_EQ(j.at("weights"), "uniform") << "the report's system";
}

TEST(GraphRecords, SummaryAndJsonNameTheCounts)
{
    GraphStatistics s;
    s.surface_points = 10;
    s.inner_points = 4;
    s.lattice_points = 3;
    s.outer_points = 2;
    s.edges = 50;
    s.components = 1;
    s.lattice_spacing = 0.5;
    s.inner = {0.1, 0.2, 0.3, 0.25};
    s.build_ms = 12.5;
    EXPECT_EQ(report::graph_summary(s), "10 surface, 4 inner-shell, 3 lattice, 2 outer-shell "
                                        "points; 50 edges; 1 component; built in " +
                                            format_ms(12.5));
    s.components = 2;
    EXPECT_NE(report::graph_summary(s).find("; 2 components;"), std::string::npos);
    const nlohmann::json j = report::graph_json(s);
    EXPECT_EQ(j["surface_points"], 10);
    EXPECT_EQ(j["edges"], 50);
    EXPECT_EQ(j["lattice_spacing"], 0.5);
    EXPECT_EQ(j["inner_offset_reached"]["mean"], 0.2);
    EXPECT_EQ(j["inner_offset_reached"]["target_mean"], 0.25);
    EXPECT_EQ(j["build_ms"], 12.5);
}

// Two rows: the first with every metric, the second of an open mesh (no volume ratio).
ComparisonTable two_rows()
{
    ComparisonTable table;
    ComparisonRow a;
    a.metrics = distinct_metrics();
    a.options.interpolation = Interpolation::Slerp;
    a.options.method = Method::Surface;
    a.setup_ms = 2.0;
    a.pose_ms = 0.5;
    ComparisonRow b = a;
    b.metrics.volume_ratio.reset();
    b.options.interpolation = Interpolation::MatrixBlend;
    b.options.method = Method::Volumetric;
    b.setup_ms = 1.0 / 3.0;
    table.rows = {a, b};
    return table;
}

const char* const kHeader = "scheme,interp,method,handle_rms,handle_max,detail,volume,edge_mean,"
                            "edge_max,area_mean,area_max,angle_deg,arap,flipped,setup_ms,pose_ms\n";

TEST(ComparisonTable, CsvHasTenDigitsAndEmptyCellsForNa)
{
    const std::string csv =
        report::comparison_table(two_rows(), {"cotan", "uniform"}, report::TableFormat::Csv);
    EXPECT_EQ(csv, std::string(kHeader) +
                       "cotan,slerp,surface,0.125,0.25,0.5,0.75,1.5,2.5,3.5,4.5,5.5,6.5,7,2,0.5\n"
                       "uniform,blend,vgl,0.125,0.25,0.5,,1.5,2.5,3.5,4.5,5.5,6.5,7,"
                       "0.3333333333,0.5\n");
}

TEST(ComparisonTable, MarkdownHasARuleAndFiveDigitCells)
{
    const std::string md =
        report::comparison_table(two_rows(), {"cotan", "uniform"}, report::TableFormat::Markdown);
    std::string header = kHeader;
    header.pop_back();
    for (std::size_t at; (at = header.find(',')) != std::string::npos;)
        header.replace(at, 1, " | ");
    std::string rule = "|---|---|---|";
    for (int k = 0; k < 13; ++k)  // 11 metric columns and 2 timings, right-aligned
        rule += "---:|";
    EXPECT_EQ(md, "| " + header + " |\n" + rule + "\n" +
                      "| cotan | slerp | surface | 0.125 | 0.25 | 0.5 | 0.75 | 1.5 | 2.5 | 3.5 | "
                      "4.5 | 5.5 | 6.5 | 7 | 2 | 0.5 |\n"
                      "| uniform | blend | vgl | 0.125 | 0.25 | 0.5 | n/a | 1.5 | 2.5 | 3.5 | "
                      "4.5 | 5.5 | 6.5 | 7 | 0.33333 | 0.5 |\n");
}

TEST(ComparisonTable, RefusesNamesThatAreNotOnePerRow)
{
    EXPECT_THROW(report::comparison_table(two_rows(), {"cotan"}, report::TableFormat::Csv),
                 InvalidInput);
}

TEST(ComparisonLegend, NamesTheSharedSetsFieldWeightAndTimedPoses)
{
    ComparisonTable table = two_rows();
    table.rows[0].options.handle_weight = 1000.0 / 3.0;  // the settled weight, as `cell` prints it
    table.rows[0].options.strength.distance = DistanceKind::Hops;
    table.rows[0].options.strength.falloff = Falloff{FalloffKind::Linear};
    ComparisonEdit edit;
    edit.handle = {0, 1, 2};
    edit.fixed = {3, 4};
    ComparisonOptions protocol;
    protocol.timed_poses = 7;
    EXPECT_EQ(report::comparison_legend(table, edit, protocol),
              "Same handle (3 vertices), fixed set (2), strength field (hops, linear) and "
              "soft-constraint weight (333.33) for every row; metrics as in lapdeform/metrics.h; "
              "pose_ms is the median of 7 solves.\n");
    EXPECT_THROW(report::comparison_legend(ComparisonTable{}, edit, protocol), InvalidInput);
}

TEST(ComparisonJson, RowsCarryTheirNamesMetricsSweepsAndTheSettledWeight)
{
    const Mesh mesh = tetrahedron();
    ComparisonTable table = two_rows();
    for (ComparisonRow& row : table.rows)
    {
        row.options.handle_weight = 100.0;  // as the rows settled on it
        row.positions = positions(mesh);    // at rest: nothing swept
    }
    ComparisonEdit edit;
    edit.handle = {3};
    edit.fixed = {0, 1};
    const nlohmann::json j =
        report::comparison_json("tet.obj", mesh, edit, nullptr, table, {"cotan", "uniform"});
    EXPECT_EQ(j["input"], "tet.obj");
    EXPECT_EQ(j["vertices"], 4);
    EXPECT_EQ(j["handle_count"], 1);
    EXPECT_EQ(j["fixed_count"], 2);
    EXPECT_TRUE(j["graph"].is_null());
    // The options the rows share are recorded once; those they differ in only per row.
    EXPECT_EQ(j["handle_weight"], 100.0);
    EXPECT_EQ(j["solver"], report::options_json(DeformationOptions{})["solver"]);
    EXPECT_EQ(j["fixed_weight"], 1.0);
    EXPECT_FALSE(j.contains("interp"));
    EXPECT_FALSE(j.contains("method"));
    ASSERT_EQ(j["rows"].size(), 2u);
    EXPECT_EQ(j["rows"][1]["scheme"], "uniform");
    EXPECT_EQ(j["rows"][1]["interp"], "blend");
    EXPECT_EQ(j["rows"][1]["method"], "vgl");
    EXPECT_EQ(j["rows"][0]["metrics"], report::metrics_json(table.rows[0].metrics));
    EXPECT_TRUE(j["rows"][1]["metrics"]["volume"].is_null());
    EXPECT_EQ(j["rows"][0]["swept_volume"]["free"], 0.0);
    EXPECT_EQ(j["rows"][1]["timings_ms"]["pose"], 0.5);

    table.rows[1].positions.resize(0, 3);  // not kept
    EXPECT_THROW(report::comparison_json("tet.obj", mesh, edit, nullptr, table, {"cotan", "uniform"}),
                 InvalidInput);
    EXPECT_THROW(report::comparison_json("tet.obj", mesh, edit, nullptr, ComparisonTable{}, {}),
                 InvalidInput);
}

// Two triangles making the unit square, and a vertex no face uses: one isolated vertex (a
// warning) and one boundary loop of four edges (a note).
MeshFile square_with_isolated_vertex()
{
    MeshFile file;
    file.mesh = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 2, 0}},
                                {{0, 1, 2}, {0, 2, 3}});
    file.file_vertices = 5;
    file.notices = {"1 polygon triangulated"};
    return file;
}

// A deformer of `options` on the unit icosphere, its handle the cap z > 0.8, its fixed set the
// cap z < −0.8.
Deformer capped_sphere(const Mesh& sphere, const DeformationOptions& options)
{
    Deformer deformer(sphere, options);
    const auto cap = [&](double sign) {
        return test::vertices_where(sphere, [sign](const Vec3& p) { return sign * p.z() > 0.8; });
    };
    deformer.set_constraints(cap(1.0), cap(-1.0));
    return deformer;
}

TEST(DeformationJson, RecordsTheSessionTheEditAndARigidMotionsMetrics)
{
    const Mesh sphere = make_icosphere(2);
    const Deformer deformer = capped_sphere(sphere, {});
    const VertexIndices& handle = deformer.handle();
    report::DeformationRun run;
    run.input = "sphere.obj";
    run.outputs = {"out.obj"};
    run.words.handle = {"sphere:0,0,1,0.6"};
    run.words.fixed = {"sphere:0,0,-1,0.6"};
    run.transform =
        HandleTransform::rotation_about(Vec3::UnitX(), 30.0, Vec3::Zero(), Vec3(0, 0, 2));
    // The rigid image of the whole mesh: every vertex's error is 0 and the volume unchanged.
    run.last = test::rigid_motion(sphere, handle, deformer.fixed(), run.transform).expected;
    run.statistics.iterations = 3;  // not recorded: the options ask for no refinement
    run.timings = {4.0, 5.0, {1.0, 3.0, 2.0}, 6.0};
    const nlohmann::json j = report::deformation_json(deformer, run);

    std::set<std::string> keys;
    for (const auto& item : j.items())
        keys.insert(item.key());
    EXPECT_EQ(keys, (std::set<std::string>{"input", "outputs", "vertices", "faces", "handle_count",
                                           "fixed_count", "region_count", "options", "graph",
                                           "solver", "laplacian", "refinement", "volume_solves",
                                           "strength", "timings_ms", "metrics", "swept_volume"}));
    EXPECT_EQ(j["input"], "sphere.obj");
    EXPECT_EQ(j["outputs"], nlohmann::json({"out.obj"}));
    EXPECT_EQ(j["vertices"], sphere.n_vertices());
    EXPECT_EQ(j["faces"], sphere.n_faces());
    EXPECT_EQ(j["handle_count"], handle.size());
    EXPECT_GT(handle.size(), 0u);
    EXPECT_EQ(j["fixed_count"], deformer.fixed().size());
    EXPECT_EQ(j["region_count"], sphere.n_vertices());  // no region: every vertex may move

    const nlohmann::json& o = j["options"];
    EXPECT_EQ(o["weights"], report::options_json({})["weights"]);
    EXPECT_EQ(o["preset"], "none");
    EXPECT_EQ(o["handle"], nlohmann::json({"sphere:0,0,1,0.6"}));
    EXPECT_EQ(o["roi"], nlohmann::json::array());
    EXPECT_EQ(o["frames"], 1);
    EXPECT_NEAR(o["rotate_degrees"].get<double>(), 30.0, kExact);
    EXPECT_EQ(o["rotate_axis"], nlohmann::json({1.0, 0.0, 0.0}));
    EXPECT_EQ(o["translate"], nlohmann::json({0.0, 0.0, 2.0}));
    EXPECT_EQ(o["pivot"], nlohmann::json({0.0, 0.0, 0.0}));

    EXPECT_TRUE(j["graph"].is_null());  // the surface method builds none
    EXPECT_TRUE(j["refinement"].is_null());
    EXPECT_TRUE(j["volume_solves"].is_null());
    EXPECT_EQ(j["solver"]["unknowns"], deformer.unknowns());
    EXPECT_EQ(j["solver"]["backend"], std::string(to_string(deformer.solver().kind())));
    EXPECT_EQ(j["laplacian"]["zero_rows"], 0);  // a closed manifold mesh has none
    EXPECT_EQ(j["strength"]["unreachable"], 0);
    EXPECT_EQ(j["timings_ms"]["deform_median"], 2.0);
    EXPECT_EQ(j["timings_ms"]["deform"], nlohmann::json({1.0, 3.0, 2.0}));
    EXPECT_EQ(j["timings_ms"]["load"], 4.0);
    EXPECT_EQ(j["timings_ms"]["setup"], 5.0);
    EXPECT_EQ(j["timings_ms"]["write"], 6.0);

    // A rigid motion keeps the volume (V'/V = 1), reaches the handle's targets and sweeps a
    // total of V'/V − 1 = 0.
    EXPECT_NEAR(j["metrics"]["volume"].get<double>(), 1.0, kRoundoff);
    EXPECT_NEAR(j["metrics"]["handle_max"].get<double>(), 0.0, kRoundoff);
    const nlohmann::json& swept = j["swept_volume"];
    EXPECT_NEAR(swept["handle"].get<double>() + swept["fixed"].get<double>() +
                    swept["free"].get<double>(), 0.0, kRoundoff);
}

TEST(DeformationJson, GraphRecordExactlyForTheVolumetricMethodAndOptionalBlocksWhenAsked)
{
    const Mesh sphere = make_icosphere(2);
    DeformationOptions vgl;
    vgl.method = Method::Volumetric;
    vgl.rotation_iterations = 2;
    vgl.preserve_volume = true;
    const Deformer deformer = capped_sphere(sphere, vgl);
    report::DeformationRun run;
    run.preset = "report";
    run.region = {0, 1, 2};
    run.last = positions(sphere);
    run.statistics = {2, 0.25, 7};
    const nlohmann::json j = report::deformation_json(deformer, run);
    ASSERT_NE(deformer.graph(), nullptr);
    EXPECT_EQ(j["graph"], report::graph_json(deformer.graph()->statistics));
    EXPECT_EQ(j["graph"]["surface_points"], sphere.n_vertices());
    EXPECT_EQ(j["options"]["method"], "vgl");
    EXPECT_EQ(j["options"]["preset"], "report");
    EXPECT_EQ(j["region_count"], 3);
    EXPECT_EQ(j["refinement"], nlohmann::json({{"iterations", 2}, {"last_step", 0.25}}));
    EXPECT_EQ(j["volume_solves"], 7);
    // The rest pose: the volume kept, nothing swept.
    EXPECT_NEAR(j["metrics"]["volume"].get<double>(), 1.0, kExact);
    EXPECT_NEAR(j["swept_volume"]["free"].get<double>(), 0.0, kExact);
    EXPECT_EQ(j["timings_ms"]["deform_median"], 0.0);  // no pose timed
}

TEST(DeformationJson, RefusesALastPoseOfAnotherMesh)
{
    const Mesh sphere = make_icosphere(1);
    const Deformer deformer = capped_sphere(sphere, {});
    report::DeformationRun run;
    run.last = Positions::Zero(3, 3);
    EXPECT_THROW(report::deformation_json(deformer, run), InvalidInput);
}

TEST(CurveJson, RecordsTheCurveTheSessionsFixedSetAndEachFrame)
{
    const Mesh grid = make_grid(4, 4);  // vertex (i, j) is j·5 + i
    CurveDeformer session(grid, {});
    session.set_curves({{0, 1, 2, 3, 4}}, {4, 20, 21, 22, 23, 24});  // vertex 4 is on the curve
    report::CurveRun run;
    run.input = "grid.obj";
    run.words = {"ids:row.txt", "front", "on", "arc-length", {"slab:y,0.9,1"}, 0.5, "walk"};
    run.frames = {{"a.txt", "out_000.obj", 0.5, 0.25}, {"b.txt", "out_001.obj", 1.5, 0.75}};
    run.timings = {4.0, 5.0, {1.0, 3.0}, 0.0};
    const nlohmann::json j = report::curve_json(session, run);
    EXPECT_EQ(j["input"], "grid.obj");
    EXPECT_EQ(j["vertices"], 25);
    EXPECT_EQ(j["faces"], grid.n_faces());
    EXPECT_EQ(j["curve"], nlohmann::json({0, 1, 2, 3, 4}));
    EXPECT_EQ(j["fixed_count"], 5);  // the curve's vertex follows the curve
    EXPECT_EQ(j["solver"]["factorizations"], 1);
    EXPECT_EQ(j["solver"]["unknowns"], session.deformer().unknowns());
    const nlohmann::json& o = j["options"];
    EXPECT_EQ(o["weights"], report::options_json({})["weights"]);
    EXPECT_EQ(o["curve"], "ids:row.txt");
    EXPECT_EQ(o["fixed"], nlohmann::json({"slab:y,0.9,1"}));
    EXPECT_EQ(o["stroke_radius"], 0.5);
    EXPECT_EQ(o["stroke_pick"], "walk");
    EXPECT_EQ(j["timings_ms"]["pose_median"], 2.0);
    EXPECT_EQ(j["timings_ms"]["pose"], nlohmann::json({1.0, 3.0}));
    EXPECT_EQ(j["frames"][1], nlohmann::json({{"target", "b.txt"}, {"output", "out_001.obj"},
                                              {"pose_ms", 3.0}, {"max_error", 1.5},
                                              {"rms_error", 0.75}}));
    run.timings.pose_ms.pop_back();
    EXPECT_THROW(report::curve_json(session, run), InvalidInput);
}

// A benchmark of 1 repetition of 2 poses on the 4 × 2 grid (longest along x), its figures
// hand-made so that each shows where it lands.
struct BenchmarkCase
{
    Mesh grid = make_grid(4, 2);
    report::BenchmarkRun run;
    BenchmarkResult result;

    BenchmarkCase()
    {
        run.input = "grid.obj";
        run.handle_count = 3;
        run.fixed_count = 2;
        run.protocol.poses = 2;
        run.protocol.repetitions = 1;
        run.load_ms = 1.5;
        run.arguments = {{"--rotate", {"x:30"}}};
        result.setup_ms = {10.0};
        result.pose_ms = {1.0, 2.0};
        result.setup = {10.0, 10.0, 10.0};
        result.pose = {1.5, 1.0, 2.0};
        result.loaded_rss_mib = 100.0;
        result.peak_rss_mib = 150.5;
    }
};

TEST(BenchmarkRecords, JsonHoldsCountsConfigurationTimesAndMemory)
{
    const BenchmarkCase c;
    const nlohmann::json j = report::benchmark_json(c.grid, c.run, c.result);
    EXPECT_EQ(j["input"], "grid.obj");
    EXPECT_EQ(j["vertices"], 15);  // (4 + 1) × (2 + 1)
    EXPECT_EQ(j["faces"], 16);
    EXPECT_EQ(j["handle_count"], 3);
    EXPECT_EQ(j["fixed_count"], 2);
    EXPECT_EQ(j["configuration"], report::options_json({}));
    EXPECT_EQ(j["arguments"], nlohmann::json({{"--rotate", {"x:30"}}}));
    EXPECT_EQ(j["repetitions"], 1);
    EXPECT_EQ(j["poses"], 2);
    EXPECT_EQ(j["timings_ms"]["load"], 1.5);
    EXPECT_EQ(j["timings_ms"]["setup"], nlohmann::json({10.0}));
    EXPECT_EQ(j["timings_ms"]["pose"], nlohmann::json({1.0, 2.0}));
    EXPECT_EQ(j["timings_ms"]["pose_median"], 1.5);
    EXPECT_EQ(j["timings_ms"]["pose_max"], 2.0);
    EXPECT_EQ(j["memory_mib"], nlohmann::json({{"peak_rss", 150.5},
                                               {"loaded_rss", 100.0},
                                               {"peak_above_loaded", 50.5}}));
}

TEST(BenchmarkRecords, FiguresAreOnePaddedLineEach)
{
    const BenchmarkCase c;
    const std::string text = report::benchmark_figures(c.grid, c.run, c.result);
    EXPECT_EQ(text.substr(0, text.find("configuration")),
              "input                  grid.obj\n"
              "vertices               15\n"
              "faces                  16\n"
              "handle                 3\n"
              "fixed                  2\n"
              "longest_axis           x\n");
    EXPECT_NE(text.find("configuration          " + options::option_flags({}) + "\n"),
              std::string::npos);
    EXPECT_NE(text.find("\nrepetitions            1\nposes                  2\n"
                        "load_ms                1.5\n"),
              std::string::npos);
    const std::string tail = "pose_median_ms         1.5\n"
                             "pose_min_ms            1\n"
                             "pose_max_ms            2\n"
                             "peak_rss_mib           150.5\n"
                             "loaded_rss_mib         100\n"
                             "peak_above_loaded_mib  50.5\n";
    ASSERT_GE(text.size(), tail.size());
    EXPECT_EQ(text.substr(text.size() - tail.size()), tail);
}

TEST(MeshCheck, ExampleFieldsFollowTheFindingKinds)
{
    EXPECT_TRUE(report::example_fields(FindingKind::EmptyMesh).empty());
    const auto edge = report::example_fields(FindingKind::NonManifoldEdges);
    ASSERT_EQ(edge.size(), 3u);
    EXPECT_EQ(std::string(edge[2]), "faces");
    EXPECT_EQ(report::example_json(FindingKind::NonManifoldEdges, {4, 9, 3}),
              nlohmann::json({{"vertices", {4, 9}}, {"faces", 3}}));
    EXPECT_EQ(report::example_json(FindingKind::InconsistentOrientation, {4, 9}),
              nlohmann::json({4, 9}));
    EXPECT_EQ(report::example_json(FindingKind::DuplicateFaces, {4, 1}),
              nlohmann::json({{"face", 4}, {"earlier_face", 1}}));

    Finding f;
    f.kind = FindingKind::NonManifoldEdges;
    f.count = 3;
    f.examples = {{5, 9, 3}, {6, 7, 4}};
    EXPECT_EQ(report::example_text(f), " — e.g. edge 5-9 (faces 3); edge 6-7 (faces 4); …");
    f.kind = FindingKind::DuplicateFaces;
    f.count = 1;
    f.examples = {{4, 1}};
    EXPECT_EQ(report::example_text(f), " — e.g. face 4 (earlier_face 1)");
    f.examples.clear();
    EXPECT_EQ(report::example_text(f), "");
}

TEST(MeshCheck, TextNamesCountsBoundsNoticesAndFindings)
{
    const MeshFile file = square_with_isolated_vertex();
    const MeshReport found = validate_mesh(file);
    ASSERT_EQ(found.count(FindingKind::IsolatedVertices), 1u);
    ASSERT_EQ(found.find(FindingKind::IsolatedVertices)->severity, Severity::Warning);
    EXPECT_EQ(report::bounds_text(found), "[0, 0, 0] to [2, 2, 0], diagonal 2.82843");

    std::string expected = "mesh     square.obj: 5 vertices, 2 faces, 5 edges, 1 component(s), "
                           "1 boundary loop(s)\n"
                           "bounds   [0, 0, 0] to [2, 2, 0], diagonal 2.82843\n"
                           "read     1 polygon triangulated\n";
    for (const Finding& f : found.findings)
    {
        std::string severity(to_string(f.severity));
        severity.resize(8, ' ');
        expected += severity + " " + std::string(to_string(f.kind)) + ": " + f.message +
                    report::example_text(f) + "\n";
    }
    EXPECT_NE(expected.find("isolated_vertices: "), std::string::npos) << expected;
    EXPECT_NE(expected.find(" — e.g. vertex 4\n"), std::string::npos) << expected;
    EXPECT_EQ(report::check_text("square.obj", file, found), expected + "result   deformable\n");
    EXPECT_FALSE(report::check_fails(found));

    const report::CheckOptions strict{true};
    EXPECT_TRUE(report::check_fails(found, strict)) << "the isolated vertex is a warning";
    EXPECT_EQ(report::check_text("square.obj", file, found, strict),
              expected + "result   deformable (failed: --strict and warnings)\n");
}

TEST(MeshCheck, JsonRecordsWhatTheTextSays)
{
    const MeshFile file = square_with_isolated_vertex();
    const MeshReport found = validate_mesh(file);
    const nlohmann::json j = report::check_json("square.obj", file, found);
    EXPECT_EQ(j["input"], "square.obj");
    EXPECT_EQ(j["vertices"], 5);
    EXPECT_EQ(j["faces"], 2);
    EXPECT_EQ(j["edges"], 5);
    EXPECT_EQ(j["boundary_loops"], 1);
    EXPECT_EQ(j["bounding_box"]["max"], nlohmann::json({2.0, 2.0, 0.0}));
    EXPECT_EQ(j["notices"], nlohmann::json({"1 polygon triangulated"}));
    EXPECT_TRUE(j["deformable"].get<bool>());
    EXPECT_TRUE(j["passed"].get<bool>());
    EXPECT_FALSE(report::check_json("square.obj", file, found, {true})["passed"].get<bool>());
    ASSERT_EQ(j["findings"].size(), found.findings.size());
    bool isolated = false;
    for (const nlohmann::json& f : j["findings"])
        if (f["kind"] == "isolated_vertices")
        {
            isolated = true;
            EXPECT_EQ(f["severity"], "warning");
            EXPECT_EQ(f["count"], 1);
            EXPECT_EQ(f["examples"], nlohmann::json::parse(R"([{"vertex": 4}])"));
        }
    EXPECT_TRUE(isolated);
}

}  // namespace
}  // namespace lapdeform
