#include <lapdeform/errors.h>
#include <lapdeform/strength_field.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <queue>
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

void check_seeds(const Mesh& mesh, const VertexIndices& seeds, const char* function)
{
    for (int s : seeds)
        if (s < 0 || s >= static_cast<int>(mesh.n_vertices()))
            throw InvalidInput(std::string(function) + ": seed vertex " + std::to_string(s) +
                               " out of range (" + std::to_string(mesh.n_vertices()) + " vertices)");
}

}  // namespace

std::vector<double> bfs_hops(const Mesh& mesh, const VertexIndices& seeds, double max_hops)
{
    check_seeds(mesh, seeds, "bfs_hops");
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
    check_seeds(mesh, seeds, "dijkstra_distances");
    std::vector<double> d(mesh.n_vertices(), std::numeric_limits<double>::infinity());
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    for (int s : seeds)
    {
        d[s] = 0.0;
        heap.emplace(0.0, s);
    }
    while (!heap.empty())
    {
        const auto [di, i] = heap.top();
        heap.pop();
        if (di > d[i])
            continue;  // a stale entry: i was settled through a shorter path
        const Vec3 pi = point(mesh, Mesh::VertexHandle(i));
        for (auto j : mesh.vv_range(Mesh::VertexHandle(i)))
        {
            const double dj = di + (point(mesh, j) - pi).norm();
            if (dj < d[j.idx()] && dj <= max_distance)
            {
                d[j.idx()] = dj;
                heap.emplace(dj, j.idx());
            }
        }
    }
    return d;
}

StrengthField strength_field(const Mesh& mesh, const VertexIndices& handle,
                             const StrengthOptions& options)
{
    if (handle.empty())
        throw InvalidInput("strength_field: the handle is empty");
    StrengthField field;
    field.distance = options.distance == DistanceKind::Hops ? bfs_hops(mesh, handle)
                                                            : dijkstra_distances(mesh, handle);
    for (double d : field.distance)
    {
        if (std::isfinite(d))
            field.max_distance = std::max(field.max_distance, d);
        else
            ++field.unreachable;
    }
    field.strength.resize(field.distance.size());
    for (std::size_t i = 0; i < field.distance.size(); ++i)
    {
        const double d = field.distance[i];
        const double t = field.max_distance > 0.0 ? d / field.max_distance : 0.0;
        field.strength[i] = std::isfinite(d) ? falloff(options.falloff, t) : 0.0;
    }
    return field;
}

}  // namespace lapdeform
