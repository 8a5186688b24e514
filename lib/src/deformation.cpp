#include "detail/constrained_system.h"
#include "detail/deformation_options.h"
#include "detail/gram_matrix.h"
#include "detail/huge_pages.h"
#include "detail/rotation_refinement.h"
#include "detail/volume_constraint.h"
#include "detail/progress_scope.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/validation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <optional>
#include <string>

namespace lapdeform {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

using detail::Blocks;

constexpr int kUnknown = -1;  // Role::index of a vertex that is not held

void check_indices(const VertexIndices& set, const char* name, int n, std::vector<char>& seen)
{
    for (int i : set)
    {
        if (i < 0 || i >= n)
            throw InvalidInput(std::string(name) + " vertex " +
                               std::to_string(i) + " out of range (" + std::to_string(n) +
                               " vertices)");
        if (seen[i])
            throw InvalidInput(std::string("vertex ") +
                               std::to_string(i) + " is listed twice (" + name +
                               "; the handle and fixed sets must be disjoint)");
        seen[i] = 1;
    }
}

// The scale validate_mesh accepts (validation.h): beyond it the solve's volumes overflow or
// underflow, and the pose would be NaN.
void check_coordinates(const Mesh& mesh)
{
    const CoordinateScale scale = coordinate_scale(mesh);
    if (scale.first_non_finite >= 0)
        throw InvalidInput("vertex " + std::to_string(scale.first_non_finite) +
                           " has a NaN or infinite coordinate");
    if (const std::string problem = scale.problem(); !problem.empty())
        throw InvalidInput(problem);
}

// Where a point's position comes from in a solve.
struct Role
{
    enum Kind : std::uint8_t
    {
        Free,        // an unknown without a constraint term
        SoftHandle,  // an unknown pulled towards handle target `index`
        SoftFixed,   // an unknown pulled towards fixed target `index`
        HardHandle,  // held at handle target `index`
        HardFixed,   // held at fixed target `index`
        Rest,        // held at its rest position (pinned, or outside the region of interest)
    };
    Kind kind = Free;
    int index = kUnknown;

    bool held() const { return kind >= HardHandle; }
};

// The pose basis of the matrix blend: x = U·Aᵀ + V + w·tᵀ, one row per point (a pose reads the
// `solved_points` it needs).
struct PoseBasis
{
    Eigen::MatrixXd U;  // #V × 3
    Eigen::MatrixXd V;  // #V × 3
    Eigen::VectorXd w;  // #V
};

// The volumetric method's operator: L over the surface columns, then √α·G (the graph's rows)
// over all points. Column by column, L's rows above G's: every column's entries come in order,
// so they are appended without triplets or sorting.
SparseMatrix stack_operators(const SparseMatrix& L, const SparseMatrix& G, double alpha)
{
    const double root = std::sqrt(alpha);
    SparseMatrix K;
    detail::resize_advised(K, L.rows() + G.rows(), G.cols(), L.nonZeros() + G.nonZeros());
    int* start = K.outerIndexPtr();
    int* row = K.innerIndexPtr();
    double* value = K.valuePtr();
    int k = 0;
    for (Eigen::Index j = 0; j < G.cols(); ++j)
    {
        start[j] = k;
        if (j < L.cols())
            for (SparseMatrix::InnerIterator it(L, j); it; ++it, ++k)
            {
                row[k] = static_cast<int>(it.row());
                value[k] = it.value();
            }
        for (SparseMatrix::InnerIterator it(G, j); it; ++it, ++k)
        {
            row[k] = static_cast<int>(L.rows() + it.row());
            value[k] = root * it.value();
        }
    }
    start[G.cols()] = k;
    return K;
}

}  // namespace

