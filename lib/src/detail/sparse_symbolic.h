#pragma once
// Symbolic kernels on sparse matrices with a symmetric pattern, for the solver module's LU.

#include <Eigen/SparseCore>

#include <vector>

namespace lapdeform::detail {

using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

/// Per entry k = (i, j) of A, the index in A's arrays of the entry (j, i): A's transpose as
/// positions, found in one pass (column i's rows ascend, and so do the columns j that hold
/// row i).
/// \pre A is compressed with ascending rows (as Eigen keeps them)
/// \throw InvalidInput when A's pattern is not symmetric: an entry has no transpose
std::vector<int> transpose_positions(const Eigen::SparseMatrix<double>& A);

/// The pattern of PA = P⁻¹AP, that is of PA(r, c) = A(P(r), P(c)), compressed with ascending
/// rows, and per entry of PA the index in A's value array of the entry it holds (`source`:
/// PA's values are A.valuePtr()[source[k]], gathered by the caller; until then they are unset).
/// One pass over A's entries, no sort.
/// \pre A is compressed with ascending rows, `transposed` = transpose_positions(A) (so A's
///      pattern is symmetric), P_inverse = P⁻¹
void permute_symmetric_pattern(const Eigen::SparseMatrix<double>& A,
                               const std::vector<int>& transposed, const Permutation& P,
                               const Permutation& P_inverse, Eigen::SparseMatrix<double>& PA,
                               std::vector<int>& source);

/// The elimination tree of a matrix with A's pattern: parent[j] is the first row below the
/// diagonal of the Cholesky factor's column j (-1 for a root), found by Liu's algorithm.
/// \pre A is compressed with ascending rows, its pattern symmetric
std::vector<int> elimination_tree(const Eigen::SparseMatrix<double>& A);

/// A postorder of the forest `parent` (every node after its children, each subtree contiguous).
std::vector<int> postorder(const std::vector<int>& parent);

/// Per column, the number of non-zeros, diagonal included, of the Cholesky factor of a matrix
/// with A's pattern in A's order (no numerical cancellation assumed): the column counts of
/// Gilbert, Ng and Peyton (1994) from the elimination tree and its postorder, as in Davis's
/// CSparse (cs_counts), in O(nnz(A)·α) steps rather than one per entry of the factor.
/// \pre A is compressed with ascending rows, its pattern symmetric; `parent` and `post` are
///      its elimination tree and a postorder of it
std::vector<int> column_counts(const Eigen::SparseMatrix<double>& A, const std::vector<int>& parent,
                               const std::vector<int>& post);

}  // namespace lapdeform::detail
