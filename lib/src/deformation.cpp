#include "detail/disjoint_sets.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>

#include <string>

namespace lapdeform {

DeformationOptions DeformationOptions::report()
{
    DeformationOptions o;
    o.laplacian.weighting = Weighting::Uniform;
    o.laplacian.normalization = Normalization::Row;
    o.strength.distance = DistanceKind::Hops;
    o.strength.falloff.kind = FalloffKind::Linear;
    o.interpolation = Interpolation::MatrixBlend;
    o.solver = SolverKind::LU;
    o.handle_weight = 1.0;
    o.fixed_weight = 1.0;
    return o;
}

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

using detail::DisjointSets;

// Throws unless every connected part of L's graph (edges with a non-zero weight in either
// direction) holds a constrained vertex: otherwise LᵀL + C is singular on that part.
void check_every_part_constrained(const SparseMatrix& L, const std::vector<double>& weight)
{
    const int n = static_cast<int>(L.rows());
    DisjointSets parts(n);
    for (int j = 0; j < L.outerSize(); ++j)
        for (SparseMatrix::InnerIterator it(L, j); it; ++it)
            if (it.value() != 0.0)
                parts.unite(static_cast<int>(it.row()), static_cast<int>(it.col()));
    std::vector<char> constrained(n, 0);
    for (int i = 0; i < n; ++i)
        if (weight[i] > 0.0)
            constrained[parts.find(i)] = 1;
    std::vector<int> size(n, 0);
    for (int i = 0; i < n; ++i)
        ++size[parts.find(i)];
    int free_parts = 0;
    int example = -1;
    for (int i = 0; i < n; ++i)
        if (parts.find(i) == i && !constrained[i])
        {
            if (example < 0)
                example = i;
            ++free_parts;
        }
    if (free_parts > 0)
        throw InvalidInput("Deformer::set_constraints: " + std::to_string(free_parts) +
                           " connected part(s) of the mesh have no handle or fixed vertex (one of " +
                           std::to_string(size[example]) + " vertices contains vertex " +
                           std::to_string(example) + "); the system would be singular: "
                           "constrain every part");
}

void check_indices(const VertexIndices& set, const char* name, int n, std::vector<char>& seen)
{
    for (int i : set)
    {
        if (i < 0 || i >= n)
            throw InvalidInput(std::string("Deformer::set_constraints: ") + name + " vertex " +
                               std::to_string(i) + " out of range (" + std::to_string(n) +
                               " vertices)");
        if (seen[i])
            throw InvalidInput(std::string("Deformer::set_constraints: vertex ") +
                               std::to_string(i) + " is listed twice (" + name +
                               "; the handle and fixed sets must be disjoint)");
        seen[i] = 1;
    }
}

// Outside [1e-8, 1e8] the constraint term swamps or vanishes under the Laplacian term in double
// precision (and 1e308 overflows the matrix).
void check_weight(double w, const char* which)
{
    if (!(w >= 1e-8 && w <= 1e8))
        throw InvalidInput(std::string("Deformer: the ") + which + " weight " + std::to_string(w) +
                           " is outside [1e-8, 1e8]");
}

}  // namespace

struct Deformer::Impl
{
    Mesh mesh;
    DeformationOptions options;
    LaplacianMatrix laplacian;
    SparseMatrix Lt;      // Lᵀ, stored: every right-hand side multiplies by it
    SparseMatrix LtL;     // LᵀL, kept so a new constraint set only adds a diagonal
    Positions rest;       // P
    Positions delta;      // δ = L·P
    VertexIndices handle;
    VertexIndices fixed;
    VertexIndices pinned;        // zero-row vertices in neither set: held at rest
    std::vector<double> weight;  // #V diagonal of C
    StrengthField strength;
    LinearSolver solver;

    Impl(const Mesh& m, const DeformationOptions& o) : mesh(m), options(o), solver(o.solver) {}

    void check_constrained() const
    {
        if (handle.empty())
            throw InvalidInput("Deformer::deform: no constraints (call set_constraints first, "
                               "or it failed)");
    }

    // x from (LᵀL + C) x = Lᵀ δ' + C q.
    Positions solve(const Positions& delta_prime, const Positions& handle_targets,
                    const Positions& fixed_targets) const
    {
        Eigen::MatrixXd rhs = Lt * delta_prime;
        for (std::size_t k = 0; k < handle.size(); ++k)
            rhs.row(handle[k]) += weight[handle[k]] * handle_targets.row(k);
        for (std::size_t k = 0; k < fixed.size(); ++k)
            rhs.row(fixed[k]) += weight[fixed[k]] * fixed_targets.row(k);
        for (int i : pinned)
            rhs.row(i) += rest.row(i);
        return solver.solve(rhs);
    }
};

