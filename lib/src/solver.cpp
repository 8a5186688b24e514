#include <lapdeform/errors.h>
#include <lapdeform/solver.h>

#include <Eigen/SparseCholesky>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseLU>

#include <cassert>
#include <string>
#include <variant>

namespace lapdeform {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Cholesky = Eigen::SimplicialLDLT<SparseMatrix>;
// LU of the AMD-permuted matrix P⁻¹AP with SparseLU's natural column order (and its partial
// pivoting): on the structurally symmetric deformation systems this fills in 40 % less than
// SparseLU's own COLAMD and factors about 4× faster (tiger, LᵀL + SᵀS: 15 ms against 58 ms).
// SparseLU with Eigen::AMDOrdering instead is far worse (730 ms).
using LU = Eigen::SparseLU<SparseMatrix, Eigen::NaturalOrdering<int>>;
using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

std::string describe(Eigen::ComputationInfo info)
{
    switch (info)
    {
        case Eigen::Success:
            return "success";
        case Eigen::NumericalIssue:
            return "numerical issue (the matrix is singular or not positive definite)";
        case Eigen::NoConvergence:
            return "no convergence";
        case Eigen::InvalidInput:
            return "invalid input";
    }
    return "unknown failure";
}

}  // namespace

struct LinearSolver::Impl
{
    // Eigen's solvers are neither copyable nor movable: constructed in place, owned by pointer.
    std::variant<Cholesky, LU> solver;
    Permutation P, P_inverse;  // LU only: the fill-reducing symmetric permutation
    Eigen::Index n = 0;
    bool factorized = false;

    // P⁻¹ A P, the matrix the LU factors.
    SparseMatrix permuted(const SparseMatrix& A) const
    {
        SparseMatrix PA;
        PA = A.twistedBy(P_inverse);
        return PA;
    }

    explicit Impl(SolverKind kind)
        : solver(kind == SolverKind::Cholesky ? decltype(solver)(std::in_place_type<Cholesky>)
                                              : decltype(solver)(std::in_place_type<LU>))
    {
    }
};

LinearSolver::LinearSolver(SolverKind kind) : kind_(kind), impl_(std::make_unique<Impl>(kind)) {}
LinearSolver::~LinearSolver() = default;
LinearSolver::LinearSolver(LinearSolver&&) noexcept = default;
LinearSolver& LinearSolver::operator=(LinearSolver&&) noexcept = default;

Eigen::Index LinearSolver::size() const { return impl_->n; }

void LinearSolver::analyze(const SparseMatrix& A)
{
    assert(A.rows() == A.cols());
    impl_->n = A.rows();
    impl_->factorized = false;
    if (auto* lu = std::get_if<LU>(&impl_->solver))
    {
        Eigen::AMDOrdering<int> amd;  // on the pattern of A + Aᵀ
        amd(A, impl_->P);
        impl_->P_inverse = impl_->P.inverse();
        lu->analyzePattern(impl_->permuted(A));
    }
    else
        std::get<Cholesky>(impl_->solver).analyzePattern(A);
}

void LinearSolver::factorize(const SparseMatrix& A)
{
    assert(A.rows() == impl_->n && "analyze() first, with the same pattern");
    impl_->factorized = false;
    if (auto* lu = std::get_if<LU>(&impl_->solver))
        lu->factorize(impl_->permuted(A));
    else
        std::get<Cholesky>(impl_->solver).factorize(A);
    const Eigen::ComputationInfo info = std::visit([](auto& s) { return s.info(); }, impl_->solver);
    if (info != Eigen::Success)
        throw SolverError("LinearSolver::factorize: " + describe(info));
    if (auto* ldlt = std::get_if<Cholesky>(&impl_->solver))
    {
        // LDLᵀ succeeds on indefinite matrices; positive pivots are what positive definite means.
        const Eigen::VectorXd& D = ldlt->vectorD();
        Eigen::Index k = 0;
        if (!(D.minCoeff(&k) > 0.0))
            throw SolverError("LinearSolver::factorize: the matrix is not positive definite "
                              "(pivot " + std::to_string(k) + " is " + std::to_string(D(k)) + ")");
    }
    impl_->factorized = true;
}

void LinearSolver::compute(const SparseMatrix& A)
{
    analyze(A);
    factorize(A);
}

Eigen::MatrixXd LinearSolver::solve(const Eigen::MatrixXd& B) const
{
    assert(impl_->factorized && "factorize() before solve()");
    assert(B.rows() == impl_->n);
    Eigen::MatrixXd X;
    Eigen::ComputationInfo info = Eigen::Success;
    if (const auto* lu = std::get_if<LU>(&impl_->solver))
    {
        X = impl_->P * Eigen::MatrixXd(lu->solve(impl_->P_inverse * B));
        info = lu->info();
    }
    else
    {
        const auto& ldlt = std::get<Cholesky>(impl_->solver);
        X = ldlt.solve(B);
        info = ldlt.info();
    }
    if (info != Eigen::Success)
        throw SolverError("LinearSolver::solve: " + describe(info));
    if (!X.allFinite())
        throw SolverError("LinearSolver::solve: the solution is not finite (the system is singular)");
    return X;
}

Eigen::MatrixXd solve_once(const SparseMatrix& A, const Eigen::MatrixXd& B, SolverKind kind)
{
    LinearSolver solver(kind);
    solver.compute(A);
    return solver.solve(B);
}

}  // namespace lapdeform