struct Deformer::Impl
{
    Mesh mesh;
    DeformationOptions options;
    ProgressSink* progress = nullptr;
    LaplacianMatrix laplacian;
    std::optional<VolumetricGraph> graph;
    Eigen::Index n = 0;  // output points: the mesh's vertices
    // Of the energy operator K over the points (L, or L stacked on the graph's rows √α·G): its
    // rest coordinates K·P and KᵀK, kept so that a new constraint set only restricts it and adds
    // a diagonal. K itself serves every right-hand side (see `operator_rhs`). Eigen 3.4's
    // SparseMatrix has no move: these take their values by swap, where an assignment copies.
    SparseMatrix stacked;  // K of the volumetric method; empty for the surface method, whose K is L
    SparseMatrix KtK;
    Positions rest;                // P: the mesh's vertices, then the graph's other points
    Positions delta;               // δ = K·P
    // Per row of K: the points a and b whose transforms the row takes, T = ½(T_a + T_b); a = b
    // but on the rows of graph edges. Given one transform per vertex, a point takes its anchor's.
    std::vector<std::array<int, 2>> row_points;
    // The local step, only with `options.rotation_iterations` > 0.
    std::optional<detail::RotationRefinement> refinement;
    double diagonal = 0.0;  // of the rest vertices' bounding box: the unit of iterations' steps
    std::optional<detail::VolumeConstraint> volume;  // only with `options.preserve_volume`

    // The constraint set.
    VertexIndices handle;
    VertexIndices fixed;
    StrengthField strength;
    std::vector<Role> role;          // per point
    std::vector<int> unknown_index;  // per point: its row among the unknowns, or -1 if held
    VertexIndices unknowns;          // ascending
    VertexIndices held;              // ascending
    Eigen::VectorXd soft_weight;     // per unknown: the diagonal constraint weight
    SparseMatrix coupling;           // (KᵀK)_UH
    LinearSolver solver;
    VertexIndices analyzed;  // the unknowns `solver` was analysed for
    std::optional<PoseBasis> basis;

    Impl(const Mesh& m, const DeformationOptions& o)
        : mesh(m), options(o), laplacian(laplacian_matrix(m, o.laplacian)), solver(o.solver, o.ordering)
    {
    }

    // The local step, once.
    void prepare_refinement()
    {
        if (!refinement)
            refinement.emplace(laplacian.L, graph ? &*graph : nullptr, options.graph.weighting);
    }

    // A solve's positions with the options' volume constraint applied, if any.
    Positions with_volume_held(Positions x, PoseStatistics& ran) const
    {
        if (!volume)
            return x;
        detail::ProgressScope phase(progress, Phase::Volume, static_cast<std::int64_t>(unknowns.size()));
        const int before = ran.volume_solves;
        x = volume->hold(x, unknown_index, static_cast<Eigen::Index>(unknowns.size()), solver, diagonal,
                         ran.volume_solves);
        phase.finish({{"back-substitutions", static_cast<double>(ran.volume_solves - before)}});
        return x;
    }

    // The vertex whose transform and strength point p takes.
    int anchor_of(int p) const { return p < n ? p : graph->anchor[static_cast<std::size_t>(p)]; }

    // The first #V rows of the points' positions x: the mesh's vertices.
    Positions vertices(Positions x) const
    {
        if (x.rows() != n)
            x.conservativeResize(n, 3);
        return x;
    }

    void check_constrained() const
    {
        if (handle.empty())
            throw InvalidInput("no constraints to deform with (call set_constraints first, or it "
                               "failed)");
    }

    // K: L, or L stacked on the graph's rows.
    const SparseMatrix& K() const { return graph ? stacked : laplacian.L; }

    // Adds the targets' part of the right-hand side over the unknowns to `rhs` (|U| × 3): C q
    // for the soft constraints, −(KᵀK)_UH x_H for the held points.
    void add_constraint_rhs(const Positions& handle_targets, const Positions& fixed_targets,
                            Eigen::MatrixXd& rhs) const
    {
        for (std::size_t k = 0; k < unknowns.size(); ++k)
        {
            const Role r = role[unknowns[k]];
            if (r.kind == Role::SoftHandle)
                rhs.row(k) += soft_weight(k) * handle_targets.row(r.index);
            else if (r.kind == Role::SoftFixed)
                rhs.row(k) += soft_weight(k) * fixed_targets.row(r.index);
        }
        if (held.empty())
            return;
        Positions x_held(static_cast<Eigen::Index>(held.size()), 3);
        for (std::size_t k = 0; k < held.size(); ++k)
            x_held.row(k) = held_position(held[k], handle_targets, fixed_targets);
        rhs.noalias() -= coupling * x_held;
    }

