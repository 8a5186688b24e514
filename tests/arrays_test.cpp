// The library on V/F arrays: the mesh they build keeps their order, and bad arrays are refused
// naming the row.

#include "test_meshes.h"

#include <lapdeform/arrays.h>
#include <lapdeform/errors.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lapdeform {
namespace {

TEST(Arrays, MeshFromArraysKeepsTheRowsOrder)
{
    const Mesh ico = make_icosphere(1);
    const Positions V = positions(ico);
    const Faces F = faces_of(ico);
    ASSERT_EQ(F.rows(), static_cast<Eigen::Index>(ico.n_faces()));
    const Mesh rebuilt = mesh_from_arrays(V, F);
    EXPECT_EQ(positions(rebuilt), V);
    EXPECT_EQ(faces_of(rebuilt), F);
}

TEST(Arrays, DeformOnArraysIsTheMeshesDeformation)
{
    const Shape bar = make_bar(10.0, 1.0, 20, 3);
    const auto tip = test::vertices_where(bar.mesh, [](const Vec3& p) { return p.x() > 9.0; });
    const auto base = test::vertices_where(bar.mesh, [](const Vec3& p) { return p.x() < 1.0; });
    const auto t = HandleTransform::rotation_about({0, 0, 1}, 45, {10, 0, 0});
    EXPECT_EQ(deform(positions(bar.mesh), faces_of(bar.mesh), tip, base, t), deform(bar.mesh, tip, base, t));
}

TEST(Arrays, BadArraysAreRefusedNamingTheRow)
{
    const Mesh ico = make_icosphere(0);
    Positions V = positions(ico);
    Faces F = faces_of(ico);
    const auto refused = [](const Positions& v, const Faces& f) {
        try
        {
            mesh_from_arrays(v, f);
        }
        catch (const InvalidInput& e)
        {
            return std::string(e.what());
        }
        return std::string();
    };
    Faces out_of_range = F;
    out_of_range(3, 1) = static_cast<int>(V.rows());
    EXPECT_EQ(refused(V, out_of_range), "row 3 of F has the index 12, outside [0, 12)");
    Faces repeated = F;
    repeated(2, 2) = repeated(2, 0);
    EXPECT_EQ(refused(V, repeated), "row 2 of F repeats a vertex");
    Faces twice(F.rows() + 1, 3);
    twice << F, F.row(0);
    EXPECT_NE(refused(V, twice).find("row 20 of F would make an edge or a vertex non-manifold"), std::string::npos);
    Positions nan = V;
    nan(5, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(refused(nan, F), "row 5 of V has a NaN or infinite coordinate");
}

}  // namespace
}  // namespace lapdeform
