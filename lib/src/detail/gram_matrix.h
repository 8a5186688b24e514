#pragma once
// KᵀK of a sparse operator, formed for a session's factorisation.

#include <Eigen/SparseCore>

namespace lapdeform::detail {

/// KᵀK of a column-major K (m × n): n × n, symmetric with both triangles stored, each column's
/// rows ascending, compressed. Entry (l, j) is the sum of K(k, l)·K(k, j) over the rows k of
/// both columns, in ascending k, as Eigen's `K.transpose() * K` sums it: the two agree bit for
/// bit unless a compiler fuses the multiply-adds of one and not the other. An entry is stored
/// wherever two columns share a row, also where its sum is 0.
/// Its index and value arrays are advised huge pages (huge_pages.h); beyond them it allocates
/// K's rows (a row-major copy of K) and three vectors of n entries.
/// \throw TooLargeError when KᵀK would store more entries than 32-bit indices count
Eigen::SparseMatrix<double> gram_matrix(const Eigen::SparseMatrix<double>& K);

}  // namespace lapdeform::detail
