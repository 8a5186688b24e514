// GCC 12 warns (-Wmaybe-uninitialized, from inlined libstdc++ code, so a push/pop pragma around
// the instantiation cannot catch it) that PropertyT<Vec3d>::push_back() copies the uninitialized
// VectorT it default-constructs. That is OpenMesh's behaviour, harmless, and would be reported in
// every file that creates a Mesh; so this file holds the one instantiation, and types.h declares
// it `extern template` for all the others.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <lapdeform/types.h>

#include <cassert>

template class OpenMesh::PropertyT<OpenMesh::Vec3d>;

namespace lapdeform {

Positions positions(const Mesh& mesh)
{
    const auto n = static_cast<int>(mesh.n_vertices());
    Positions x(n, 3);
    // By index rather than mesh.vertices(): that range skips deleted vertices, but row k must
    // stay vertex k.
    for (int k = 0; k < n; ++k)
    {
        const auto& p = mesh.point(Mesh::VertexHandle(k));
        x.row(k) << p[0], p[1], p[2];
    }
    return x;
}

void set_positions(Mesh& mesh, const Positions& x)
{
    assert(x.rows() == static_cast<Eigen::Index>(mesh.n_vertices()));
    const auto n = static_cast<int>(x.rows());
    for (int k = 0; k < n; ++k)
        mesh.set_point(Mesh::VertexHandle(k), Mesh::Point(x(k, 0), x(k, 1), x(k, 2)));
}

double mean_edge_length(const Mesh& mesh, const Positions& x)
{
    assert(x.rows() == static_cast<Eigen::Index>(mesh.n_vertices()));
    double sum = 0.0;
    for (const auto e : mesh.edges())
    {
        const auto h = mesh.halfedge_handle(e, 0);
        sum += (x.row(mesh.to_vertex_handle(h).idx()) - x.row(mesh.from_vertex_handle(h).idx())).norm();
    }
    return mesh.n_edges() == 0 ? 0.0 : sum / static_cast<double>(mesh.n_edges());
}

double mean_edge_length(const Mesh& mesh) { return mean_edge_length(mesh, positions(mesh)); }

} // namespace lapdeform
