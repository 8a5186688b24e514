#include "test_meshes.h"

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace lapdeform {
namespace {

template <class T>
const T& as(const Selection& s)
{
    const T* p = std::get_if<T>(&s);
    if (!p)
        throw std::logic_error("unexpected selection kind");
    return *p;
}

std::string message_of(const std::function<void()>& f)
{
    try
    {
        f();
    }
    catch (const Error& e)
    {
        return e.what();
    }
    return "";
}

TEST(ParseSelection, EveryKind)
{
    EXPECT_EQ(as<GroupSelection>(parse_selection("group:object11")).name, "object11");
    EXPECT_EQ(as<GroupSelection>(parse_selection("group:a:b")).name, "a:b");
    EXPECT_EQ(as<IdsSelection>(parse_selection("ids:dir/h.txt")).file, "dir/h.txt");
    const auto sphere = as<SphereSelection>(parse_selection("sphere:1,-2.5,3e2,0.5"));
    EXPECT_EQ(sphere.center, Vec3(1, -2.5, 300));
    EXPECT_EQ(sphere.radius, 0.5);
    const auto box = as<BoxSelection>(parse_selection("box:0,0,0,1,2,3"));
    EXPECT_EQ(box.lower, Vec3(0, 0, 0));
    EXPECT_EQ(box.upper, Vec3(1, 2, 3));
    const auto slab = as<SlabSelection>(parse_selection("slab:longest,0.9,1"));
    EXPECT_EQ(slab.axis, SlabAxis::Longest);
    EXPECT_EQ(slab.lower, 0.9);
    EXPECT_EQ(slab.upper, 1.0);
    EXPECT_EQ(as<SlabSelection>(parse_selection("slab:y,0,0")).axis, SlabAxis::Y);
    EXPECT_TRUE(std::holds_alternative<AllSelection>(parse_selection("all")));
}

TEST(ParseSelection, MalformedSpecsNameThemselves)
{
    for (const char* spec : {"head", "grup:x", "group:", "ids:", "sphere:1,2,3", "sphere:1,2,3,-1",
                             "sphere:1,2,x,1", "sphere:1,2,3,nan", "box:0,0,0,1,1", "box:1,0,0,0,1,1",
                             "sphere:1,,3,1", "box:0,0,0,1,1,1,", "slab:", "slab:w,0,1", "slab:x",
                             "slab:x,0", "slab:x,0,1,1", "slab:X,0,1", "slab:x,-0.1,1", "slab:x,0,1.5",
                             "slab:x,0.6,0.4", "slab:x,0,nan", "slab:longest,0,x", "slab:,0,1"})
    {
        const std::string m = message_of([&] { parse_selection(spec); });
        EXPECT_NE(m.find(spec), std::string::npos) << spec << " → " << m;
    }
}

TEST(ParseSelection, SlabErrorsSayWhatIsWrong)
{
    EXPECT_NE(message_of([] { parse_selection("slab:w,0,1"); }).find("not x, y, z or longest"),
              std::string::npos);
    EXPECT_NE(message_of([] { parse_selection("slab:x,0,1.5"); }).find("[0, 1]"), std::string::npos);
    EXPECT_NE(message_of([] { parse_selection("slab:x,0.6,0.4"); }).find("exceeds"), std::string::npos);
    EXPECT_NE(message_of([] { parse_selection("slab:x,0"); }).find("expected 2"), std::string::npos);
}

TEST(ReadVertexIds, CommentsWhitespaceAndRepeats)
{
    std::istringstream in("# head\n3 1\t2\n\n2 # again\n  0\n");
    EXPECT_EQ(read_vertex_ids(in, "h.txt", 4), (VertexIndices{0, 1, 2, 3}));
}

TEST(ReadVertexIds, BadTokensNameFileAndLine)
{
    std::istringstream out_of_range("0 1\n4\n");
    EXPECT_NE(message_of([&] { read_vertex_ids(out_of_range, "h.txt", 4); }).find("h.txt: line 2"),
              std::string::npos);
    std::istringstream negative("-1");
    EXPECT_NE(message_of([&] { read_vertex_ids(negative, "h.txt", 4); }).find("'-1'"), std::string::npos);
    std::istringstream word("1 two");
    EXPECT_NE(message_of([&] { read_vertex_ids(word, "h.txt", 4); }).find("'two'"), std::string::npos);
    std::istringstream huge("99999999999999999999999");
    EXPECT_NE(message_of([&] { read_vertex_ids(huge, "h.txt", 4); }).find("out of range"), std::string::npos);
}

TEST(ReadVertexIds, ByteOrderMarkIsSkipped)
{
    std::istringstream in("\xEF\xBB\xBF" "2 0\n");
    EXPECT_EQ(read_vertex_ids(in, "h.txt", 4), (VertexIndices{0, 2}));
}

TEST(ReadDmatIds, OneColumnWithItsRowCount)
{
    // libigl's writeDMAT of a 3 × 1 matrix: "1 3", then one value a line.
    std::istringstream in("1 3\n4\n0\n2.0\n");
    EXPECT_EQ(read_dmat_ids(in, "h.dmat", 5), (VertexIndices{0, 2, 4}));
    std::istringstream commented("\xEF\xBB\xBF# ids\n1 2\n\n1\n# done\n3\n");
    EXPECT_EQ(read_dmat_ids(commented, "h.dmat", 5), (VertexIndices{1, 3}));
}

TEST(ReadDmatIds, MalformedFilesAreRefusedWithTheirLine)
{
    const struct
    {
        const char* text;
        const char* what;
    } cases[] = {
        {"", "h.dmat: empty .dmat file"},
        {"1\n0\n", "h.dmat: line 1: '1' is not a .dmat header"},
        {"1 2 3\n", "h.dmat: line 1: '1 2 3' is not a .dmat header"},
        {"3 1\n0\n1\n2\n", "h.dmat: line 1: the .dmat header gives 3 columns"},
        {"0 0\n2 1\n", "h.dmat: line 1: binary .dmat files are not read"},
        {"1 2\n0\n", "h.dmat: the header gives 2 rows, the file holds 1"},
        {"1 1\n0\n1\n", "h.dmat: line 3: more values than the header's 1 rows"},
        {"1 2\n0\n1.5\n", "h.dmat: line 3: '1.5' is not a vertex index"},
        {"1 2\n0\n-1\n", "h.dmat: line 3: '-1' is not a vertex index"},
        {"1 1\n5\n", "h.dmat: line 2: vertex index 5 out of range (5 vertices)"},
        {"1 2\n0 1\n", "h.dmat: line 2: one value per line expected"},
    };
    for (const auto& c : cases)
    {
        SCOPED_TRACE(c.text);
        std::istringstream in(c.text);
        EXPECT_NE(message_of([&] { read_dmat_ids(in, "h.dmat", 5); }).find(c.what),
                  std::string::npos)
            << message_of([&] { std::istringstream again(c.text); read_dmat_ids(again, "h.dmat", 5); });
    }
}

TEST(ReadSel, RolesOfTheBenchmarkFormat)
{
    // One value per vertex: 0 fixed, 1 free (in the region), 2 handle (in the region too).
    std::istringstream in("# 6 vertices\n0\n1\n2\n\n2\n1\n0\n");
    const SelRoles roles = read_sel(in, "bar.sel", 6);
    EXPECT_EQ(roles.handle, (VertexIndices{2, 3}));
    EXPECT_EQ(roles.fixed, (VertexIndices{0, 5}));
    EXPECT_EQ(roles.roi, (VertexIndices{1, 2, 3, 4}));
}

TEST(ReadSel, MalformedFilesAreRefusedWithTheirLine)
{
    const struct
    {
        const char* text;
        const char* what;
    } cases[] = {
        {"0\n2\n3\n", "bar.sel: line 3: '3' is not a role (0 fixed, 1 free, 2 handle)"},
        {"0\n2 1\n1\n", "bar.sel: line 2: '2 1' is not a role"},
        {"0\n2\n", "bar.sel: 2 values for the mesh's 3 vertices"},
        {"0\n2\n1\n1\n", "bar.sel: line 4: more values than the mesh's 3 vertices"},
        {"0\n1\n1\n", "bar.sel: no vertex is marked 2 (handle)"},
    };
    for (const auto& c : cases)
    {
        SCOPED_TRACE(c.text);
        std::istringstream in(c.text);
        EXPECT_NE(message_of([&] { read_sel(in, "bar.sel", 3); }).find(c.what), std::string::npos);
    }
}

TEST(SelectVertices, IdsFilesAreReadByTheirExtension)
{
    const Mesh grid = make_grid(2, 2);  // 9 vertices
    const auto dir = std::filesystem::temp_directory_path() /
                     ("lapdeform_ids_by_extension_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "h.DMAT") << "1 3\n4\n7\n8\n";
    std::ofstream(dir / "h.txt") << "1 3\n";
    std::ofstream(dir / "h.sel") << "0\n0\n0\n0\n2\n1\n1\n1\n1\n";
    // The .dmat header is not read as two ids.
    EXPECT_EQ(select_vertices("ids:" + (dir / "h.DMAT").string(), grid), (VertexIndices{4, 7, 8}));
    EXPECT_EQ(select_vertices("ids:" + (dir / "h.txt").string(), grid), (VertexIndices{1, 3}));
    EXPECT_NE(message_of([&] { select_vertices("ids:" + (dir / "h.sel").string(), grid); })
                  .find("a .sel file gives the handle, fixed and region sets together"),
              std::string::npos);
    EXPECT_EQ(read_sel_file(dir / "h.sel", 9).handle, (VertexIndices{4}));
    EXPECT_THROW(read_sel_file(dir / "absent.sel", 9), IoError);
    std::filesystem::remove_all(dir);
}

TEST(SelectVertices, SphereBoxAll)
{
    const Mesh grid = make_grid(4, 4);  // points (i, j, 0), index j·5 + i
    EXPECT_EQ(select_vertices("sphere:0,0,0,1", grid), (VertexIndices{0, 1, 5}));
    EXPECT_EQ(select_vertices("box:3,3,-1,4,4,1", grid), (VertexIndices{18, 19, 23, 24}));
    EXPECT_EQ(select_vertices("all", grid).size(), 25u);
}

TEST(SelectVertices, SlabIsAFractionOfTheBoundingBox)
{
    const Mesh grid = make_grid(4, 2);  // points (i, j, 0), i ≤ 4, j ≤ 2, index j·5 + i
    // Fractions of [0, 4] along x, the longest axis; the boundary is included.
    EXPECT_EQ(select_vertices("slab:longest,0.25,0.5", grid), (VertexIndices{1, 2, 6, 7, 11, 12}));
    EXPECT_EQ(select_vertices("slab:x,0.25,0.5", grid), (VertexIndices{1, 2, 6, 7, 11, 12}));
    EXPECT_EQ(select_vertices("slab:y,0,0", grid), (VertexIndices{0, 1, 2, 3, 4}));
    EXPECT_EQ(select_vertices("slab:y,0.75,1", grid), (VertexIndices{10, 11, 12, 13, 14}));
    // A flat box along z: every vertex lies on both its faces.
    EXPECT_EQ(select_vertices("slab:z,1,1", grid).size(), 15u);
    // A tie between x and y picks x.
    EXPECT_EQ(select_vertices("slab:longest,1,1", make_grid(2, 2)), (VertexIndices{2, 5, 8}));
    EXPECT_THROW(select_vertices("slab:x,0.3,0.4", grid), InvalidInput);  // between x = 1 and x = 2
}

TEST(SlabCoordinate, TheLongestSideOfTheBoundingBox)
{
    EXPECT_EQ(slab_coordinate(SlabAxis::Longest, make_grid(4, 2)), 0);  // x spans 4, y 2
    EXPECT_EQ(slab_coordinate(SlabAxis::Longest, make_grid(2, 4)), 1);
    EXPECT_EQ(slab_coordinate(SlabAxis::Longest, make_grid(2, 2)), 0);  // a tie picks x
    // The bar along x, its coordinates turned (x, y, z) → (y, z, x): now longest along z.
    Mesh bar = make_bar(10.0, 1.0, 4, 2).mesh;
    for (auto v : bar.vertices())
    {
        const auto p = bar.point(v);
        bar.set_point(v, {p[1], p[2], p[0]});
    }
    EXPECT_EQ(slab_coordinate(SlabAxis::Longest, bar), 2);
    // A coordinate axis is itself, whatever the mesh.
    EXPECT_EQ(slab_coordinate(SlabAxis::X, bar), 0);
    EXPECT_EQ(slab_coordinate(SlabAxis::Y, bar), 1);
    EXPECT_EQ(slab_coordinate(SlabAxis::Z, Mesh()), 2);
    EXPECT_EQ(slab_coordinate(SlabAxis::Longest, Mesh()), 0);
}

TEST(SelectVertices, SlabsAreTheBarsEnds)
{
    // Rings every 0.25 along the 10-long x axis: the last tenth holds rings 36…40 (16 vertices
    // each) and the cap's 3 × 3 interior vertices, exactly the benchmarks' handle.
    const int rings = 41, across = 5;
    const Shape bar = make_bar(10.0, 1.0, rings, across);
    const std::size_t per_ring = 4 * (across - 1), cap = (across - 2) * (across - 2);
    const VertexIndices top = select_vertices("slab:longest,0.9,1", bar.mesh);
    const VertexIndices bottom = select_vertices("slab:longest,0,0.1", bar.mesh);
    EXPECT_EQ(top.size(), 5 * per_ring + cap);
    EXPECT_EQ(bottom.size(), 5 * per_ring + cap);
    for (int v : top)
        EXPECT_GE(bar.mesh.point(Mesh::VertexHandle(v))[0], 9.0);
    for (int v : bottom)
        EXPECT_LE(bar.mesh.point(Mesh::VertexHandle(v))[0], 1.0);
    EXPECT_EQ(select_vertices("slab:x,0,1", bar.mesh).size(), bar.mesh.n_vertices());
    // The cross-section's rows lie at y = −0.5, −0.25, 0, 0.25, 0.5: the upper half (y ≥ 0) holds
    // 5 + 2 + 2 of each ring's vertices and 2 rows of 3 of each cap's interior ones.
    EXPECT_EQ(select_vertices("slab:y,0.5,1", bar.mesh).size(), rings * 9u + 2u * 2u * 3u);
}

TEST(SelectVertices, EmptyMatchAndMissingGroupsAreInvalidInput)
{
    const Shape bar = make_bar();
    EXPECT_THROW(select_vertices("sphere:100,0,0,1", bar.mesh, bar.groups), InvalidInput);
    const std::string m = message_of([&] { select_vertices("group:nose", bar.mesh, bar.groups); });
    EXPECT_NE(m.find("nose"), std::string::npos) << m;
    EXPECT_NE(m.find("left_end"), std::string::npos) << "the message lists the groups: " << m;
    EXPECT_THROW(select_vertices("group:x", make_grid(2, 2)), InvalidInput);
}

TEST(SelectVertices, GroupIsTheVerticesOfItsFaces)
{
    const Shape bar = make_bar(10.0, 1.0, 10, 3);
    for (int v : select_vertices("group:left_end", bar.mesh, bar.groups))
        EXPECT_EQ(bar.mesh.point(Mesh::VertexHandle(v))[0], 0.0);
}

TEST(SelectVertices, MissingIdsFileIsIoError)
{
    EXPECT_THROW(select_vertices("ids:/nonexistent/ids.txt", make_grid(2, 2)), IoError);
}

}  // namespace
}  // namespace lapdeform
