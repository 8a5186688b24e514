// The edit table and the batch runner: an edit read the same way from every front end, grouped by
// factorisation, posed as a fresh session would pose it, and resumed by file times.

#include "driver_helpers.h"
#include "temp_dir.h"

#include <lapdeform/batch.h>
#include <lapdeform/options/edit_table.h>

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <thread>

namespace lapdeform {
namespace {

using test::TempDir;
using test::write_text;
namespace fs = std::filesystem;

// Positions compared relative to the mesh's bounding-box diagonal.
constexpr double kSolve = 1e-9;      // a solve against its analytic answer
constexpr double kRounding = 1e-12;  // two factorisations' solves of one system

fs::path bar_path() { return fs::path(LAPDEFORM_SOURCE_DIR) / "meshes/bar.obj"; }

std::string refusal(const options::EditTexts& given, std::string_view command = "deform")
{
    try
    {
        options::edit_words_from(given, command, options::Naming::Key);
    }
    catch (const InvalidInput& e)
    {
        return e.what();
    }
    return "";
}

TEST(EditTable, FlagsAreTheKeysSpelledAsFlags)
{
    std::set<std::string_view> keys;
    for (const options::EditWordSpec& s : options::edit_table())
    {
        std::string flag = "--" + std::string(s.key);
        std::replace(flag.begin(), flag.end(), '_', '-');
        EXPECT_EQ(s.flag, flag);
        EXPECT_TRUE(keys.insert(s.key).second) << s.key;
        EXPECT_EQ(options::find_key(s.key), nullptr) << s.key << " is also a deformation option";
        EXPECT_FALSE(s.help.empty());
        EXPECT_NE(s.commands, 0u);
    }
}

TEST(EditTable, EveryPrintedValueReadsBackTheSame)
{
    const options::EditTexts given = {{"rotate", {"0.5,-1,2:37.25"}}, {"pivot", {"1,2,3"}},
                                      {"translate", {"0.1,0,-4"}},    {"frames", {"12"}},
                                      {"non_manifold", {"refuse"}}};
    const options::EditWords w = options::edit_words_from(given, "", options::Naming::Key);
    EXPECT_EQ(w.rotate.axis, Vec3(0.5, -1, 2));
    EXPECT_EQ(w.rotate.degrees, 37.25);
    EXPECT_EQ(w.pivot.point, Vec3(1, 2, 3));
    EXPECT_EQ(w.frames, 12);
    EXPECT_EQ(w.non_manifold, NonManifoldPolicy::Refuse);
    for (const auto& [key, texts] : given)
    {
        const options::EditWordSpec* s = options::find_edit_key(key);
        options::EditWords again;
        s->apply(again, s->flag, s->print(w));
        EXPECT_EQ(s->print(again), s->print(w)) << key;
    }
    EXPECT_EQ(options::find_edit_key("pivot")->default_text(), "origin");
    EXPECT_EQ(options::find_edit_key("rotate")->default_text(), "");  // --help shows no "x:0"
    EXPECT_EQ(options::find_edit_key("frames")->default_text(), "1");
}

TEST(EditTable, RefusalsNameTheWordAndWhatIsWrong)
{
    EXPECT_NE(refusal({{"rotate", {"x:15"}}}).find("handle: required"), std::string::npos);
    EXPECT_NE(refusal({{"handle", {"all"}}, {"rotat", {"x:15"}}}).find("did you mean 'rotate'?"), std::string::npos);
    EXPECT_NE(refusal({{"handle", {"all"}}, {"rotate", {"x:1", "y:2"}}}).find("rotate: given 2 times"),
              std::string::npos);
    EXPECT_NE(refusal({{"handle", {"all"}}, {"frames", {"0"}}}).find("frames '0'"), std::string::npos);
    EXPECT_NE(refusal({{"handle", {"all"}}, {"frames", {"10001"}}}).find("between 1 and 10000"), std::string::npos);
    EXPECT_NE(refusal({{"handle", {"all"}}, {"pivot", {"middle"}}}).find("pivot 'middle'"), std::string::npos);
    // field takes no transform.
    EXPECT_NE(refusal({{"handle", {"all"}}, {"rotate", {"x:1"}}}, "field").find("unknown edit word 'rotate' of field"),
              std::string::npos);
    // A binding reads one word alone.
    EXPECT_EQ(refusal({{"translate", {"1,2,3"}}}, ""), "");
}

TEST(EditTable, RepeatedSelectionsAreTheirUnionAndOverlapIsRefused)
{
    const MeshFile file = read_mesh(bar_path());
    options::EditWords w = options::edit_words_from({{"handle", {"group:left_end", "group:right_end"}}}, "deform",
                                                    options::Naming::Key);
    const options::ResolvedEdit both = options::resolve_edit(w, file, {}, "bar.obj", options::Naming::Key);
    EXPECT_EQ(both.handle.size(), file.groups.vertices(file.mesh, "left_end").size() +
                                      file.groups.vertices(file.mesh, "right_end").size());
    EXPECT_TRUE(std::is_sorted(both.handle.begin(), both.handle.end()));
    w.fixed = {"group:left_end"};
    try
    {
        options::resolve_edit(w, file, {}, "bar.obj", options::Naming::Key);
        ADD_FAILURE() << "an overlap was accepted";
    }
    catch (const InvalidInput& e)
    {
        EXPECT_NE(std::string(e.what()).find("handle and fixed overlap"), std::string::npos) << e.what();
    }
}

// A manifest line of an edit of `input` to `output` with `options` (a JSON object's text).
std::string line(const std::string& input, const std::string& output, const std::string& options)
{
    return R"({"input": ")" + input + R"(", "output": ")" + output + R"(", "options": )" + options + "}\n";
}

batch::Manifest manifest_of(const std::string& text, const fs::path& folder)
{
    std::istringstream in(text);
    return batch::parse_manifest(in, folder);
}

TEST(Batch, LinesThatAreNoEditSayWhy)
{
    const batch::Manifest m = manifest_of(
        "not json\n"
        "[1, 2]\n"
        "{\"input\": \"a.obj\", \"ouput\": \"b.obj\"}\n"
        "{\"input\": \"a.obj\", \"output\": \"b.obj\", \"options\": {\"handle\": \"all\", \"wieghts\": \"cotan\"}}\n"
        "{\"input\": \"a.obj\", \"output\": \"c.obj\", \"options\": {\"handle\": \"all\", \"rotate\": \"q:15\"}}\n"
        "{\"input\": \"a.obj\", \"output\": \"d.obj\", \"options\": {\"handle\": \"all\", \"handle_weight\": 1e300}}\n"
        "\n"
        "{\"input\": \"a.obj\", \"output\": \"e.obj\", \"options\": {\"handle\": \"all\", \"weights\": [\"cotan\"]}}\n",
        "m");
    ASSERT_EQ(m.edits.size(), 7u);
    EXPECT_NE(m.edits[0].error.find("not JSON"), std::string::npos) << m.edits[0].error;
    EXPECT_NE(m.edits[1].error.find("expected an object"), std::string::npos);
    EXPECT_NE(m.edits[2].error.find("did you mean 'output'?"), std::string::npos) << m.edits[2].error;
    EXPECT_NE(m.edits[3].error.find("did you mean 'weights'?"), std::string::npos) << m.edits[3].error;
    EXPECT_NE(m.edits[4].error.find("rotate 'q:15': the axis 'q'"), std::string::npos) << m.edits[4].error;
    EXPECT_NE(m.edits[5].error.find("handle_weight: must be in"), std::string::npos) << m.edits[5].error;
    EXPECT_EQ(m.edits[6].line, 8u);  // blank lines count
    EXPECT_NE(m.edits[6].error.find("weights: expected a string"), std::string::npos) << m.edits[6].error;
    EXPECT_TRUE(batch::group_edits(m).empty());
}

TEST(Batch, RelativePathsResolveAgainstTheManifestsFolder)
{
    const batch::Manifest m = manifest_of(line("in/a.obj", "/abs/b.obj", R"({"handle": "all"})"), "/data/m");
    ASSERT_TRUE(m.edits[0].error.empty()) << m.edits[0].error;
    EXPECT_EQ(m.edits[0].input, fs::path("/data/m/in/a.obj"));
    EXPECT_EQ(m.edits[0].output, fs::path("/abs/b.obj"));
    // So do the files the selections name.
    const batch::Manifest files = manifest_of(
        line("a.obj", "b.obj", R"({"handle": ["ids:h.txt", "group:g"], "fixed": "ids:/abs/f.txt"})") +
            line("a.obj", "c.obj", R"({"sel": "s/e.sel"})"),
        "/data/m");
    ASSERT_TRUE(files.edits[0].error.empty()) << files.edits[0].error;
    EXPECT_EQ(files.edits[0].edit.handle, (std::vector<std::string>{"ids:/data/m/h.txt", "group:g"}));
    EXPECT_EQ(files.edits[0].edit.fixed, (std::vector<std::string>{"ids:/abs/f.txt"}));
    EXPECT_EQ(files.edits[1].edit.sel, "/data/m/s/e.sel");
}

TEST(Batch, EditsShareAGroupExactlyWhenOneFactorisationServesThem)
{
    const batch::Manifest m = manifest_of(
        line("a.obj", "1.obj", R"({"handle": ["group:h", "group:g"], "rotate": "x:15"})") +
            line("a.obj", "2.obj", R"({"handle": ["group:g", "group:h"], "rotate": "y:30", "translate": "1,0,0"})") +
            line("a.obj", "3.obj", R"({"handle": "group:h", "rotate": "x:15"})") +
            line("a.obj", "4.obj", R"({"handle": ["group:h", "group:g"], "weights": "cotan", "pivot": "centroid"})") +
            line("a.obj", "5.obj", R"({"handle": ["group:h", "group:g"], "weights": "uniform"})") +
            line("b.obj", "6.obj", R"({"handle": ["group:h", "group:g"]})") +
            line("a.obj", "7.obj", R"({"handle": ["group:h", "group:g"], "preset": "report", "weights": "cotan"})") +
            line("a.obj", "8.obj", R"({"handle": ["group:h", "group:g"], "fixed": "group:f"})") +
            line("a.obj", "9.obj", R"({"handle": ["group:h", "group:g"], "frames": 3})") +
            line("a.obj", "10.obj", R"({"sel": "one.sel"})") + line("a.obj", "11.obj", R"({"sel": "two.sel"})") +
            line("a.obj", "12.obj", R"({"sel": "one.sel", "rotate": "x:5"})"),
        "");
    for (const auto& r : m.edits)
        ASSERT_TRUE(r.error.empty()) << r.line << ": " << r.error;
    // Poses, pivots, frames and the selections' order or spelled defaults share a factorisation;
    // another selection, option, mesh or constraint set does not.
    const std::vector<std::vector<std::size_t>> expected = {{0, 1, 3, 8}, {2}, {4}, {5}, {6}, {7}, {9, 11}, {10}};
    EXPECT_EQ(batch::group_edits(m), expected);
}

TEST(Batch, ShardsPartitionTheGroups)
{
    std::string text;
    for (int k = 0; k < 23; ++k)
        text += line("m" + std::to_string(k % 7) + ".obj", "o" + std::to_string(k) + ".obj", R"({"handle": "all"})");
    const batch::Manifest m = manifest_of(text, "");
    const std::size_t groups = batch::group_edits(m).size();
    ASSERT_EQ(groups, 7u);
    for (int n = 1; n <= 4; ++n)
    {
        std::vector<int> owners(groups, 0);
        for (int i = 0; i < n; ++i)
            for (std::size_t g = 0; g < groups; ++g)
                owners[g] += batch::in_shard(g, {i, n}) ? 1 : 0;
        EXPECT_EQ(std::count(owners.begin(), owners.end(), 1), static_cast<long>(groups)) << n << " shards";
    }
    EXPECT_EQ(batch::parse_shard("--shard", "2/5").index, 2);
    for (const char* bad : {"5/5", "-1/2", "1", "1/0", "a/b", "1/2/3"})
        EXPECT_THROW(batch::parse_shard("--shard", bad), InvalidInput) << bad;
}

TEST(Batch, OutputsAreTheOnesAFreshSessionWrites)
{
    TempDir dir;
    const MeshFile file = read_mesh(bar_path());
    fs::copy_file(bar_path(), dir / "bar.obj");
    const std::string common = R"("handle": "group:right_end", "fixed": "group:left_end")";
    const std::string text = line("bar.obj", "a.obj", "{" + common + R"(, "rotate": "z:40", "pivot": "centroid"})") +
                             line("bar.obj", "b.obj", "{" + common + R"(, "translate": "0,2,0"})") +
                             line("bar.obj", "c.obj", "{" + common + "}");
    write_text(dir / "m.jsonl", text);
    const batch::Manifest m = batch::read_manifest(dir / "m.jsonl");
    const auto results = batch::run_manifest(m);
    ASSERT_EQ(results.size(), 3u);
    for (const auto& r : results)
    {
        EXPECT_EQ(r.status, batch::Status::Ok) << r.error;
        EXPECT_EQ(r.group_size, 3u);
    }
    // The edits are the poses of one session, bit for bit, and agree with sessions of their own
    // to rounding (a session's later solves use the factor's simplicial copy).
    const VertexIndices handle = file.groups.vertices(file.mesh, "right_end");
    const VertexIndices fixed = file.groups.vertices(file.mesh, "left_end");
    const Positions P = positions(file.mesh);
    const double diagonal = (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
    Vec3 centroid = Vec3::Zero();
    for (int i : handle)
        centroid += P.row(i).transpose();
    centroid /= static_cast<double>(handle.size());
    const HandleTransform poses[] = {HandleTransform::rotation_about(Vec3::UnitZ(), 40, centroid),
                                     HandleTransform::rotation_about(Vec3::UnitX(), 0, Vec3::Zero(), Vec3(0, 2, 0)),
                                     HandleTransform::rotation_about(Vec3::UnitX(), 0, Vec3::Zero())};
    Deformer session(file.mesh, {});
    session.set_constraints(handle, fixed);
    for (int k = 0; k < 3; ++k)
    {
        const Positions written = positions(read_mesh(results[static_cast<std::size_t>(k)].output).mesh);
        EXPECT_EQ(written, session.deform(poses[k])) << "edit " << k;
        Deformer fresh(file.mesh, {});
        fresh.set_constraints(handle, fixed);
        EXPECT_LE((written - fresh.deform(poses[k])).cwiseAbs().maxCoeff(), kRounding * diagonal) << "edit " << k;
    }
    // The identity pose gives the rest mesh; the translation moves the handle by it.
    const Positions identity = positions(read_mesh(dir / "c.obj").mesh);
    EXPECT_LE((identity - P).cwiseAbs().maxCoeff(), kSolve * diagonal);
}

TEST(Batch, ARerunSkipsWhatIsNewerThanItsInputAndRedoesTheRest)
{
    TempDir dir;
    fs::copy_file(bar_path(), dir / "bar.obj");
    fs::copy_file(bar_path(), dir / "bar2.obj");
    write_text(dir / "m.jsonl", line("bar.obj", "a.obj", R"({"handle": "group:right_end", "rotate": "y:10"})") +
                                    line("bar2.obj", "b.obj", R"({"handle": "group:right_end", "frames": 3})"));
    const batch::Manifest m = batch::read_manifest(dir / "m.jsonl");
    for (const auto& r : batch::run_manifest(m))
        ASSERT_EQ(r.status, batch::Status::Ok) << r.error;
    const auto again = batch::run_manifest(m);
    EXPECT_EQ(again[0].status, batch::Status::Skipped);
    EXPECT_EQ(again[1].status, batch::Status::Skipped);
    EXPECT_EQ(again[1].frames.size(), 3u);
    // A changed input, or a missing frame, runs its edit again.
    fs::last_write_time(dir / "bar.obj", fs::last_write_time(dir / "a.obj") + std::chrono::seconds(1));
    fs::remove(dir / "b_001.obj");
    const auto third = batch::run_manifest(m);
    EXPECT_EQ(third[0].status, batch::Status::Ok);
    EXPECT_EQ(third[1].status, batch::Status::Ok);
    EXPECT_TRUE(fs::exists(dir / "b_001.obj"));
}

TEST(Batch, AFailingEditIsReportedAndTheOthersGoOn)
{
    TempDir dir;
    fs::copy_file(bar_path(), dir / "bar.obj");
    const std::string h = R"({"handle": "group:right_end"})";
    write_text(dir / "m.jsonl",
               line("bar.obj", "missing/a.obj", h) + line("bar.obj", "b.obj", h) + line("bar.obj", "bar.obj", h) +
                   line("bar.obj", "c.txt", h) + line("bar.obj", "b.obj", R"({"handle": "all", "rotate": "x:1"})") +
                   line("nowhere.obj", "d.obj", h) + line("bar.obj", "e.obj", R"({"handle": "group:nope"})"));
    const auto results = batch::run_manifest(batch::read_manifest(dir / "m.jsonl"));
    ASSERT_EQ(results.size(), 7u);
    const auto error = [&](std::size_t k) {
        EXPECT_EQ(results[k].status, batch::Status::Error) << k;
        return results[k].error;
    };
    EXPECT_NE(error(0).find("does not exist"), std::string::npos) << error(0);
    EXPECT_EQ(results[1].status, batch::Status::Ok) << results[1].error;
    EXPECT_NE(error(2).find("never overwrites"), std::string::npos) << error(2);
    EXPECT_NE(error(3).find("unknown mesh extension"), std::string::npos) << error(3);
    EXPECT_NE(error(4).find("is also the output of line 2"), std::string::npos) << error(4);
    EXPECT_NE(error(5).find("nowhere.obj"), std::string::npos) << error(5);
    EXPECT_NE(error(6).find("handle: "), std::string::npos) << error(6);
    EXPECT_EQ(read_mesh(dir / "bar.obj").mesh.n_vertices(), read_mesh(bar_path()).mesh.n_vertices());
    EXPECT_FALSE(fs::exists(dir / "d.obj"));
}

class BatchDriver : public test::DriverTest
{
};

TEST_F(BatchDriver, ShardsTogetherWriteWhatOneRunWrites)
{
    std::string text;
    for (int k = 0; k < 6; ++k)
        text += line("creature.obj", "out_" + std::to_string(k) + ".obj",
                     R"({"handle": "group:head", "fixed": "group:body", "rotate": "x:)" + std::to_string(5 * k) +
                         R"(", "weights": ")" + (k % 3 == 0 ? "uniform" : k % 3 == 1 ? "cotan" : "mean-value") +
                         "\"}");
    text += line("creature.obj", "bad.obj", R"({"handle": "group:head", "rotate": "q:1"})");
    test::write_text(dir_ / "m.jsonl", text);
    std::set<std::size_t> lines;
    for (int i = 0; i < 2; ++i)
    {
        const test::Outcome o =
            run("batch m.jsonl --quiet --shard " + std::to_string(i) + "/2 --report r" + std::to_string(i) + ".json");
        EXPECT_EQ(o.exit_code, i == 0 ? 1 : 0) << o.err;  // the refused line is shard 0's
        const auto report = nlohmann::json::parse(test::read_text(dir_ / ("r" + std::to_string(i) + ".json")));
        for (const auto& e : report["edits"])
            EXPECT_TRUE(lines.insert(e["line"].get<std::size_t>()).second) << "line " << e["line"] << " twice";
    }
    EXPECT_EQ(lines.size(), 7u);
    // The same edit from `deform` writes the same bytes.
    ASSERT_EQ(run("deform creature.obj -o single.obj --handle group:head --fixed group:body --rotate x:10 "
                  "--weights mean-value --quiet")
                  .exit_code,
              0);
    EXPECT_EQ(test::read_text(dir_ / "single.obj"), test::read_text(dir_ / "out_2.obj"));
    const test::Outcome again = run("batch m.jsonl --report r.json");
    EXPECT_EQ(again.exit_code, 1);
    EXPECT_NE(again.err.find("6 skipped, 1 failed"), std::string::npos) << again.err;
    EXPECT_NE(again.err.find("m.jsonl:7: rotate 'q:1'"), std::string::npos) << again.err;
}

TEST_F(BatchDriver, AManifestThatCannotBeReadIsOneLine)
{
    const test::Outcome o = run("batch none.jsonl");
    EXPECT_EQ(o.exit_code, 1);
    EXPECT_EQ(o.stderr_lines(), 1) << o.err;
    EXPECT_NE(o.err.find("none.jsonl: cannot read the manifest"), std::string::npos) << o.err;
    EXPECT_EQ(run("batch none.jsonl --shard 2/2").exit_code, 1);
    const test::Outcome report = run("batch none.jsonl --report missing/r.json");
    EXPECT_EQ(report.exit_code, 1);
    EXPECT_NE(report.err.find("--report 'missing/r.json': the directory"), std::string::npos) << report.err;
}

}  // namespace
}  // namespace lapdeform