    Eigen::RowVector3d held_position(int v, const Positions& handle_targets,
                                     const Positions& fixed_targets) const
    {
        const Role r = role[v];
        if (r.kind == Role::HardHandle)
            return handle_targets.row(r.index);
        if (r.kind == Role::HardFixed)
            return fixed_targets.row(r.index);
        return rest.row(v);
    }

    // The first `Columns` columns of `rhs` (|U| rows) become (Kᵀ Y) restricted to the unknowns,
    // for Y with one row per row of K and `Columns` columns. Row k is column unknowns[k] of K
    // against Y: a gather into one row, so only the unknowns' rows are formed (a small region of
    // interest on a large mesh pays for its own rows, not every point's), with no temporary.
    template <int Columns, typename Rows>
    void operator_rhs(const Rows& Y, Eigen::MatrixXd& rhs) const
    {
        const SparseMatrix& op = K();
        for (std::size_t k = 0; k < unknowns.size(); ++k)
        {
            Eigen::Matrix<double, 1, Columns> row = Eigen::Matrix<double, 1, Columns>::Zero();
            for (SparseMatrix::InnerIterator it(op, unknowns[k]); it; ++it)
                row += it.value() * Y.row(it.row()).template head<Columns>();
            rhs.row(static_cast<Eigen::Index>(k)).template head<Columns>() = row;
        }
    }

    // The rows a solution keeps: every point's when the refinement needs the whole solution,
    // the vertices' else.
    Eigen::Index solved_points() const { return options.rotation_iterations > 0 ? rest.rows() : n; }

    // The positions (`solved_points` rows) for transformed coordinates δ' and the constraints'
    // targets.
    Positions solve(const Positions& delta_prime, const Positions& handle_targets,
                    const Positions& fixed_targets) const
    {
        Eigen::MatrixXd x_unknown;
        if (!unknowns.empty())
        {
            Eigen::MatrixXd rhs(static_cast<Eigen::Index>(unknowns.size()), 3);
            operator_rhs<3>(delta_prime, rhs);
            add_constraint_rhs(handle_targets, fixed_targets, rhs);
            x_unknown = solver.solve(rhs);
        }
        Positions x(solved_points(), 3);
        for (Eigen::Index v = 0; v < x.rows(); ++v)
        {
            const int k = unknown_index[v];
            x.row(v) = k >= 0 ? Eigen::RowVector3d(x_unknown.row(k))
                              : held_position(static_cast<int>(v), handle_targets, fixed_targets);
        }
        return x;
    }

    // The local/global refinement (see `DeformationOptions::rotation_iterations`) of the
    // solution x (every point) for the targets q and f: each iteration fits every point's
    // rotation R_p to x and solves again with T_p = k_a R_p, k_a = scale[a] of its anchor a; a
    // point the fit cannot see keeps initial[a]. `initial` and `scale` hold one entry per vertex.
    Positions refine(Positions x, const std::vector<Mat3>& initial, const std::vector<double>& scale,
                     const Positions& handle_targets, const Positions& fixed_targets,
                     PoseStatistics& ran) const
    {
        detail::ProgressScope phase(progress, Phase::Refinement, options.rotation_iterations);
        while (ran.iterations < options.rotation_iterations)
        {
            const std::vector<Mat3> T = refinement->local_step(rest, x, initial, scale);
            Positions next = with_volume_held(
                solve(transformed_coordinates(T, true), handle_targets, fixed_targets), ran);
            ++ran.iterations;
            const double step = (next - x).rowwise().norm().maxCoeff();
            ran.last_step = diagonal > 0.0 ? step / diagonal : step;
            x = std::move(next);
            phase.advance(static_cast<double>(ran.iterations) / options.rotation_iterations);
            if (options.rotation_tolerance > 0.0 && ran.last_step <= options.rotation_tolerance)
                break;
        }
        phase.finish({{"iterations", static_cast<double>(ran.iterations)},
                      {"last step", ran.last_step}});
        return x;
    }

