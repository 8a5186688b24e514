#pragma once
// Small procedural meshes with known answers, for the kernel and matrix tests.

#include <lapdeform/shapes.h>
#include <lapdeform/transform.h>
#include <lapdeform/types.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace lapdeform::test {

/// A mesh from positions and triangles (indices into `points`).
inline Mesh make_mesh(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& faces)
{
    Mesh mesh;
    for (const Vec3& p : points)
        mesh.add_vertex(Mesh::Point(p.x(), p.y(), p.z()));
    for (const auto& f : faces)
        mesh.add_face(Mesh::VertexHandle(f[0]), Mesh::VertexHandle(f[1]), Mesh::VertexHandle(f[2]));
    return mesh;
}

/// The right isosceles triangle with the right angle at vertex 0.
inline Mesh right_triangle()
{
    return make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
}

/// The equilateral triangle of side 1.
inline Mesh equilateral_triangle()
{
    return make_mesh({{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2.0, 0}}, {{0, 1, 2}});
}

/// A regular one-ring: vertex 0 at the origin, `valence` vertices on the unit circle around it.
inline Mesh one_ring(int valence = 6)
{
    std::vector<Vec3> points{{0, 0, 0}};
    std::vector<std::array<int, 3>> faces;
    for (int k = 0; k < valence; ++k)
    {
        const double a = 2.0 * EIGEN_PI * k / valence;
        points.emplace_back(std::cos(a), std::sin(a), 0.0);
        faces.push_back({0, 1 + k, 1 + (k + 1) % valence});
    }
    return make_mesh(points, faces);
}

/// Moves every interior vertex of a planar grid by a seeded random offset in the plane (up to
/// `amount` times the spacing), keeping the grid planar and its triangles positively oriented.
inline void jitter_interior(Mesh& grid, double amount, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> offset(-amount, amount);
    for (auto v : grid.vertices())
        if (!grid.is_boundary(v))
            grid.point(v) += Mesh::Point(offset(rng), offset(rng), 0.0);
}

/// An irregular planar triangulation of the (nx + 1) × (ny + 1) points of the unit grid: each
/// interior point moved by a seeded random offset of up to `amount` < 1/4 along both grid axes
/// (so every cell stays strictly convex and both its diagonals give positively oriented
/// triangles), each cell split along a seeded random diagonal (interior valences 4 to 8), then
/// everything moved by `placement` (a rigid motion: a plane in general position).
inline Mesh irregular_planar_mesh(int nx, int ny, double amount, unsigned seed,
                                  const HandleTransform& placement)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> offset(-amount, amount);
    std::bernoulli_distribution rising(0.5);
    std::vector<Vec3> points;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
        {
            const bool interior = i > 0 && i < nx && j > 0 && j < ny;
            const double dx = interior ? offset(rng) : 0.0;
            const double dy = interior ? offset(rng) : 0.0;
            points.push_back(placement.apply(Vec3(i + dx, j + dy, 0.0)));
        }
    const auto at = [nx](int i, int j) { return j * (nx + 1) + i; };
    std::vector<std::array<int, 3>> faces;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
        {
            const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (rising(rng))
                faces.insert(faces.end(), {{a, b, c}, {a, c, d}});
            else
                faces.insert(faces.end(), {{a, b, d}, {b, c, d}});
        }
    return make_mesh(points, faces);
}

/// Moves every vertex by a seeded random offset of up to `amount` in each coordinate.
inline void jitter(Mesh& mesh, double amount, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> offset(-amount, amount);
    for (auto v : mesh.vertices())
        mesh.point(v) += Mesh::Point(offset(rng), offset(rng), offset(rng));
}

/// `mesh` with every point multiplied by `s`.
inline Mesh scaled(Mesh mesh, double s)
{
    for (auto v : mesh.vertices())
        mesh.point(v) *= s;
    return mesh;
}

/// A rigid motion of a whole mesh as the general solve `Deformer::deform(T, q, f)` takes it:
/// every vertex's image, the handle's and the fixed set's targets, and T_i = the rotation.
struct RigidMotion
{
    Positions expected;
    Positions handle_targets;
    Positions fixed_targets;
    std::vector<Mat3> transforms;
};

/// The diagonal of P's bounding box: the unit of the tests' tolerances on positions.
inline double diagonal(const Positions& P) { return (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm(); }

/// The largest distance between corresponding rows of A and B.
inline double max_distance(const Positions& A, const Positions& B) { return (A - B).rowwise().norm().maxCoeff(); }

/// The vertices of `mesh` whose point satisfies `inside`, ascending.
inline VertexIndices vertices_where(const Mesh& mesh, const std::function<bool(const Vec3&)>& inside)
{
    VertexIndices v;
    for (auto h : mesh.vertices())
        if (inside(point(mesh, h)))
            v.push_back(h.idx());
    return v;
}

inline RigidMotion rigid_motion(const Mesh& mesh, const VertexIndices& handle,
                                const VertexIndices& fixed, const HandleTransform& motion)
{
    RigidMotion r;
    const Positions P = positions(mesh);
    r.expected.resize(P.rows(), 3);
    for (Eigen::Index i = 0; i < P.rows(); ++i)
        r.expected.row(i) = motion.apply(P.row(i).transpose()).transpose();
    r.handle_targets.resize(static_cast<Eigen::Index>(handle.size()), 3);
    for (std::size_t k = 0; k < handle.size(); ++k)
        r.handle_targets.row(static_cast<Eigen::Index>(k)) = r.expected.row(handle[k]);
    r.fixed_targets.resize(static_cast<Eigen::Index>(fixed.size()), 3);
    for (std::size_t k = 0; k < fixed.size(); ++k)
        r.fixed_targets.row(static_cast<Eigen::Index>(k)) = r.expected.row(fixed[k]);
    r.transforms.assign(static_cast<std::size_t>(P.rows()), motion.linear());
    return r;
}

}  // namespace lapdeform::test
