// `lapdeform check` end to end: what it prints, its JSON, and its exit status on hostile input.

#include "driver_helpers.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>

namespace lapdeform {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::write_text;

constexpr int kUnreadable = 1;     // every command's status for a file it cannot read
constexpr int kNotDeformable = 4;  // check's status for a mesh deform refuses

class Check : public test::DriverTest
{
  protected:
    nlohmann::json json(const std::string& args, int expected_exit = 0) const
    {
        const Outcome r = run(args + " --json");
        EXPECT_EQ(r.exit_code, expected_exit) << r.err;
        return nlohmann::json::parse(r.out);
    }

    // The file cannot be read: one line on stderr naming the file, nothing on stdout, status 1.
    void expect_unreadable(const std::string& file, const std::string& content,
                           const std::string& options = "")
    {
        SCOPED_TRACE(file);
        if (!content.empty())
            write_text(dir_ / file, content);
        const auto start = std::chrono::steady_clock::now();
        const Outcome r = run("check " + file + options);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        EXPECT_EQ(r.exit_code, kUnreadable) << r.err;
        EXPECT_EQ(r.stderr_lines(), 1) << r.err;
        EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
        EXPECT_EQ(r.out, "");
        EXPECT_LT(seconds, 5.0) << "a hostile header must not make the reader allocate or loop";
        ++bad_inputs_;
    }

    int bad_inputs_ = 0;
};

TEST_F(Check, CleanMeshIsDeformableWithNoFinding)
{
    const Outcome r = run("check creature.obj");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("5762 vertices"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("result   deformable"), std::string::npos) << r.out;
    const auto j = json("check creature.obj");
    EXPECT_EQ(j["vertices"], 5762);
    EXPECT_EQ(j["components"], 1);
    EXPECT_EQ(j["boundary_loops"], 0);
    EXPECT_TRUE(j["deformable"].get<bool>());
    EXPECT_TRUE(j["findings"].empty()) << j["findings"].dump();
}

TEST_F(Check, ListsGroupsAndBoundingBox)
{
    const Outcome r = run("check creature.obj");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\nbounds   ["), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\ngroup    head: "), std::string::npos) << r.out;
    const auto j = json("check creature.obj");
    ASSERT_EQ(j["groups"].size(), 8u) << j["groups"].dump();
    std::size_t faces = 0;
    for (const auto& g : j["groups"])
    {
        EXPECT_GT(g["vertices"].get<int>(), 2) << g.dump();
        faces += g["faces"].get<std::size_t>();
    }
    EXPECT_EQ(faces, j["faces"].get<std::size_t>()) << "every face of the creature is in a group";
    const auto& box = j["bounding_box"];
    for (int axis = 0; axis < 3; ++axis)
        EXPECT_LT(box["min"][axis].get<double>(), box["max"][axis].get<double>());
}

TEST_F(Check, CoordinatesBeyondTheSolvesRangeAreRefused)
{
    write_text(dir_ / "huge.obj", "v 0 0 0\nv 1e155 0 0\nv 0 1e155 0\nf 1 2 3\n");
    const Outcome r = run("check huge.obj");
    EXPECT_EQ(r.exit_code, kNotDeformable) << r.err;
    EXPECT_NE(r.out.find("coordinate_range: a coordinate reaches 1e+155"), std::string::npos) << r.out;
    const Outcome d = run("deform huge.obj -o out.obj --handle all --translate 1,0,0");
    EXPECT_EQ(d.exit_code, 1);
    EXPECT_EQ(d.stderr_lines(), 1) << d.err;
    EXPECT_NE(d.err.find("huge.obj"), std::string::npos) << d.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.obj"));
}

TEST_F(Check, FindingsHaveCountsSeveritiesAndNamedExamples)
{
    // A bowtie (two triangles sharing vertex 1 only) and an isolated vertex 6.
    write_text(dir_ / "bowtie.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nv 9 9 9\n"
                                    "f 1 2 3\nf 1 4 5\n");
    const auto j = json("check bowtie.obj");
    EXPECT_TRUE(j["deformable"].get<bool>());
    std::map<std::string, nlohmann::json> by_kind;
    for (const auto& f : j["findings"])
        by_kind[f["kind"]] = f;
    ASSERT_TRUE(by_kind.count("isolated_vertices")) << j.dump();
    EXPECT_EQ(by_kind["isolated_vertices"]["count"], 1);
    EXPECT_EQ(by_kind["isolated_vertices"]["severity"], "warning");
    EXPECT_EQ(by_kind["isolated_vertices"]["examples"][0]["vertex"], 5);
    ASSERT_TRUE(by_kind.count("non_manifold_vertices")) << j.dump();
    EXPECT_EQ(by_kind["non_manifold_vertices"]["examples"][0]["vertex"], 0);
    EXPECT_EQ(by_kind["non_manifold_vertices"]["examples"][0]["fans"], 2);
    EXPECT_EQ(by_kind["boundary_loops"]["severity"], "note");

    const Outcome text = run("check bowtie.obj");
    EXPECT_EQ(text.exit_code, 0);
    EXPECT_NE(text.out.find("warning  isolated_vertices: 1 vertex is referenced by no face"),
              std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("vertex 0 (fans 2)"), std::string::npos) << text.out;
}