    // The matrix blend's basis (see `Deformer::deform`) from four solved columns: U from the
    // right-hand side of s∘δ and the handle's rest positions, w from the handle's unit targets.
    // V is not solved: the identity pose (A = I, t = 0) gives back the rest positions, because
    // δ = K·P makes P solve the normal equations whose targets are the rest positions; so
    // U + V = P, and V = P − U.
    PoseBasis solve_basis() const
    {
        const auto rows = delta.rows();
        Eigen::MatrixXd Y(rows, 3);  // s∘δ
        for (Eigen::Index r = 0; r < rows; ++r)
            Y.row(r) = row_strength(r) * delta.row(r);
        const auto u = static_cast<Eigen::Index>(unknowns.size());
        Eigen::MatrixXd rhs(u, 4);
        operator_rhs<3>(Y, rhs);
        rhs.col(3).setZero();
        // The handle's targets q = P_H·Aᵀ + 1·tᵀ: its rest positions (columns 0–2) and ones
        // (column 3); the other held points contribute only to V.
        Eigen::MatrixXd x_held = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(held.size()), 4);
        for (std::size_t k = 0; k < held.size(); ++k)
        {
            const int v = held[k];
            if (role[v].kind == Role::HardHandle)
            {
                x_held.row(k).head<3>() = rest.row(v);
                x_held(k, 3) = 1.0;
            }
        }
        for (Eigen::Index k = 0; k < u; ++k)
        {
            const int v = unknowns[k];
            if (role[v].kind == Role::SoftHandle)
            {
                rhs.row(k).head<3>() += soft_weight(k) * rest.row(v);
                rhs(k, 3) += soft_weight(k);
            }
        }
        if (!held.empty())
            rhs.noalias() -= coupling * x_held;
        const Eigen::MatrixXd solution = unknowns.empty() ? rhs : solver.solve(rhs);

        const Eigen::Index points = rest.rows();  // every point: a refinement starts from all
        PoseBasis b{Eigen::MatrixXd(points, 3), Eigen::MatrixXd(points, 3), Eigen::VectorXd(points)};
        for (Eigen::Index v = 0; v < points; ++v)
        {
            const int k = unknown_index[v];
            const Eigen::Matrix<double, 1, 4> source =
                k >= 0 ? Eigen::Matrix<double, 1, 4>(solution.row(k))
                       : Eigen::Matrix<double, 1, 4>(x_held.row(held_rank(v)));
            b.U.row(v) = source.head<3>();
            b.V.row(v) = rest.row(v) - source.head<3>();
            b.w(v) = source(3);
        }
        return b;
    }

    // The strength of row r of K (T is linear in s for the matrix blend: ½(T_a + T_b) = T(s)).
    double row_strength(Eigen::Index r) const
    {
        const auto [a, b] = row_points[static_cast<std::size_t>(r)];
        return 0.5 * (strength.strength[anchor_of(a)] + strength.strength[anchor_of(b)]);
    }

    // T_r δ_r for every row r of K, from one transform per vertex (a graph point taking its
    // anchor's) or, `per_point`, one per point.
    Positions transformed_coordinates(const std::vector<Mat3>& transforms, bool per_point = false) const
    {
        Positions delta_prime(delta.rows(), 3);
        for (Eigen::Index r = 0; r < delta.rows(); ++r)
        {
            auto [a, b] = row_points[static_cast<std::size_t>(r)];
            if (!per_point)
            {
                a = anchor_of(a);
                b = anchor_of(b);
            }
            if (a == b)
                delta_prime.row(r) = delta.row(r) * transforms[a].transpose();
            else
                delta_prime.row(r) = 0.5 * delta.row(r) * (transforms[a] + transforms[b]).transpose();
        }
        return delta_prime;
    }

    // The position of held point v in `held`.
    Eigen::Index held_rank(Eigen::Index v) const
    {
        return std::lower_bound(held.begin(), held.end(), static_cast<int>(v)) - held.begin();
    }
};

