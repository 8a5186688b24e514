#pragma once
/// \file compare.h
/// One edit under several deformation schemes, measured alike: the comparison protocol behind
/// `lapdeform compare` and docs/comparison.md.
///
/// A fair comparison changes one thing at a time. Every scheme gets the same mesh, the same
/// handle, fixed set and region, the same handle transform and so the same targets
/// q_i = transform.apply(p_i); its own options decide the rest (weights, strength field,
/// interpolation, method, solver). Soft constraints leave a handle error that depends on the
/// scheme, and a scheme that misses its targets by more can look smoother for it; so the
/// soft-constraint weights of every scheme are raised together, by a constant factor, until
/// the handle RMS errors agree:
///
///     max_k e_k − min_k e_k ≤ τ,   e_k = handle_error_rms of scheme k (see metrics.h),
///
/// or until a further raise would take a weight past 1e8, the largest `DeformationOptions`
/// accepts. Each scheme is then measured by `measure_deformation` against the handle's targets;
/// its setup (session and factorisation) and its pose (one `Deformer::deform`, the median of
/// several) are timed.

#include <lapdeform/deformation.h>
#include <lapdeform/metrics.h>
#include <lapdeform/transform.h>
#include <lapdeform/types.h>
#include <lapdeform/volumetric_graph.h>

#include <vector>

namespace lapdeform {

/// The edit that every scheme of a comparison makes.
struct ComparisonEdit
{
    VertexIndices handle;        ///< H, moved by `transform`; not empty, not every vertex
    VertexIndices fixed;         ///< F, held at rest; disjoint from H
    VertexIndices region;        ///< the vertices that may move (see `Deformer::set_constraints`);
                                 ///< empty: every vertex
    HandleTransform transform;  ///< the handle's motion; default: the identity
};

/// Options of the protocol, apart from each scheme's own.
struct ComparisonOptions
{
    double agreement = 1e-3;   ///< τ ≥ 0: the handle RMS errors (fractions of the rest bounding-box
                               ///< diagonal) agree when they differ by at most this; default 1e-3
    double weight_factor = 10.0;  ///< > 1: each raise multiplies every scheme's handle and fixed
                                  ///< weights by this (each capped at 1e8); default 10
    int timed_poses = 5;       ///< ≥ 1: poses solved per row, the median time reported; default 5
    bool keep_positions = false;  ///< store each row's deformed positions; default off
    const VolumetricGraph* graph = nullptr;  ///< the graph that every `Method::Volumetric`
                                             ///< scheme deforms on (built once, its build time
                                             ///< outside every row's setup), which must outlive
                                             ///< the call; nullptr: each such scheme builds its
                                             ///< own graph from its `graph` options, once,
                                             ///< outside its setup time. Default nullptr
    ProgressSink* progress = nullptr;  ///< if given, told of each graph built (`Phase::Graph`),
                                       ///< each pass (`Phase::Comparison`, its fraction the
                                       ///< schemes done) and in it each scheme (`Phase::Scheme`,
                                       ///< holding its session's setup phases; figures: the handle's
                                       ///< RMS error); it must outlive the call. Default nullptr
};

/// One scheme's outcome.
struct ComparisonRow
{
    DeformationOptions options;  ///< the scheme's, with the weights the protocol settled on
    DeformationMetrics metrics;  ///< of the pose, against the handle's targets
    double setup_ms = 0.0;       ///< the session's construction and `set_constraints`, in ms
    double pose_ms = 0.0;        ///< the median over `timed_poses` of one `deform`, in ms
    Positions positions;         ///< #V × 3 deformed positions with `keep_positions`, else 0 × 3
};

/// What one pass over the schemes found.
struct ComparisonRound
{
    double handle_weight = 0.0;  ///< the first scheme's handle weight in this pass
    double spread = 0.0;         ///< max − min of the handle RMS errors over the schemes
};

/// What `compare` returns.
struct ComparisonTable
{
    std::vector<ComparisonRow> rows;       ///< one per scheme, in the order given
    std::vector<ComparisonRound> rounds;   ///< every pass, in order; the last one's weights are
                                           ///< the rows'; each earlier one's spread exceeded τ
    Positions targets;                     ///< |H| × 3 handle targets, row k for `edit.handle[k]`
};

/// Runs `edit` under every scheme of `schemes` and measures each alike (see the file's comment).
/// With hard constraints (`ConstraintMode::Hard` in every scheme) the handle errors are those
/// of round-off and one pass suffices.
/// \param mesh    the rest mesh (#V vertices)
/// \param edit    the edit every scheme makes
/// \param schemes the schemes, each a full set of options, all with the same soft-constraint
///        weights; at least one
/// \throw InvalidInput naming `compare` when `schemes` is empty or their `handle_weight` or
///        `fixed_weight` differ, the handle is empty, out of range or holds every vertex (every
///        scheme would return the same rigid motion), or an option of the protocol is out of
///        range; and as `Deformer`, `Deformer::set_constraints` and `volumetric_graph` throw
///        for a scheme.
/// \throw SolverError as `Deformer::set_constraints` and `Deformer::deform` throw.
ComparisonTable compare(const Mesh& mesh, const ComparisonEdit& edit,
                        const std::vector<DeformationOptions>& schemes,
                        const ComparisonOptions& options = {});

}  // namespace lapdeform
