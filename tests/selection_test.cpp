#include "test_meshes.h"

#include <lapdeform/errors.h>
#include <lapdeform/selection.h>

#include <gtest/gtest.h>

#include <sstream>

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
    EXPECT_TRUE(std::holds_alternative<AllSelection>(parse_selection("all")));
}

TEST(ParseSelection, MalformedSpecsNameThemselves)
{
    for (const char* spec : {"head", "grup:x", "group:", "ids:", "sphere:1,2,3", "sphere:1,2,3,-1",
                             "sphere:1,2,x,1", "sphere:1,2,3,nan", "box:0,0,0,1,1", "box:1,0,0,0,1,1",
                             "sphere:1,,3,1", "box:0,0,0,1,1,1,"})
    {
        const std::string m = message_of([&] { parse_selection(spec); });
        EXPECT_NE(m.find(spec), std::string::npos) << spec << " → " << m;
    }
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

TEST(SelectVertices, SphereBoxAll)
{
    const Mesh grid = make_grid(4, 4);  // points (i, j, 0), index j·5 + i
    EXPECT_EQ(select_vertices("sphere:0,0,0,1", grid), (VertexIndices{0, 1, 5}));
    EXPECT_EQ(select_vertices("box:3,3,-1,4,4,1", grid), (VertexIndices{18, 19, 23, 24}));
    EXPECT_EQ(select_vertices("all", grid).size(), 25u);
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