TEST_F(Check, StrictAndDegenerateErrorTurnFindingsIntoExitFour)
{
    write_text(dir_ / "needle.obj", "v 0 0 0\nv 2 0 0\nv 1 1e-13 0\nv 1 1 0\nf 1 2 3\nf 1 2 4\nf 2 1 4\n");
    const Outcome skip = run("check needle.obj");
    EXPECT_EQ(skip.exit_code, 0) << skip.err;
    EXPECT_NE(skip.out.find("degenerate_triangles"), std::string::npos) << skip.out;
    const auto error = json("check needle.obj --degenerate error", kNotDeformable);
    EXPECT_FALSE(error["deformable"].get<bool>());
    EXPECT_EQ(error["findings"][0]["kind"], "degenerate_triangles");
    EXPECT_EQ(error["findings"][0]["severity"], "error");
    EXPECT_EQ(run("check needle.obj --strict").exit_code, kNotDeformable);
    EXPECT_EQ(run("check creature.obj --strict").exit_code, 0);
}

TEST_F(Check, HostileFilesAreRefusedWithOneLine)
{
    expect_unreadable("missing.obj", "");
    fs::create_directory(dir_ / "folder.obj");
    expect_unreadable("folder.obj", "");
    expect_unreadable("empty.obj", " ");
    expect_unreadable("garbage.obj", "this is not a mesh\n");
    static const char elf[] = "\x7f" "ELF\x02\x01\x01\0\0\0\xff\xfe";
    expect_unreadable("binary.obj", std::string(elf, sizeof elf - 1) + "f 1 2 3\n");
    expect_unreadable("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
    expect_unreadable("inf.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n");
    expect_unreadable("overflow.obj", "v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n");
    expect_unreadable("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    expect_unreadable("huge_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n");
    expect_unreadable("zero_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    expect_unreadable("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
    expect_unreadable("repeats.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 2\n");
    expect_unreadable("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    expect_unreadable("short.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n");
    expect_unreadable("absurd.off", "OFF\n1000000000000 1000000000000 0\n0 0 0\n");
    expect_unreadable("negative.off", "OFF\n-3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    expect_unreadable("absurd.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
                                    "property float x\nproperty float y\nproperty float z\n"
                                    "element face 1\nproperty list uchar int vertex_indices\n"
                                    "end_header\n\x01\x02");
    expect_unreadable("list.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                  "property float y\nproperty float z\nelement face 1\n"
                                  "property list uchar int vertex_indices\nend_header\n"
                                  "0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n");
    expect_unreadable("noheader.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
    expect_unreadable("mesh.xyz", "v 0 0 0\n");
    expect_unreadable("flipped.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nf 1 2 3\nf 1 2 4\n",
                      " --non-manifold refuse");
    RecordProperty("bad_inputs", bad_inputs_);
    EXPECT_EQ(bad_inputs_, 22);
}

TEST_F(Check, BadOptionsAreUsageErrors)
{
    EXPECT_EQ(run("check").exit_code, 2);
    EXPECT_EQ(run("check creature.obj --non-manifold maybe").exit_code, 2);
    const Outcome r = run("check creature.obj --degenerate maybe");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("--degenerate"), std::string::npos) << r.err;
    EXPECT_EQ(run("check --help").exit_code, 0);
}

TEST_F(Check, SharedMeshesMatchTheirKnownDefects)
{
    const auto bunny = shared_mesh("stanford-bunny.obj");
    const auto spider = shared_mesh("spider.obj");
    if (!bunny || !spider)
        GTEST_SKIP() << shared_meshes_hint;
    const auto b = json("check '" + bunny->string() + "'");
    const auto s = json("check '" + spider->string() + "'");
    std::size_t isolated = 0;
    for (const auto& f : b["findings"])
        if (f["kind"] == "isolated_vertices")
            isolated = f["count"];
    EXPECT_EQ(isolated, 1113u);
    EXPECT_EQ(s["file_vertices"], 762);
    EXPECT_EQ(s["vertices"], 780);
    EXPECT_EQ(s["file_components"], 19);
    // The normals and smoothing groups the reader skips, and the non-manifold split.
    ASSERT_EQ(s["notices"].size(), 2u);
    EXPECT_NE(s["notices"][0].get<std::string>().find("747 'vn'"), std::string::npos);
    EXPECT_NE(s["notices"][1].get<std::string>().find("non-manifold"), std::string::npos);
}

}  // namespace
}  // namespace lapdeform