namespace {

// What every constructor refuses, checked before anything is built (a volumetric graph of a
// large mesh takes seconds).
void check_input(const Mesh& mesh, const DeformationOptions& options)
{
    if (mesh.n_vertices() == 0)
        throw InvalidInput("the mesh has no vertex");
    check_coordinates(mesh);
    validate(options, mesh);
}

// The graph of the volumetric method, built once the input is known good.
std::optional<VolumetricGraph> graph_for(const Mesh& mesh, const DeformationOptions& options,
                                         ProgressSink* progress)
{
    check_input(mesh, options);
    if (options.method != Method::Volumetric)
        return std::nullopt;
    return volumetric_graph(mesh, options.graph, progress);
}

std::optional<VolumetricGraph> given_graph(const Mesh& mesh, const DeformationOptions& options,
                                           VolumetricGraph&& graph)
{
    check_input(mesh, options);
    return std::move(graph);
}

}  // namespace

Deformer::Deformer(const Mesh& mesh, const DeformationOptions& options, ProgressSink* progress)
    : Deformer(mesh, graph_for(mesh, options, progress), options, progress)
{
}

Deformer::Deformer(const Mesh& mesh, VolumetricGraph graph, const DeformationOptions& options,
                   ProgressSink* progress)
    : Deformer(mesh, given_graph(mesh, options, std::move(graph)), options, progress)
{
}

