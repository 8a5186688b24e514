#include "detail/shortest_paths.h"

#include <lapdeform/errors.h>
#include <lapdeform/laplacian.h>
#include <lapdeform/solver.h>
#include <lapdeform/strength_field.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

namespace lapdeform {

double falloff(const Falloff& falloff, double t)
{
    t = std::clamp(t, 0.0, 1.0);
    switch (falloff.kind)
    {
        case FalloffKind::Linear:
            return 1.0 - t;
        case FalloffKind::Sigmoid:
            // The report's `transRatio = sigmoid(d/d_max*56 - 12)` is the share of the identity;
            // the strength is its complement. 1/(1 + e^x) is 1 − σ(x) without cancellation.
            return 1.0 / (1.0 + std::exp(falloff.sigmoid_slope * t - falloff.sigmoid_offset));
        case FalloffKind::Smoothstep:
            return 1.0 - t * t * (3.0 - 2.0 * t);
        case FalloffKind::None:
            return 1.0;
    }
    return 1.0;
}

namespace {

void check_seeds(const Mesh& mesh, const VertexIndices& seeds)
{
    for (int s : seeds)
        if (s < 0 || s >= static_cast<int>(mesh.n_vertices()))
            throw InvalidInput("seed vertex " + std::to_string(s) +
                               " out of range (" + std::to_string(mesh.n_vertices()) + " vertices)");
}

}  // namespace

std::vector<double> bfs_hops(const Mesh& mesh, const VertexIndices& seeds, double max_hops)
{
    check_seeds(mesh, seeds);
    std::vector<double> d(mesh.n_vertices(), std::numeric_limits<double>::infinity());
    std::deque<int> queue;
    for (int s : seeds)
        if (d[s] != 0.0)
        {
            d[s] = 0.0;
            queue.push_back(s);
        }
    while (!queue.empty())
    {
        const int i = queue.front();
        queue.pop_front();
        if (d[i] + 1.0 > max_hops)
            continue;
        for (auto j : mesh.vv_range(Mesh::VertexHandle(i)))
            if (d[j.idx()] == std::numeric_limits<double>::infinity())
            {
                d[j.idx()] = d[i] + 1.0;
                queue.push_back(j.idx());
            }
    }
    return d;
}

std::vector<double> dijkstra_distances(const Mesh& mesh, const VertexIndices& seeds,
                                       double max_distance)
{
    check_seeds(mesh, seeds);
    return detail::shortest_paths(mesh, seeds, max_distance).distance;
}

std::vector<double> harmonic_field(const Mesh& mesh, const VertexIndices& ones,
                                   const VertexIndices& zeros)
{
    if (ones.empty())
        throw InvalidInput("no vertex has the value 1");
    check_seeds(mesh, ones);
    check_seeds(mesh, zeros);
    const int n = static_cast<int>(mesh.n_vertices());
    // Dirichlet values: 1, 0, or free (NaN); parts of the mesh the ones cannot reach stay 0.
    std::vector<double> h(n, std::numeric_limits<double>::quiet_NaN());
    const std::vector<double> reach = bfs_hops(mesh, ones);
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(reach[i]))
            h[i] = 0.0;
    for (int i : zeros)
        h[i] = 0.0;
    for (int i : ones)
    {
        if (h[i] == 0.0 && std::isfinite(reach[i]))
            throw InvalidInput("vertex " + std::to_string(i) +
                               " is in both the ones and the zeros");
        h[i] = 1.0;
    }

    std::vector<int> unknown(n, -1);
    int m = 0;
    for (int i = 0; i < n; ++i)
        if (std::isnan(h[i]))
            unknown[i] = m++;
    if (m == 0)
        return h;

