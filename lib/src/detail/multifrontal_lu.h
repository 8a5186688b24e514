#pragma once
// A multifrontal LU for the solver module: square matrices with a symmetric pattern (the
// deformation systems), whatever their values.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstddef>
#include <vector>

namespace lapdeform::detail {

/// LU factorisation P·A = L·U of a square matrix A with a symmetric pattern, in A's column order,
/// by the multifrontal method (Duff and Reid 1983; Liu 1992): the columns are grouped into the
/// supernodes of the elimination tree (fundamental ones, then relaxed), and each supernode's
/// front, a dense matrix over the rows of its Cholesky structure, is assembled from A and its
/// children's update matrices, partially factored with dense kernels, and hands its own update
/// matrix to its parent.
///
/// Pivoting is threshold partial pivoting restricted to a supernode's own rows: column k keeps
/// its diagonal pivot when |a_kk| ≥ threshold · max_i |a_ik| over the column of the active
/// matrix (as SparseLU and SuperLU prefer the diagonal), and otherwise takes the largest entry
/// among the supernode's rows not yet pivoted, if that one passes the test. The factor's
/// structure is then the symmetric one the analysis planned. When no row of the supernode
/// passes, `factorize` reports it, and the caller turns to a solver that pivots across
/// supernodes.
///
/// Where the fronts' work is large enough, two threads factor two disjoint subtrees of the
/// elimination tree at once, and then the fronts above both.
class MultifrontalLU
{
  public:
    /// Solves of at most this many right-hand sides share one pass over the factor.
    static constexpr int kPassColumns = 4;
    using Pass = Eigen::Matrix<double, Eigen::Dynamic, kPassColumns, Eigen::RowMajor>;

    /// The symbolic analysis of A's pattern: the elimination tree, the supernodes, their
    /// fronts' rows, and where each of A's entries and each update lands.
    /// \param threads 2 lets the factorisation use a second thread where that pays (see
    ///        `two_threads`), 1 keeps it on the calling thread
    /// \pre A is compressed with ascending rows and a symmetric pattern. Any order will do;
    ///      a fill-reducing one such as AMD's, whose elimination tree is mostly postordered,
    ///      makes wide supernodes and few update matrices pending at once.
    void analyze(const Eigen::SparseMatrix<double>& A, int threads = 2);

    /// The numeric factorisation of a matrix with the analysed pattern.
    /// \return false when a column has no non-zero pivot within `threshold` among its
    ///         supernode's rows, or is not finite; the factor's storage is then released
    /// \pre `analyze` was given A's pattern
    /// \throw std::bad_alloc when memory runs out (the storage is released too)
    bool factorize(const Eigen::SparseMatrix<double>& A, double threshold);

    /// Frees the factor's values (the analysis stays).
    void release();

    /// X ← U⁻¹ L⁻¹ P X: each row of X holds one unknown's right-hand sides, in A's order.
    /// \pre `factorize` returned true
    void solve_in_place(Pass& X) const;

    /// The number of values the factor stores: L's and U's, the diagonal once, and the
    /// explicit zeros of the relaxed supernodes.
    double stored_values() const { return static_cast<double>(value_count_); }

    /// The number of non-zeros, diagonal included, of the Cholesky factor of A's pattern (as
    /// many as L has, and as U has): counted by the analysis.
    double cholesky_nonzeros() const { return cholesky_nonzeros_; }

    /// The bytes the factor's values take.
    std::size_t value_bytes() const { return static_cast<std::size_t>(value_count_) * sizeof(double); }

    /// The number of supernodes.
    int supernodes() const { return static_cast<int>(first_.size()) - 1; }

    /// Whether `factorize` splits the work between two threads: two subtrees of the elimination
    /// tree side by side, then the fronts above them. The analysis decides, from the fronts'
    /// work and the machine's cores; the factor is the same either way.
    bool two_threads() const { return parallel_; }

    /// The number of rows whose pivot is not their diagonal entry, in the last factorisation.
    int off_diagonal_pivots() const { return off_diagonal_pivots_; }

  private:
    static constexpr char kTop = 2;  // `part_` of the fronts factored after both threads'

    // The numeric factorisation of every front, on one or two threads. \return false when a
    // column finds no pivot.
    bool factor_all(const Eigen::SparseMatrix<double>& A, double threshold);

    // The numeric factorisation of one front, its children's done. \return false when a
    // column finds no pivot.
    bool factor_front(int s, const double* a, double threshold,
                      std::vector<std::vector<double>>& update);

    // Sets `part_` and `parallel_`: which fronts each of two threads factors, if two pay.
    void split_for_two_threads(int threads);

    int n_ = 0;
    std::vector<int> first_{0};      // per supernode: its first column; one more: n
    std::vector<int> parent_;        // per supernode: its parent, -1 for a root
    std::vector<int> child_begin_;   // per supernode: where its children start in `child_`
    std::vector<int> child_;         // per supernode: its children, ascending
    std::vector<int> row_begin_;     // per supernode: where its rows start in `rows_`
    std::vector<int> rows_;          // per supernode: its columns, then the rows below, ascending
    std::vector<int> relative_;      // per row of `rows_` below a supernode: its place in the parent's front
    std::vector<Eigen::Index> value_begin_;  // per supernode: its L block, then its U block
    std::vector<int> assembly_begin_;        // per supernode: its entries of A in the two lists below
    std::vector<int> assembly_source_;       // A.valuePtr() index of the entry
    std::vector<Eigen::Index> assembly_target_;  // where it goes in `values_`
    Eigen::Index value_count_ = 0;
    double cholesky_nonzeros_ = 0.0;
    std::vector<double> values_;  // per supernode: L (m × w, column-major), then U (w × (m − w))
    std::vector<int> pivot_row_;  // per row j of P·A: the row of A it is
    std::vector<char> part_;      // per supernode: 0 or 1, the thread's half, or kTop
    bool parallel_ = false;       // whether a second thread factors the fronts of half 1
    int off_diagonal_pivots_ = 0;
    bool factored_ = false;
};

}  // namespace lapdeform::detail