Deformer::Deformer(const Mesh& mesh, std::optional<VolumetricGraph> graph,
                   const DeformationOptions& options, ProgressSink* progress)
    : impl_(std::make_unique<Impl>(mesh, options))
{
    Impl& d = *impl_;
    d.progress = progress;
    d.n = static_cast<Eigen::Index>(mesh.n_vertices());
    d.row_points.resize(static_cast<std::size_t>(d.n));
    for (int v = 0; v < static_cast<int>(d.n); ++v)
        d.row_points[v] = {v, v};
    if (options.method == Method::Volumetric)
    {
        if (!graph || graph->surface_count() != d.n ||
            graph->points.rows() != static_cast<Eigen::Index>(graph->anchor.size()) ||
            graph->points.topRows(d.n) != positions(mesh))
            throw InvalidInput("the volumetric graph is not this mesh's (its first " +
                               std::to_string(d.n) + " points must be the mesh's vertices)");
        d.graph = std::move(graph);
        const bool edges = options.graph_energy == GraphEnergy::Edges;
        // The graph's rows: one per point (L_G) or one per edge (its difference operator, whose
        // weights average 1). Either way α = α₀·|M|/|G|, so a graph point weighs alike.
        const SparseMatrix G = edges ? graph_edge_differences(*d.graph, options.graph.weighting)
                                     : graph_laplacian(*d.graph, options.graph.weighting);
        const double alpha = options.graph_weight * static_cast<double>(d.n) /
                             static_cast<double>(d.graph->points.rows());
        stack_operators(d.laplacian.L, G, alpha).swap(d.stacked);
        d.rest = d.graph->points;
        if (edges)
            for (const auto& [i, j] : d.graph->edges)
                d.row_points.push_back({i, j});
        else
            for (int p = 0; p < static_cast<int>(d.graph->points.rows()); ++p)
                d.row_points.push_back({p, p});
    }
    else
    {
        if (graph)
            throw InvalidInput("a volumetric graph was given for the surface method");
        d.rest = positions(mesh);
    }
    const SparseMatrix& K = d.K();
    detail::gram_matrix(K).swap(d.KtK);
    d.delta = K * d.rest;
    const Positions vertices = d.rest.topRows(d.n);
    d.diagonal = (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();
    if (options.rotation_iterations > 0)
        d.prepare_refinement();
    if (options.preserve_volume)
        d.volume.emplace(d.KtK, mesh, d.rest, d.n);
}

Deformer::~Deformer() = default;
Deformer::Deformer(Deformer&&) noexcept = default;
Deformer& Deformer::operator=(Deformer&&) noexcept = default;

void Deformer::set_progress(ProgressSink* progress) { impl_->progress = progress; }

void Deformer::set_refinement(int iterations, double tolerance)
{
    detail::check_refinement(iterations, tolerance);
    Impl& d = *impl_;
    d.options.rotation_iterations = iterations;
    d.options.rotation_tolerance = tolerance;
    if (iterations > 0)
        d.prepare_refinement();
}

void Deformer::set_constraints(const VertexIndices& handle, const VertexIndices& fixed,
                               const VertexIndices& region)
{
    Impl& d = *impl_;
    const int n = static_cast<int>(d.n);
    const int points = static_cast<int>(d.KtK.rows());
    if (handle.empty())
        throw InvalidInput("the handle is empty");
    std::vector<char> seen(n, 0);
    check_indices(handle, "handle", n, seen);
    check_indices(fixed, "fixed", n, seen);
    std::vector<char> movable(points, region.empty() ? 1 : 0);
    for (int i : region)
    {
        if (i < 0 || i >= n)
            throw InvalidInput("region vertex " + std::to_string(i) +
                               " out of range (" + std::to_string(n) + " vertices)");
        movable[i] = 1;
    }
    for (int i = n; i < points; ++i)  // a graph point moves with the vertex it takes after
        movable[i] = movable[d.graph->anchor[i]];

    // Every point's role: the sets first, then the vertices outside the operator (all-zero
    // rows: they stay where they are) and, the handle's excepted, outside the region.
    const bool hard = d.options.constraints == ConstraintMode::Hard;
    std::vector<Role> role(points);
    for (std::size_t k = 0; k < handle.size(); ++k)
        role[handle[k]] = {hard ? Role::HardHandle : Role::SoftHandle, static_cast<int>(k)};
    for (std::size_t k = 0; k < fixed.size(); ++k)
        role[fixed[k]] = {hard ? Role::HardFixed : Role::SoftFixed, static_cast<int>(k)};
    for (int i : d.laplacian.zero_rows)
        if (!seen[i])
            role[i].kind = Role::Rest;
    for (int i = 0; i < points; ++i)
        if (!movable[i] && role[i].kind != Role::SoftHandle && role[i].kind != Role::HardHandle)
            role[i].kind = Role::Rest;

    std::vector<char> constrained(points, 0);
    std::vector<int> unknown_index(points, kUnknown);
    VertexIndices unknowns, held;
    for (int i = 0; i < points; ++i)
    {
        constrained[i] = role[i].kind != Role::Free;
        if (role[i].held())
            held.push_back(i);
        else
        {
            unknown_index[i] = static_cast<int>(unknowns.size());
            unknowns.push_back(i);
        }
    }
    // A new pattern is analysed into a solver of its own, and meanwhile the part check and the
    // strength field run on a second thread (where one can start): the session changes only once
    // the check has passed. Without an analysis to hide them behind they run on this thread.
    const bool analyze = !unknowns.empty() && unknowns != d.analyzed;
    std::future<StrengthField> checked_strength = std::async(
        analyze ? std::launch::async | std::launch::deferred : std::launch::deferred, [&] {
            detail::check_every_part_constrained(d.K(), constrained);
            return strength_field(d.mesh, handle, d.options.strength, fixed);
        });

    Blocks blocks;
    Eigen::VectorXd soft_weight;
    std::optional<LinearSolver> fresh;  // analysed for a new pattern
    try
    {
        blocks = detail::split_blocks(d.KtK, unknown_index, unknowns, held);
        soft_weight = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(unknowns.size()));
        for (std::size_t k = 0; k < unknowns.size(); ++k)
        {
            const Role::Kind kind = role[unknowns[k]].kind;
            if (kind == Role::SoftHandle || kind == Role::SoftFixed)
            {
                soft_weight(k) = kind == Role::SoftHandle ? d.options.handle_weight
                                                          : d.options.fixed_weight;
                blocks.unknown.coeffRef(k, k) += soft_weight(k);
            }
        }
        if (analyze)
        {
            detail::ProgressScope phase(d.progress, Phase::Analysis, blocks.unknown.nonZeros());
            fresh.emplace(d.options.solver, d.options.ordering);
            try
            {
                fresh->analyze(blocks.unknown);
            }
            catch (const TooLargeError& e)
            {
                // The method is named: the graph's system is the one that outgrows memory first.
                const char* system = d.options.method == Method::Volumetric ? "the volumetric graph's system"
                                                                            : "the surface system";
                throw TooLargeError(std::string(system) + ": " + e.problem(), detail::shrinking_changes(d.options));
            }
            phase.finish({{"unknowns", static_cast<double>(blocks.unknown.rows())}});
        }
    }
    catch (...)
    {
        checked_strength.get();  // a refused constraint set first, as when the check ran first
        throw;
    }

    StrengthField strength = checked_strength.get();

    // The old constraints go with the old factor: until the new ones are in place, a failure
    // (a factorisation that fails, memory) leaves the session with none, so that deform()
    // refuses instead of solving with a broken factor. `handle` and `fixed` may be the session's
    // own sets, so they are read before the session's are replaced.
    d.basis.reset();
    try
    {
        if (fresh)
        {
            d.solver = std::move(*fresh);
            d.analyzed = unknowns;
        }
        if (!unknowns.empty())  // with every point held there is nothing to factor
        {
            try
            {
                detail::ProgressScope phase(d.progress, Phase::Factorization, blocks.unknown.nonZeros());
                d.solver.factorize(blocks.unknown);
                phase.finish({{"unknowns", static_cast<double>(blocks.unknown.rows())},
                              {"factor non-zeros", d.solver.factor_nonzeros()}});
            }
            catch (const SolverError& e)
            {
                throw SolverError(detail::explain_failure(e, unknowns, d.laplacian, d.options),
                                  e.column());
            }
        }
        d.strength = std::move(strength);
        d.role = std::move(role);
        d.unknown_index = std::move(unknown_index);
        d.unknowns = std::move(unknowns);
        d.held = std::move(held);
        d.soft_weight = std::move(soft_weight);
        d.coupling = std::move(blocks.coupling);
        if (d.options.interpolation == Interpolation::MatrixBlend)
        {
            detail::ProgressScope phase(d.progress, Phase::Basis,
                                        static_cast<std::int64_t>(d.unknowns.size()));
            d.basis = d.solve_basis();
            phase.finish();
        }
        d.fixed = fixed;
    }
    catch (...)
    {
        d.handle.clear();
        d.basis.reset();
        throw;
    }
    d.handle = handle;
}

