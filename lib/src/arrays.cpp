#include "detail/silence_omerr.h"

#include <lapdeform/arrays.h>
#include <lapdeform/bvh.h>
#include <lapdeform/errors.h>

#include <string>
#include <vector>

namespace lapdeform {

Mesh mesh_from_arrays(const Positions& V, const Faces& F)
{
    Mesh mesh;
    mesh.reserve(static_cast<std::size_t>(V.rows()), 3 * static_cast<std::size_t>(F.rows()),
                 static_cast<std::size_t>(F.rows()));
    std::vector<Mesh::VertexHandle> vertices;
    vertices.reserve(static_cast<std::size_t>(V.rows()));
    for (Eigen::Index i = 0; i < V.rows(); ++i)
    {
        if (!V.row(i).allFinite())
            throw InvalidInput("row " + std::to_string(i) +
                               " of V has a NaN or infinite coordinate");
        vertices.push_back(mesh.add_vertex(Mesh::Point(V(i, 0), V(i, 1), V(i, 2))));
    }
    const Eigen::Index n = V.rows();
    const detail::SilenceOmerr silence;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
    {
        const std::string row = "row " + std::to_string(f) + " of F";
        for (int c = 0; c < 3; ++c)
            if (F(f, c) < 0 || F(f, c) >= n)
                throw InvalidInput(row + " has the index " + std::to_string(F(f, c)) +
                                   ", outside [0, " + std::to_string(n) + ")");
        if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
            throw InvalidInput(row + " repeats a vertex");
        // OpenMesh reports a face it cannot add (a non-manifold edge or vertex, or a flipped
        // neighbour) by returning an invalid handle.
        const auto face = mesh.add_face(vertices[F(f, 0)], vertices[F(f, 1)], vertices[F(f, 2)]);
        if (!face.is_valid())
            throw InvalidInput(row + " would make an edge or a vertex non-manifold (or is "
                                     "oriented against its neighbours)");
    }
    return mesh;
}

Faces faces_of(const Mesh& mesh)
{
    const std::vector<Triangle> triangles = triangles_of(mesh);
    Faces F(static_cast<Eigen::Index>(triangles.size()), 3);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        F.row(static_cast<Eigen::Index>(f)) << triangles[f][0], triangles[f][1], triangles[f][2];
    return F;
}

Positions deform(const Positions& V, const Faces& F, const VertexIndices& handle,
                 const VertexIndices& fixed, const HandleTransform& transform,
                 const DeformationOptions& options)
{
    return deform(mesh_from_arrays(V, F), handle, fixed, transform, options);
}

}  // namespace lapdeform
