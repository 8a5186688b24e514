#pragma once
/// \file solver.h
/// Sparse direct solvers behind one interface, split into symbolic analysis (depends on the
/// pattern), numeric factorisation (depends on the values) and solves (depend on the right-hand
/// side), so a deformation session pays each only when its input changes (METHOD.md §4).

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace lapdeform {

/// The factorisation a `LinearSolver` uses.
enum class SolverKind
{
    Cholesky,  ///< sparse LDLᵀ (Eigen SimplicialLDLT, AMD ordering): for symmetric positive
               ///< definite systems; the default
    LU,        ///< sparse LU (Eigen SparseLU, COLAMD ordering): the report's choice and a cross-check
};

/// A prefactored sparse linear system A·X = B.
///
///     LinearSolver solver(SolverKind::Cholesky);
///     solver.compute(A);        // analyze + factorize
///     X = solver.solve(B);      // as often as needed
///
/// The Eigen solver type is hidden; copying is disabled, moving is cheap.
class LinearSolver
{
  public:
    explicit LinearSolver(SolverKind kind = SolverKind::Cholesky);
    ~LinearSolver();
    LinearSolver(LinearSolver&&) noexcept;
    LinearSolver& operator=(LinearSolver&&) noexcept;
    LinearSolver(const LinearSolver&) = delete;
    LinearSolver& operator=(const LinearSolver&) = delete;

    /// Symbolic analysis (fill-reducing ordering, elimination tree) of A's pattern.
    /// \pre A is square and compressed
    void analyze(const Eigen::SparseMatrix<double>& A);

    /// Numeric factorisation of A, which must have the pattern last given to `analyze`.
    /// \throw SolverError when the factorisation fails or, for Cholesky, a pivot is not positive
    ///        (A is not positive definite: typically a part of the mesh with no constraint).
    void factorize(const Eigen::SparseMatrix<double>& A);

    /// `analyze(A)` then `factorize(A)`.
    void compute(const Eigen::SparseMatrix<double>& A);

    /// \param B  n × k right-hand sides (k = 3 for x, y, z)
    /// \return X with A·X = B
    /// \throw SolverError when the solve fails or gives a non-finite value.
    /// \pre `factorize` succeeded
    Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

    /// \return the factorisation this solver uses.
    SolverKind kind() const { return kind_; }

    /// \return the order n of the factored system, 0 before `analyze`.
    Eigen::Index size() const;

  private:
    struct Impl;
    SolverKind kind_;
    std::unique_ptr<Impl> impl_;
};

/// Solves A·X = B once.
/// \throw SolverError as `LinearSolver::factorize` and `LinearSolver::solve` do.
Eigen::MatrixXd solve_once(const Eigen::SparseMatrix<double>& A, const Eigen::MatrixXd& B,
                           SolverKind kind = SolverKind::Cholesky);

}  // namespace lapdeform