Positions Deformer::deform(const HandleTransform& transform, PoseStatistics* statistics) const
{
    const Impl& d = *impl_;
    d.check_constrained();
    if (statistics)
        *statistics = {};  // also when a pose throws
    PoseStatistics ran;
    const bool refine = d.options.rotation_iterations > 0;
    Positions x;
    if (d.basis)
    {
        const Mat3 A = transform.linear();
        const Vec3 t = transform.apply(Vec3::Zero());
        const Eigen::Index rows = d.solved_points();
        x = d.basis->V.topRows(rows);
        x.noalias() += d.basis->U.topRows(rows) * A.transpose();
        x.noalias() += d.basis->w.head(rows) * t.transpose();
        if (!refine)
        {
            x = d.with_volume_held(std::move(x), ran);
            if (statistics)
                *statistics = ran;
            return x;
        }
    }
    Positions q(d.handle.size(), 3);
    for (std::size_t k = 0; k < d.handle.size(); ++k)
        q.row(k) = transform.apply(d.rest.row(d.handle[k]).transpose()).transpose();
    Positions f(d.fixed.size(), 3);
    for (std::size_t k = 0; k < d.fixed.size(); ++k)
        f.row(k) = d.rest.row(d.fixed[k]);
    std::vector<Mat3> transforms;
    if (d.graph || refine)  // the graph's rows outnumber the vertices: each vertex's transform once
        transforms = propagate(transform, d.strength.strength, d.options.interpolation);
    if (!d.basis)
    {
        Positions delta_prime;
        if (!transforms.empty())
            delta_prime = d.transformed_coordinates(transforms);
        else
        {
            // T_i δ_i row by row: no #V array of matrices on the surface method's per-pose path.
            const LinearBlend blend(transform, d.options.interpolation);
            delta_prime.resize(d.delta.rows(), 3);
            for (Eigen::Index r = 0; r < d.delta.rows(); ++r)
                delta_prime.row(r) = d.delta.row(r) * blend(d.strength.strength[r]).transpose();
        }
        x = d.solve(delta_prime, q, f);
    }
    x = d.with_volume_held(std::move(x), ran);
    if (refine)
    {
        // The stretch's isotropic part, interpolated as slerp interpolates the stretch: k = 1
        // for a rotation whatever the interpolation (the matrix blend's shrinking is not a scale
        // the handle asks for).
        const double stretch = std::cbrt(transform.stretch.determinant());
        std::vector<double> scale(d.strength.strength.size());
        for (std::size_t v = 0; v < scale.size(); ++v)
            scale[v] = 1.0 + d.strength.strength[v] * (stretch - 1.0);
        x = d.refine(std::move(x), transforms, scale, q, f, ran);
    }
    if (statistics)
        *statistics = ran;
    return d.vertices(std::move(x));
}

