#include <lapdeform/compare.h>

#include "detail/progress_scope.h"

#include <lapdeform/errors.h>
#include <lapdeform/timing.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace lapdeform {

namespace {

void check(const Mesh& mesh, const ComparisonEdit& edit,
           const std::vector<DeformationOptions>& schemes, const ComparisonOptions& o)
{
    if (schemes.empty())
        throw InvalidInput("no scheme to compare");
    const DeformationOptions& first = schemes.front();
    for (const DeformationOptions& s : schemes)
        if (s.handle_weight != first.handle_weight || s.fixed_weight != first.fixed_weight)
            throw InvalidInput("the schemes' soft-constraint weights differ; every scheme "
                               "starts from the same handle and fixed weights");
    if (edit.handle.empty())
        throw InvalidInput("the handle is empty");
    for (int i : edit.handle)
        if (i < 0 || static_cast<std::size_t>(i) >= mesh.n_vertices())
            throw InvalidInput("handle vertex " + std::to_string(i) + " is out of range");
    VertexIndices distinct = edit.handle;
    std::sort(distinct.begin(), distinct.end());
    if (std::unique(distinct.begin(), distinct.end()) - distinct.begin() ==
        static_cast<std::ptrdiff_t>(mesh.n_vertices()))
        throw InvalidInput("the handle covers every vertex, so every scheme returns the "
                           "rigid motion; there is nothing to compare");
    if (!(o.agreement >= 0.0) || !std::isfinite(o.agreement))
        throw InvalidInput("the agreement tolerance must be finite and ≥ 0");
    if (!(o.weight_factor > 1.0) || !std::isfinite(o.weight_factor))
        throw InvalidInput("the weight factor must be finite and > 1");
    if (o.timed_poses < 1)
        throw InvalidInput("at least one pose must be timed");
}

// The graph each scheme deforms on: the one given, or its own built once (the rounds only
// change weights, which the graph does not depend on).
using Graphs = std::vector<std::optional<VolumetricGraph>>;

Graphs own_graphs(const Mesh& mesh, const std::vector<DeformationOptions>& schemes,
                  const ComparisonOptions& o)
{
    Graphs graphs(schemes.size());
    if (o.graph == nullptr)
        for (std::size_t k = 0; k < schemes.size(); ++k)
            if (schemes[k].method == Method::Volumetric)
                graphs[k] = volumetric_graph(mesh, schemes[k].graph, o.progress);
    return graphs;
}

ComparisonRow run_row(const Mesh& mesh, const ComparisonEdit& edit,
                      const DeformationOptions& scheme, const VolumetricGraph* graph,
                      const Positions& targets, const ComparisonOptions& o)
{
    ComparisonRow row;
    row.options = scheme;
    auto start = Clock::now();
    Deformer deformer = graph != nullptr ? Deformer(mesh, *graph, scheme, o.progress)
                                         : Deformer(mesh, scheme, o.progress);
    deformer.set_constraints(edit.handle, edit.fixed, edit.region);
    row.setup_ms = milliseconds_since(start);
    // The timed poses report to no one, so that a progress bar's drawing is not in their time.
    deformer.set_progress(nullptr);
    std::vector<double> times;
    Positions x;
    for (int k = 0; k < o.timed_poses; ++k)
    {
        start = Clock::now();
        x = deformer.deform(edit.transform);
        times.push_back(milliseconds_since(start));
    }
    row.pose_ms = median(times);
    row.metrics = measure_deformation(mesh, x, edit.handle, targets);
    if (o.keep_positions)
        row.positions = std::move(x);
    else
        row.positions.resize(0, 3);
    return row;
}

}  // namespace

ComparisonTable compare(const Mesh& mesh, const ComparisonEdit& edit,
                        const std::vector<DeformationOptions>& schemes, const ComparisonOptions& o)
{
    check(mesh, edit, schemes, o);
    ComparisonTable table;
    table.targets.resize(static_cast<Eigen::Index>(edit.handle.size()), 3);
    for (std::size_t k = 0; k < edit.handle.size(); ++k)
        table.targets.row(static_cast<Eigen::Index>(k)) =
            edit.transform.apply(point(mesh, Mesh::VertexHandle(edit.handle[k]))).transpose();
    const Graphs graphs = own_graphs(mesh, schemes, o);

    std::vector<DeformationOptions> current = schemes;
    while (true)
    {
        table.rows.clear();
        detail::ProgressScope pass(o.progress, Phase::Comparison, static_cast<std::int64_t>(current.size()));
        for (std::size_t k = 0; k < current.size(); ++k)
        {
            const VolumetricGraph* graph = nullptr;
            if (current[k].method == Method::Volumetric)
                graph = o.graph != nullptr ? o.graph : &*graphs[k];
            detail::ProgressScope row(o.progress, Phase::Scheme, static_cast<std::int64_t>(mesh.n_vertices()));
            table.rows.push_back(run_row(mesh, edit, current[k], graph, table.targets, o));
            row.finish({{"handle RMS error", table.rows.back().metrics.handle_error_rms}});
            pass.advance(static_cast<double>(k + 1) / static_cast<double>(current.size()));
        }
        const auto by_error = [](const ComparisonRow& a, const ComparisonRow& b) {
            return a.metrics.handle_error_rms < b.metrics.handle_error_rms;
        };
        const auto [lo, hi] = std::minmax_element(table.rows.begin(), table.rows.end(), by_error);
        const double spread = hi->metrics.handle_error_rms - lo->metrics.handle_error_rms;
        table.rounds.push_back({current.front().handle_weight, spread});
        pass.finish({{"schemes", static_cast<double>(current.size())}, {"handle error spread", spread}});
        const bool at_limit =
            std::any_of(current.begin(), current.end(), [&](const DeformationOptions& s) {
                return s.handle_weight * o.weight_factor > kMaxWeight;
            });
        if (spread <= o.agreement || at_limit)
            return table;
        for (DeformationOptions& s : current)
        {
            s.handle_weight *= o.weight_factor;
            s.fixed_weight = std::min(s.fixed_weight * o.weight_factor, kMaxWeight);
        }
    }
}

}  // namespace lapdeform