Deformer::Deformer(const Mesh& mesh, const DeformationOptions& options)
    : impl_(std::make_unique<Impl>(mesh, options))
{
    if (mesh.n_vertices() == 0)
        throw InvalidInput("Deformer: the mesh has no vertex");
    check_weight(options.handle_weight, "handle");
    check_weight(options.fixed_weight, "fixed");
    Impl& d = *impl_;
    d.laplacian = laplacian_matrix(mesh, options.laplacian);
    const SparseMatrix& L = d.laplacian.L;
    d.Lt = L.transpose();
    d.LtL = d.Lt * L;
    d.rest = positions(mesh);
    d.delta = L * d.rest;
    // The diagonal of LᵀL is structurally present (L has a full diagonal), so adding constraint
    // weights never changes the pattern: one symbolic analysis serves every constraint set.
    d.solver.analyze(d.LtL);
}

Deformer::~Deformer() = default;
Deformer::Deformer(Deformer&&) noexcept = default;
Deformer& Deformer::operator=(Deformer&&) noexcept = default;

void Deformer::set_constraints(const VertexIndices& handle, const VertexIndices& fixed)
{
    Impl& d = *impl_;
    const int n = static_cast<int>(d.mesh.n_vertices());
    if (handle.empty())
        throw InvalidInput("Deformer::set_constraints: the handle is empty");
    std::vector<char> seen(n, 0);
    check_indices(handle, "handle", n, seen);
    check_indices(fixed, "fixed", n, seen);

    std::vector<double> weight(n, 0.0);
    for (int i : handle)
        weight[i] = d.options.handle_weight;
    for (int i : fixed)
        weight[i] = d.options.fixed_weight;
    // Vertices outside the operator stay where they are; a unit weight pins them exactly.
    VertexIndices pinned;
    for (int i : d.laplacian.zero_rows)
        if (!seen[i])
        {
            weight[i] = 1.0;
            pinned.push_back(i);
        }
    check_every_part_constrained(d.laplacian.L, weight);

    StrengthField strength = strength_field(d.mesh, handle, d.options.strength, fixed);

    SparseMatrix A = d.LtL;
    for (int i = 0; i < n; ++i)
        A.coeffRef(i, i) += weight[i];
    // A failed factorisation leaves no usable one: forget the old constraints with it, so that
    // deform() refuses instead of solving with a broken factor.
    d.handle.clear();
    d.solver.factorize(A);

    d.handle = handle;
    d.fixed = fixed;
    d.pinned = std::move(pinned);
    d.weight = std::move(weight);
    d.strength = std::move(strength);
}

Positions Deformer::deform(const HandleTransform& transform) const
{
    const Impl& d = *impl_;
    d.check_constrained();
    // T_i δ_i row by row: no #V array of matrices on the per-pose path.
    const LinearBlend blend(transform, d.options.interpolation);
    const auto n = d.rest.rows();
    Positions delta_prime(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
        delta_prime.row(i) = (blend(d.strength.strength[i]) * d.delta.row(i).transpose()).transpose();
    Positions q(d.handle.size(), 3);
    for (std::size_t k = 0; k < d.handle.size(); ++k)
        q.row(k) = transform.apply(d.rest.row(d.handle[k]).transpose()).transpose();
    Positions f(d.fixed.size(), 3);
    for (std::size_t k = 0; k < d.fixed.size(); ++k)
        f.row(k) = d.rest.row(d.fixed[k]);
    return d.solve(delta_prime, q, f);
}

Positions Deformer::deform(const std::vector<Mat3>& transforms, const Positions& handle_targets,
                           const Positions& fixed_targets) const
{
    const Impl& d = *impl_;
    d.check_constrained();
    const auto n = d.rest.rows();
    if (static_cast<Eigen::Index>(transforms.size()) != n ||
        handle_targets.rows() != static_cast<Eigen::Index>(d.handle.size()) ||
        fixed_targets.rows() != static_cast<Eigen::Index>(d.fixed.size()))
        throw InvalidInput("Deformer::deform: expected " + std::to_string(n) + " transforms, " +
                           std::to_string(d.handle.size()) + " handle and " +
                           std::to_string(d.fixed.size()) + " fixed targets");
    Positions delta_prime(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
        delta_prime.row(i) = (transforms[i] * d.delta.row(i).transpose()).transpose();
    return d.solve(delta_prime, handle_targets, fixed_targets);
}

const DeformationOptions& Deformer::options() const { return impl_->options; }
const LaplacianMatrix& Deformer::laplacian() const { return impl_->laplacian; }
const Positions& Deformer::rest_positions() const { return impl_->rest; }
const Positions& Deformer::laplacian_coordinates() const { return impl_->delta; }
const VertexIndices& Deformer::handle() const { return impl_->handle; }
const VertexIndices& Deformer::fixed() const { return impl_->fixed; }
const StrengthField& Deformer::strength() const { return impl_->strength; }

Positions deform(const Mesh& mesh, const VertexIndices& handle, const VertexIndices& fixed,
                 const HandleTransform& transform, const DeformationOptions& options)
{
    Deformer deformer(mesh, options);
    deformer.set_constraints(handle, fixed);
    return deformer.deform(transform);
}

}  // namespace lapdeform