    // L_FF h_F = −L_FC h_C with the clamped cotangent operator: non-negative weights keep
    // 0 ≤ h ≤ 1; the raw (symmetric) weights keep L_FF symmetric positive definite.
    LaplacianOptions lo;
    lo.weighting = Weighting::Cotangent;
    lo.normalization = Normalization::None;
    lo.clamp_negative = true;
    const Eigen::SparseMatrix<double> L = laplacian_matrix(mesh, lo).L;
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
    for (int j = 0; j < L.outerSize(); ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it)
        {
            const int r = unknown[it.row()];
            if (r < 0)
                continue;
            const int c = unknown[it.col()];
            if (c >= 0)
                triplets.emplace_back(r, c, it.value());
            else
                rhs(r) -= it.value() * h[it.col()];
        }
    Eigen::SparseMatrix<double> A(m, m);
    A.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::VectorXd x = solve_once(A, rhs, SolverKind::Cholesky);
    for (int i = 0; i < n; ++i)
        if (unknown[i] >= 0)
            h[i] = std::clamp(x(unknown[i]), 0.0, 1.0);  // roundoff only: the maximum principle
    return h;
}

namespace {

// 1 − h, with the fixed set as the zero boundary, or else the far end of the geodesic field;
// +∞ where the handle cannot reach, as the other distances have it.
std::vector<double> harmonic_distance(const Mesh& mesh, const VertexIndices& handle,
                                      const VertexIndices& fixed, double far_region)
{
    VertexIndices zeros = fixed;
    const std::vector<double> geodesic = dijkstra_distances(mesh, handle);
    if (zeros.empty())
    {
        double d_max = 0.0;
        for (double d : geodesic)
            if (std::isfinite(d))
                d_max = std::max(d_max, d);
        for (std::size_t i = 0; i < geodesic.size(); ++i)
            if (std::isfinite(geodesic[i]) && geodesic[i] > 0.0 && geodesic[i] >= far_region * d_max)
                zeros.push_back(static_cast<int>(i));
    }
    std::vector<double> d = harmonic_field(mesh, handle, zeros);
    for (std::size_t i = 0; i < d.size(); ++i)
        d[i] = std::isfinite(geodesic[i]) ? 1.0 - d[i] : std::numeric_limits<double>::infinity();
    return d;
}

}  // namespace

StrengthField strength_field(const Mesh& mesh, const VertexIndices& handle,
                             const StrengthOptions& options, const VertexIndices& fixed)
{
    if (handle.empty())
        throw InvalidInput("the handle is empty");
    if (options.falloff.kind == FalloffKind::Sigmoid && !(options.falloff.sigmoid_slope > 0.0))
        throw InvalidInput("the sigmoid's slope must be positive (it would "
                           "strengthen away from the handle)");
    StrengthField field;
    switch (options.distance)
    {
        case DistanceKind::Hops:
            field.distance = bfs_hops(mesh, handle);
            break;
        case DistanceKind::Geodesic:
            field.distance = dijkstra_distances(mesh, handle);
            break;
        case DistanceKind::Harmonic:
            field.distance = harmonic_distance(mesh, handle, fixed, options.far_region);
            break;
    }
    for (double d : field.distance)
    {
        if (std::isfinite(d))
            field.max_distance = std::max(field.max_distance, d);
        else
            ++field.unreachable;
    }
    // With a fixed set, t = d_H / (d_H + d_F) runs from 0 on the handle to 1 on the fixed set, so
    // the fixed vertices get no share of the handle's transform; the harmonic field has that
    // built in.
    std::vector<double> to_fixed;
    if (!fixed.empty() && options.distance != DistanceKind::Harmonic)
        to_fixed = options.distance == DistanceKind::Hops ? bfs_hops(mesh, fixed)
                                                          : dijkstra_distances(mesh, fixed);
    field.strength.resize(field.distance.size());
    for (std::size_t i = 0; i < field.distance.size(); ++i)
    {
        const double d = field.distance[i];
        double t = field.max_distance > 0.0 ? d / field.max_distance : 0.0;
        if (!to_fixed.empty())
            t = std::isfinite(to_fixed[i]) ? d / (d + to_fixed[i]) : 0.0;
        field.strength[i] = std::isfinite(d) ? falloff(options.falloff, t) : 0.0;
    }
    return field;
}

}  // namespace lapdeform
