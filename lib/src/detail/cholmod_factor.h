#pragma once
// A CHOLMOD factorisation of a symmetric positive definite matrix, owned RAII-style: its own
// cholmod_common, the symbolic and numeric factor, and the workspace kept between solves.

#include <lapdeform/solver.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>

namespace lapdeform::detail {

/// Makes OpenBLAS take, once per thread, the buffer it keeps for the thread's first dense
/// kernel (128 MiB with Debian 12's OpenBLAS), so that no later call into a SuiteSparse back end
/// can hang: OpenBLAS retries that mapping forever when the address space cannot hold it.
/// Call before any factorisation that may reach the BLAS.
/// \throw std::bad_alloc when the address space cannot hold the buffer
void reserve_blas_buffer();

class CholmodFactor
{
  public:
    /// \param kind  `Cholmod` (supernodal), `CholmodSimplicial`, or `Auto`: either, chosen by the
    ///              analysis (`kSupernodalFlopsPerEntry`), from its second solve on solving on
    ///              a simplicial copy of a supernodal factor of order below
    ///              `kSimplicialSolveMaxOrder`
    /// \param wide_indices  CHOLMOD's 64-bit interface from the start; otherwise 32-bit indices,
    ///              and the 64-bit interface where an analysis finds the factor too large for them
    CholmodFactor(SolverKind kind, Ordering ordering, bool wide_indices = false);
    ~CholmodFactor();
    CholmodFactor(const CholmodFactor&) = delete;
    CholmodFactor& operator=(const CholmodFactor&) = delete;

    /// Symbolic analysis of A's lower triangle (A stored in full; the upper triangle is ignored).
    /// \return the ordering used (AMD or METIS; for `Ordering::Auto` the one chosen)
    /// \throw TooLargeError, stating the estimate (without suggestions: the caller knows the
    ///        options), when the factorisation would need more memory than `available_memory()`
    ///        (the analysis is then undone)
    Ordering analyze(const Eigen::SparseMatrix<double>& A);
    /// \throw SolverError naming the failing column when A is not positive definite.
    void factorize(const Eigen::SparseMatrix<double>& A);
    /// X = A⁻¹ B.
    /// \throw std::bad_alloc when the simplicial copy does not fit
    void solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X);
    /// \return the non-zeros of L as the analysis counts them (without the zeros a supernodal
    ///         factor stores), 0 before an analysis.
    double factor_nonzeros() const;
    /// \return the bytes the numeric factorisation allocates, as the analysis estimates them
    ///         (L's values and indices, the permuted copies of A, the largest update matrix),
    ///         0 before an analysis.
    double estimated_bytes() const;
    /// \return whether the last analysis gave a supernodal factor.
    bool supernodal() const;
    /// \return whether the factor has 64-bit indices (CHOLMOD's `cholmod_l_*` interface).
    bool wide_indices() const;

  private:
    struct State;
    bool simplicial_solves_;  // `Auto`: small supernodal factors solve on a simplicial copy
    bool wide_indices_;       // 64-bit indices from the start
    Ordering ordering_;
    std::unique_ptr<State> state_;
};

}  // namespace lapdeform::detail
