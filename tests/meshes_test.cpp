// meshes/ ships what the generators make: the committed files must be their output exactly.

#include <lapdeform/mesh_io.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <filesystem>

namespace lapdeform {
namespace {

void expect_same(const Shape& generated, const std::filesystem::path& committed)
{
    ASSERT_TRUE(std::filesystem::exists(committed)) << committed;
    const MeshFile file = read_mesh(committed);
    ASSERT_EQ(file.mesh.n_vertices(), generated.mesh.n_vertices());
    ASSERT_EQ(file.mesh.n_faces(), generated.mesh.n_faces());
    EXPECT_EQ(positions(file.mesh), positions(generated.mesh)) << "regenerate " << committed;
    for (auto f : generated.mesh.faces())
    {
        auto a = generated.mesh.fv_range(f).begin();
        auto b = file.mesh.fv_range(Mesh::FaceHandle(f.idx())).begin();
        for (int k = 0; k < 3; ++k, ++a, ++b)
            ASSERT_EQ(a->idx(), b->idx()) << "face " << f.idx();
    }
    EXPECT_EQ(file.groups.names, generated.groups.names);
    EXPECT_EQ(file.groups.of_face, generated.groups.of_face);
}

TEST(ShippedMeshes, CreatureIsTheGeneratorsOutput)
{
    expect_same(make_creature(), std::filesystem::path(LAPDEFORM_SOURCE_DIR) / "meshes/creature.obj");
}

TEST(ShippedMeshes, BarIsTheGeneratorsOutput)
{
    expect_same(make_bar(), std::filesystem::path(LAPDEFORM_SOURCE_DIR) / "meshes/bar.obj");
}

}  // namespace
}  // namespace lapdeform
