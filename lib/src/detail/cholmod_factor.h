#pragma once
// A CHOLMOD factorisation of a symmetric positive definite matrix, owned RAII-style: its own
// cholmod_common, the symbolic and numeric factor, and the workspace kept between solves.

#include <lapdeform/solver.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace lapdeform::detail {

class CholmodFactor
{
  public:
    /// \param kind  `Cholmod` (supernodal), `CholmodSimplicial`, or `Auto`: either, chosen by the
    ///              analysis (`kSupernodalFlopsPerEntry`), from its second solve on solving on
    ///              a simplicial copy of a supernodal factor of order below
    ///              `kSimplicialSolveMaxOrder`
    CholmodFactor(SolverKind kind, Ordering ordering);
    ~CholmodFactor();
    CholmodFactor(const CholmodFactor&) = delete;
    CholmodFactor& operator=(const CholmodFactor&) = delete;

    /// Symbolic analysis of A's lower triangle (A stored in full; the upper triangle is ignored).
    /// \return the ordering used (AMD or METIS; for `Ordering::Auto` the one chosen)
    Ordering analyze(const Eigen::SparseMatrix<double>& A);
    /// \throw SolverError naming the failing column when A is not positive definite.
    void factorize(const Eigen::SparseMatrix<double>& A);
    /// X = A⁻¹ B.
    /// \throw std::bad_alloc when the simplicial copy does not fit
    void solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X);
    double factor_nonzeros() const;
    /// \return whether the last analysis gave a supernodal factor.
    bool supernodal() const;

  private:
    struct State;
    bool simplicial_solves_;  // `Auto`: small supernodal factors solve on a simplicial copy
    Ordering ordering_;
    std::unique_ptr<State> state_;
};

}  // namespace lapdeform::detail
