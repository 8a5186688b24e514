#include "rotation_refinement.h"

#include <numeric>

namespace lapdeform::detail {

namespace {

// Each row scaled to sum 1: the rotation does not depend on a row's scale, and this way a
// surface vertex of the volumetric method weighs its mesh one-ring and its graph one-ring alike.
RotationWeights rotation_weights(const Eigen::SparseMatrix<double>& L, const VolumetricGraph* graph,
                                 GraphWeighting weighting)
{
    const Eigen::Index points = graph ? graph->points.rows() : L.rows();
    std::vector<Eigen::Triplet<double>> entries;
    const auto add_rows = [&](const RotationWeights& M) {
        for (Eigen::Index i = 0; i < M.outerSize(); ++i)
        {
            double sum = 0.0;
            for (RotationWeights::InnerIterator it(M, i); it; ++it)
                if (it.col() != i && it.value() < 0.0)
                    sum -= it.value();
            if (sum > 0.0)
                for (RotationWeights::InnerIterator it(M, i); it; ++it)
                    if (it.col() != i && it.value() < 0.0)
                        entries.emplace_back(i, it.col(), -it.value() / sum);
        }
    };
    add_rows(L);
    if (graph)
        add_rows(graph_laplacian(*graph, weighting));
    RotationWeights W(points, points);
    W.setFromTriplets(entries.begin(), entries.end());
    return W;
}

}  // namespace

RotationRefinement::RotationRefinement(const Eigen::SparseMatrix<double>& L,
                                       const VolumetricGraph* graph, GraphWeighting weighting)
    : weights_(rotation_weights(L, graph, weighting))
{
    if (graph)
        anchor_ = graph->anchor;
    else
    {
        anchor_.resize(static_cast<std::size_t>(L.rows()));
        std::iota(anchor_.begin(), anchor_.end(), 0);
    }
    unweighted_.assign(static_cast<std::size_t>(weights_.rows()), 1);
    for (Eigen::Index p = 0; p < weights_.outerSize(); ++p)
        for (RotationWeights::InnerIterator it(weights_, p); it; ++it)
            if (it.value() > 0.0)
                unweighted_[static_cast<std::size_t>(p)] = 0;
}

std::vector<Mat3> RotationRefinement::local_step(const Positions& rest, const Positions& x,
                                                 const std::vector<Mat3>& initial,
                                                 const std::vector<double>& scale) const
{
    std::vector<Mat3> T = fit_rotations(weights_, rest, x);
    for (std::size_t p = 0; p < T.size(); ++p)
    {
        const auto a = static_cast<std::size_t>(anchor_[p]);
        T[p] = unweighted_[p] ? initial[a] : scale[a] * T[p];
    }
    return T;
}

}  // namespace lapdeform::detail
