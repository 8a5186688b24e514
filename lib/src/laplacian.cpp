#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace lapdeform {

bool is_degenerate_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, double tolerance)
{
    const double longest = std::max({(p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(),
                                     (p0 - p2).squaredNorm()});
    const double twice_area = (p1 - p0).cross(p2 - p0).norm();
    // `!(a > b)` rather than `a <= b`, so that NaN coordinates count as degenerate.
    return !(twice_area > tolerance * longest);
}

std::array<double, 3> corner_cotangents(const Vec3& p0, const Vec3& p1, const Vec3& p2)
{
    const auto cot = [](const Vec3& u, const Vec3& v) { return u.dot(v) / u.cross(v).norm(); };
    return {cot(p1 - p0, p2 - p0), cot(p2 - p1, p0 - p1), cot(p0 - p2, p1 - p2)};
}

double half_angle_tangent(const Vec3& center, const Vec3& a, const Vec3& b)
{
    const Vec3 u = a - center;
    const Vec3 v = b - center;
    // tan(θ/2) = sin θ / (1 + cos θ), multiplied through by ‖u‖‖v‖: stable for all θ < π.
    return u.cross(v).norm() / (u.norm() * v.norm() + u.dot(v));
}

double mean_value_half_weight(const Vec3& p_i, const Vec3& p_j, const Vec3& p_k)
{
    return half_angle_tangent(p_i, p_j, p_k) / (p_j - p_i).norm();
}

double mean_value_weight(const Vec3& p_i, const Vec3& p_j, const Vec3& p_prev, const Vec3& p_next)
{
    return mean_value_half_weight(p_i, p_j, p_prev) + mean_value_half_weight(p_i, p_j, p_next);
}

namespace {

// Directed weights w[h] of every halfedge h = (i → j): the weight of j in the row of i.
struct HalfedgeWeights
{
    std::vector<double> w;
    int degenerate_triangles = 0;
    int negative_weights = 0;
};

HalfedgeWeights halfedge_weights(const Mesh& mesh, const LaplacianOptions& options)
{
    HalfedgeWeights result;
    result.w.assign(mesh.n_halfedges(), 0.0);
    if (options.weighting == Weighting::Uniform)
    {
        for (auto h : mesh.halfedges())
            result.w[h.idx()] = 1.0;
        return result;
    }

    for (auto f : mesh.faces())
    {
        // The three halfedges of f, h[k] pointing from corner k to corner k+1.
        std::array<Mesh::HalfedgeHandle, 3> h;
        std::array<Vec3, 3> p;
        h[0] = mesh.halfedge_handle(f);
        h[1] = mesh.next_halfedge_handle(h[0]);
        h[2] = mesh.next_halfedge_handle(h[1]);
        for (int k = 0; k < 3; ++k)
            p[k] = point(mesh, mesh.from_vertex_handle(h[k]));

        if (is_degenerate_triangle(p[0], p[1], p[2], options.degenerate_tolerance))
        {
            if (options.degenerate == DegenerateTriangles::Error)
                throw InvalidInput("laplacian_matrix: triangle " + std::to_string(f.idx()) +
                                   " is degenerate (vertices " +
                                   std::to_string(mesh.from_vertex_handle(h[0]).idx()) + ", " +
                                   std::to_string(mesh.from_vertex_handle(h[1]).idx()) + ", " +
                                   std::to_string(mesh.from_vertex_handle(h[2]).idx()) + ")");
            ++result.degenerate_triangles;
            continue;
        }

        if (options.weighting == Weighting::Cotangent)
        {
            // Corner k is opposite the edge of h[k+1]; its half-cotangent goes to both directions.
            const auto cot = corner_cotangents(p[0], p[1], p[2]);
            for (int k = 0; k < 3; ++k)
            {
                const auto e = h[(k + 1) % 3];
                result.w[e.idx()] += 0.5 * cot[k];
                result.w[mesh.opposite_halfedge_handle(e).idx()] += 0.5 * cot[k];
            }
        }
        else
        {
            // Mean value: halfedge k (i → j) gets the half-angle share of corner i, and the
            // reversed halfedge j → i gets the share of corner j.
            for (int k = 0; k < 3; ++k)
            {
                const Vec3& pi = p[k];
                const Vec3& pj = p[(k + 1) % 3];
                const Vec3& pk = p[(k + 2) % 3];
                result.w[h[k].idx()] += mean_value_half_weight(pi, pj, pk);
                result.w[mesh.opposite_halfedge_handle(h[k]).idx()] +=
                    mean_value_half_weight(pj, pi, pk);
            }
        }
    }

    if (options.weighting == Weighting::Cotangent)
    {
        for (auto e : mesh.edges())
        {
            const int h0 = e.h0().idx();
            const int h1 = e.h1().idx();
            if (result.w[h0] < 0.0)
            {
                ++result.negative_weights;
                if (options.clamp_negative)
                    result.w[h0] = result.w[h1] = 0.0;
            }
        }
    }
    return result;
}

}  // namespace

LaplacianMatrix laplacian_matrix(const Mesh& mesh, const LaplacianOptions& options)
{
    const auto weights = halfedge_weights(mesh, options);
    const auto& w = weights.w;

    LaplacianMatrix result;
    result.degenerate_triangles = weights.degenerate_triangles;
    result.negative_weights = weights.negative_weights;

    const int n = static_cast<int>(mesh.n_vertices());
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(mesh.n_vertices() + mesh.n_halfedges());
    for (auto v : mesh.vertices())
    {
        double sum = 0.0;
        for (auto h : v.outgoing_halfedges())
            sum += w[h.idx()];
        const bool zero_row = !(sum != 0.0);
        if (zero_row)
            result.zero_rows.push_back(v.idx());
        const double scale = zero_row ? 0.0
                             : options.normalization == Normalization::Row ? 1.0 / sum
                                                                          : 1.0;
        triplets.emplace_back(v.idx(), v.idx(), scale * sum);
        for (auto h : v.outgoing_halfedges())
            triplets.emplace_back(v.idx(), h.to().idx(), -scale * w[h.idx()]);
    }
    result.L.resize(n, n);
    result.L.setFromTriplets(triplets.begin(), triplets.end());
    return result;
}

}  // namespace lapdeform