Positions Deformer::deform(const std::vector<Mat3>& transforms, const Positions& handle_targets,
                           const Positions& fixed_targets, PoseStatistics* statistics) const
{
    const Impl& d = *impl_;
    d.check_constrained();
    if (statistics)
        *statistics = {};  // also when the solve throws
    const auto n = d.n;
    if (static_cast<Eigen::Index>(transforms.size()) != n ||
        handle_targets.rows() != static_cast<Eigen::Index>(d.handle.size()) ||
        fixed_targets.rows() != static_cast<Eigen::Index>(d.fixed.size()))
        throw InvalidInput("expected " + std::to_string(n) + " transforms, " +
                           std::to_string(d.handle.size()) + " handle and " +
                           std::to_string(d.fixed.size()) + " fixed targets");
    PoseStatistics ran;
    Positions x = d.with_volume_held(
        d.solve(d.transformed_coordinates(transforms), handle_targets, fixed_targets), ran);
    if (d.options.rotation_iterations > 0)
    {
        std::vector<double> scale(transforms.size());
        for (std::size_t v = 0; v < scale.size(); ++v)
            scale[v] = std::cbrt(std::abs(transforms[v].determinant()));
        x = d.refine(std::move(x), transforms, scale, handle_targets, fixed_targets, ran);
    }
    if (statistics)
        *statistics = ran;
    return d.vertices(std::move(x));
}

const DeformationOptions& Deformer::options() const { return impl_->options; }
const Mesh& Deformer::mesh() const { return impl_->mesh; }
const LaplacianMatrix& Deformer::laplacian() const { return impl_->laplacian; }
const Positions& Deformer::rest_positions() const { return impl_->rest; }
const Positions& Deformer::laplacian_coordinates() const { return impl_->delta; }
const VertexIndices& Deformer::handle() const { return impl_->handle; }
const VertexIndices& Deformer::fixed() const { return impl_->fixed; }
const StrengthField& Deformer::strength() const { return impl_->strength; }
Eigen::Index Deformer::unknowns() const { return static_cast<Eigen::Index>(impl_->unknowns.size()); }
const LinearSolver& Deformer::solver() const { return impl_->solver; }
const VolumetricGraph* Deformer::graph() const { return impl_->graph ? &*impl_->graph : nullptr; }

Positions deform(const Mesh& mesh, const VertexIndices& handle, const VertexIndices& fixed,
                 const HandleTransform& transform, const DeformationOptions& options)
{
    Deformer deformer(mesh, options);
    deformer.set_constraints(handle, fixed);
    return deformer.deform(transform);
}

}  // namespace lapdeform
